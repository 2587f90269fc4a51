// taskff collect: a sweep folder's finished cells merged (sweep.csv, sweep.md, plots; the
// comparison files for a sweep of learners × seeds), its table printed.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "src/cli/cli.h"
#include "src/experiments/experiment.h"
#include "src/io/output_folder.h"

namespace taskff::cli {

namespace {

class CollectCells final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "collect", "Merge a sweep folder's finished cells: sweep.csv, sweep.md, plots.");
    c->add_option("dir", dir_, "Sweep folder")->required();
    return c;
  }
  int Run() override {
    if (std::filesystem::exists(dir_ + "/bench.json")) {  // a bench's: its arms, its scorecard
      ReadOutputMarker(dir_, OutputKind::kBench);
      const OutputFolder folder(dir_, OutputKind::kBench);
      return CollectBench(folder.dir());
    }
    ReadOutputMarker(dir_, OutputKind::kSweep);           // a sweep's folder, not made here
    const OutputFolder folder(dir_, OutputKind::kSweep);  // one writer per folder
    return Collect(dir_);
  }

 private:
  std::string dir_;
};

}  // namespace

std::unique_ptr<Command> CollectCommand() { return std::make_unique<CollectCells>(); }

int Collect(const std::string& dir) {
  const CollectReport r = CollectSweep(dir);
  const bool comparison = std::filesystem::exists(dir + "/comparison.md") && r.left_out.empty();
  std::ifstream md(dir + (comparison ? "/comparison.md" : "/sweep.md"));
  std::cout << md.rdbuf() << "results in " << dir << "/sweep.csv, sweep.md"
            << (comparison ? ", comparison.md" : "") << "\n";
  if (r.done > 0 && r.diverged == r.done) {  // as a run whose R diverged: no result at all
    std::fprintf(stderr,
                 "taskff: the held-out R of every one of the %d cells diverged: not a result\n",
                 r.done);
    return kExitTaskFailed;
  }
  return r.left_out.empty() ? kExitOk : kExitTaskFailed;
}

}  // namespace taskff::cli
