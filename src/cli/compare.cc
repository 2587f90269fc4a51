// taskff compare: every learner × seed of a scene's compare section on the same tasks, as a
// sweep over learners × seeds (src/experiments/sweep.h), run here or planned (--plan).
#include "src/cli/cli.h"
#include "src/cli/scene_flags.h"
#include "src/experiments/experiment.h"
#include "src/io/output_folder.h"
#include "src/io/text.h"

namespace taskff::cli {

namespace {

class Compare final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* c =
        app.add_subcommand("compare", "Run every learner × seed of a scene's compare section.");
    c->add_option("scene", scene_, "Scene file (JSON) with a compare section")->required();
    c->add_option("--out", out_, "Output folder (default: out/<scene name>)");
    c->add_option("--jobs", jobs_, "Runs at once (0: all cores; at most 256)")
        ->check(CLI::Range(0, 256))
        ->capture_default_str();
    AddSceneFlags(c, &flags_, /*seed=*/false);
    c->add_option("--cache", cache_, "Folder for offline results")->capture_default_str();
    c->add_flag("--plan", plan_,
                "Only write the sweep's jobs.txt, slurm.sbatch and README.txt; run nothing");
    return c;
  }

  int Run() override {
    const Scene scene = LoadSceneWith(scene_, flags_);
    if (scene.compare_learners.empty()) {
      throw std::invalid_argument("scene '" + scene.file +
                                  "': field 'compare.learners' is required by taskff compare");
    }
    const std::string out = out_.empty() ? "out/" + FolderName(scene.name) : out_;
    const OutputFolder folder(out, OutputKind::kSweep);  // one writer, and only a sweep's folder
    WritePlanAndJobs(MakeSweepPlan(scene_, flags_.set, {}, {}), out, cache_, false);
    if (plan_) return kExitOk;
    PrecomputeOffline(scene, WorkerThreads(jobs_), cache_);  // once, on every core
    return RunCellsAndCollect(out, jobs_);
  }

 private:
  std::string scene_, out_, cache_ = DefaultCacheDir();
  SceneFlags flags_;
  int jobs_ = 0;
  bool plan_ = false;
};

}  // namespace

std::unique_ptr<Command> CompareCommand() { return std::make_unique<Compare>(); }

}  // namespace taskff::cli
