// taskff sweep: a grid of scene fields × learners × seeds (src/experiments/sweep.h), run in
// this process or planned as a job list for a cluster (--plan, jobs.cc).
#include <optional>

#include "src/cli/cli.h"
#include "src/cli/scene_flags.h"
#include "src/experiments/experiment.h"
#include "src/io/output_folder.h"
#include "src/io/text.h"

namespace taskff::cli {

namespace {

class Sweep final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* s = app.add_subcommand(
        "sweep", "Run a grid of scene fields × learners × seeds, or write its job list.");
    s->add_option("scene", scene_,
                  "Scene file (JSON); its compare section's learners are swept too");
    s->add_option("--resume", resume_, "Run the cells of this sweep folder that are not done");
    s->add_option("--grid", grid_,
                  "FIELD=v1,v2,... (any scene field, as --set takes it); several allowed");
    s->add_option("--seeds", seeds_,
                  "Seeds: 1-5 or 1,2,7 (default: the compare section's, else the scene's)");
    AddSceneFlags(s, &flags_, /*seed=*/false);
    s->add_flag("--validation", validation_,
                "Measure on the validation held-out set (seed 9001, 100 tasks), for choosing "
                "hyperparameters");
    s->add_option("--out", out_, "Sweep folder (default: out/sweep_<scene name>)");
    s->add_option("--cache", cache_, "Offline cache shared by every cell")->capture_default_str();
    s->add_option("--jobs", jobs_, "Cells at once (0: all cores; at most 256)")
        ->check(CLI::Range(0, 256))
        ->capture_default_str();
    s->add_flag("--plan", plan_, "Only write jobs.txt, slurm.sbatch and README.txt; run nothing");
    s->add_flag("--plots", plots_, "Cells draw their own plots too");
    return s;
  }

  int Run() override {
    if (resume_.empty() == scene_.empty())
      throw std::invalid_argument("taskff sweep: give a scene file or --resume DIR");
    std::string dir = resume_;
    std::optional<OutputFolder> folder;  // one writer per folder, and only a sweep's
    if (!dir.empty()) {
      ReadOutputMarker(dir, OutputKind::kSweep);  // a sweep's folder, not made here
      folder.emplace(dir, OutputKind::kSweep);
    }
    if (dir.empty()) {
      std::vector<GridField> grid;
      for (const std::string& g : grid_) grid.push_back(ParseGrid(g));
      std::vector<std::string> base = flags_.set;
      if (validation_) {
        const std::vector<std::string> v = ValidationSettings();
        base.insert(base.end(), v.begin(), v.end());
      }
      const SweepPlan plan = MakeSweepPlan(
          scene_, base, grid, seeds_.empty() ? std::vector<std::uint64_t>{} : ParseSeeds(seeds_));
      dir = out_.empty() ? "out/sweep_" + FolderName(LoadScene(scene_).name) : out_;
      folder.emplace(dir, OutputKind::kSweep);
      WritePlanAndJobs(plan, dir, cache_, plots_);
      if (plan_) return kExitOk;
    }
    return RunCellsAndCollect(dir, jobs_);
  }

 private:
  std::string scene_, resume_, seeds_, out_, cache_ = DefaultCacheDir();
  std::vector<std::string> grid_;
  SceneFlags flags_;
  bool validation_ = false, plan_ = false, plots_ = false;
  int jobs_ = 0;
};

}  // namespace

std::unique_ptr<Command> SweepCommand() { return std::make_unique<Sweep>(); }

}  // namespace taskff::cli
