// taskff bench: one learner scored on a bench protocol against its stored baselines
// (src/experiments/bench.h), run here or planned (--plan) as one job list over every arm;
// --store runs the protocol's baselines and stores them beside the protocol.
#include "src/experiments/bench.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "src/cli/cli.h"
#include "src/experiments/experiment.h"
#include "src/io/files.h"
#include "src/io/json_parse.h"
#include "src/io/output_folder.h"
#include "src/io/text.h"

#ifndef TASKFF_BENCH_DIR
#define TASKFF_BENCH_DIR "docs/results/bench"
#endif

namespace taskff::cli {

namespace fs = std::filesystem;

namespace {

// The bench folder's plan: bench.json (the same as the one there, if any) and a comparison
// folder per arm with its plan and job list; then the job list of every arm's cells.
void PlanBench(const BenchFolder& f, const std::string& out, const std::string& cache) {
  WriteBenchJson(f, out);
  std::vector<std::string> dirs;
  for (const BenchArm& arm : f.protocol.arms) {
    dirs.push_back(out + "/" + arm.name);
    const OutputFolder folder(dirs.back(), OutputKind::kSweep);
    const auto settings = BenchSettings(f.protocol, arm, BenchLearnersOf(f, arm));
    WritePlanAndJobs(MakeSweepPlan(arm.scene, settings, {}, {}), dirs.back(), cache, false);
  }
  WriteCombinedJobList(out, dirs, "taskff bench");
}

// Collects every arm's comparison; false (with the cells named) while one is not done.
bool CollectArms(const BenchFolder& f, const std::string& out) {
  bool done = true;
  for (const BenchArm& arm : f.protocol.arms) {
    const CollectReport r = CollectSweep(out + "/" + arm.name);
    for (const auto& [cell, status] : r.left_out) {
      std::fprintf(stderr, "taskff bench: arm %s: cell %s is %s\n", arm.name.c_str(), cell.c_str(),
                   ToString(status));
      done = false;
    }
  }
  return done;
}

int Finish(const BenchFolder& f, const std::string& out) {
  if (!CollectArms(f, out)) return kExitTaskFailed;
  if (f.store) {
    StoreBaselines(f, out);
    std::printf("the baselines of protocol %s v%d stored in %s\n", f.protocol.name.c_str(),
                f.protocol.version, f.protocol.BaselinesDir().c_str());
    return kExitOk;
  }
  std::cout << WriteScorecard(f, out) << "scorecard in " << out
            << "/scorecard.md, scorecard.csv, scorecard_fraction.png, profiles/\n";
  return kExitOk;
}

class Bench final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "bench", "Score a learner on a bench protocol against the stored baselines.");
    c->add_option("--protocol", protocol_, "Protocol: quick, full, or a protocol.json file")
        ->capture_default_str();
    c->add_option("--learner", learner_,
                  "The learner: a learner object (JSON: name, options, label) or a scene file");
    c->add_option("--out", out_, "Output folder (default: out/bench_<protocol>_<label>)");
    c->add_option("--jobs", jobs_, "Runs at once (0: all cores; at most 256)")
        ->check(CLI::Range(0, 256))
        ->capture_default_str();
    c->add_option("--cache", cache_, "Folder for offline results")->capture_default_str();
    c->add_flag("--plan", plan_, "Only write the job list of every arm's cells; run nothing");
    c->add_flag("--store", store_,
                "Run the protocol's baselines and store them beside the protocol (no --learner)");
    c->add_option("--provenance", provenance_,
                  "With --store: the commit and command recorded with the baselines");
    c->add_flag("--baselines", baselines_,
                "Only write the stored baselines' table (baselines.md, .csv); run nothing");
    return c;
  }

  int Run() override {
    BenchFolder f{ReadBenchProtocol(protocol_, TASKFF_BENCH_DIR), Json(), store_, provenance_};
    if (baselines_) return Baselines(f.protocol);
    if (store_ == !learner_.empty())
      throw std::invalid_argument(store_ ? "taskff bench --store runs the protocol's baselines: "
                                           "give no --learner"
                                         : "taskff bench: --learner is required");
    if (!store_) {
      f.learners = Json::array({BenchLearner(learner_)});
      CheckBaselinesStored(f.protocol);  // before any run, not at the scorecard
    }
    const std::string out = out_.empty() ? DefaultBenchOut(f) : out_;
    const OutputFolder folder(out, OutputKind::kBench);
    PlanBench(f, folder.dir(), cache_);
    if (plan_) return kExitOk;
    for (const BenchArm& arm : f.protocol.arms) {
      const std::string dir = folder.dir() + "/" + arm.name;
      PrecomputeOffline(
          LoadScene(arm.scene, BenchSettings(f.protocol, arm, BenchLearnersOf(f, arm))),
          WorkerThreads(jobs_), cache_);
      std::printf("== arm %s ==\n", arm.name.c_str());
      std::fflush(stdout);
      for (const std::string& cell : RunSweepCells(dir, WorkerThreads(jobs_)))
        std::fprintf(stderr, "taskff bench: cell %s/cells/%s failed (its .log)\n", dir.c_str(),
                     cell.c_str());
      ThrowIfStopped(dir);
    }
    return Finish(f, folder.dir());
  }

 private:
  // --baselines: the stored baselines' table, alone.
  int Baselines(const BenchProtocol& p) const {
    if (store_ || plan_ || !learner_.empty())
      throw std::invalid_argument(
          "taskff bench --baselines writes the stored baselines' table: give no --learner, "
          "--store or --plan");
    const OutputFolder folder(out_.empty() ? "out/bench_" + p.name + "_stored" : out_,
                              OutputKind::kBench);
    std::cout << WriteBaselinesTable(p, folder.dir()) << "\ntable in " << folder.dir()
              << "/baselines.md, baselines.csv\n";
    return kExitOk;
  }

  std::string protocol_ = "quick", learner_, out_, cache_ = DefaultCacheDir(), provenance_;
  int jobs_ = 0;
  bool plan_ = false, store_ = false, baselines_ = false;
};

}  // namespace

std::unique_ptr<Command> BenchCommand() { return std::make_unique<Bench>(); }

int CollectBench(const std::string& dir) {
  const BenchFolder f = BenchFolder::FromJson(
      ParseJson(ReadTextFile(dir + "/bench.json"), "'" + dir + "/bench.json'"),
      "'" + dir + "/bench.json'", TASKFF_BENCH_DIR);
  return Finish(f, dir);
}

}  // namespace taskff::cli
