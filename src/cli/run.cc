// taskff run: the experiment of a scene into a folder (src/experiments/run.h), or the
// continuation of one (--resume, --continue: a sweep's job line).
#include <cmath>
#include <cstdio>
#include <optional>

#include "src/cli/cli.h"
#include "src/cli/scene_flags.h"
#include "src/experiments/experiment.h"
#include "src/io/text.h"
#ifdef TASKFF_WITH_RENDER
#include "src/rendering/render_motion.h"
#endif

namespace taskff::cli {

namespace {

// The scene of an interrupted run, from its checkpoint (checked again on resume).
Scene SceneOfCheckpoint(const std::string& dir) {
  const Json cp = OpenCheckpoint(dir);
  return ParseScene(cp.at("scene"), cp.value("scene_file", dir + "/checkpoint.json"));
}

// motion_strip.png: the test motion as recorded by the run (test_motion_*.csv), learned
// above zero feedforward. A picture, not a result: if it cannot be drawn, a one-line
// notice says why and the run still succeeds.
void WriteMotionStrip(const Scene& scene, const std::string& dir) {
#ifdef TASKFF_WITH_RENDER
  TryWriteRunStrip(*MakePlant(scene.plant, 0), dir, "taskff run");
#else
  (void)scene;
  (void)dir;
  std::fprintf(stderr,
               "taskff run: built without the render library (TASKFF_BUILD_RENDER=OFF): no "
               "motion_strip.png\n");
#endif
}

class RunSubcommand final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* run = app.add_subcommand("run", "Run the experiment of a scene file.");
    run->add_option("scene", scene_, "Scene file (JSON); not needed with --resume");
    run->add_option(RunFlags::kOut, out_, "Output folder (default: out/<scene name>)");
    run->add_option("--resume", resume_,
                    "Continue the interrupted run in this folder (its checkpoint.json)");
    AddSceneFlags(run, &flags_);
    cache_flag_ =
        run->add_option(RunFlags::kCache, cache_,
                        "Folder for offline results (node optima, fits); with --resume, the "
                        "run's own unless given")
            ->capture_default_str();
    run->add_option(RunFlags::kThreads, threads_, "Worker threads (0: all cores; at most 256)")
        ->check(CLI::Range(0, 256))
        ->capture_default_str();
    run->add_flag(RunFlags::kNoPlots, no_plots_, "Do not draw PNG plots");
    run->add_flag(RunFlags::kContinue, keep_going_,
                  "A sweep cell: skip if --out holds this scene's finished results, resume from "
                  "its checkpoint if it has one, else start; one process at a time per folder "
                  "(a lock)");
    return run;
  }

  int Run() override {
    CheckArgs();
    const Scene scene =
        resume_.empty() ? LoadSceneWith(scene_, flags_) : SceneOfCheckpoint(resume_);
    RunOptions options;
    options.out_dir = !resume_.empty() ? resume_
                      : out_.empty()   ? "out/" + FolderName(scene.name)
                                       : out_;
    options.resume = !resume_.empty();
    options.cache_dir = cache_;
    if (!resume_.empty() && cache_flag_->count() == 0)  // the cache the run began with
      options.cache_dir = CheckpointState::FromJson(OpenCheckpoint(resume_)).cache_dir;
    options.threads = threads_;
    options.plots = !no_plots_;
    if (options.plots && scene.plots)  // under the run's claim of its folder, before its seal
      options.extra_files = [&scene](OutputFolder& f) { WriteMotionStrip(scene, f.dir()); };
    RunResult r;
    if (keep_going_) {
      if (!ContinueRun(scene, options, &r)) {
        std::printf("scene %s: finished before, results in %s\n", scene.name.c_str(),
                    options.out_dir.c_str());
        return kExitOk;
      }
    } else {
      r = RunScene(scene, options);
    }
    std::fputs(RunSummaryText(scene, r, options.out_dir).c_str(), stdout);
    const Checkpoint& last = r.checkpoints.back();
    if (RankedR(last.reduction) == kDivergedR) {
      std::fprintf(stderr,
                   "taskff: the run's held-out R diverged (%d of %zu held-out tasks diverged, mean "
                   "|Y| %s, with U = 0 %s): not a result\n",
                   last.diverged, static_cast<std::size_t>(scene.heldout_count),
                   FormatDouble(last.mean_y).c_str(), FormatDouble(last.mean_y0).c_str());
      return kExitTaskFailed;
    }
    return kExitOk;
  }

 private:
  // The arguments that exclude each other.
  void CheckArgs() const {
    if (resume_.empty() && scene_.empty())
      throw std::invalid_argument("taskff run: a scene file or --resume DIR is required");
    if (!resume_.empty() && !scene_.empty()) {
      throw std::invalid_argument(
          "--resume continues the run of its checkpoint, with its scene: give no scene file (got "
          "'" +
          scene_ + "')");
    }
    if (!resume_.empty() && (!flags_.set.empty() || flags_.seed || !out_.empty())) {
      throw std::invalid_argument(
          "--resume continues a run as it was: no --set, --seed or --out with it");
    }
    if (!resume_.empty() && keep_going_)
      throw std::invalid_argument("--continue is for a scene and --out, not --resume");
  }

  std::string scene_, out_, resume_, cache_ = DefaultCacheDir();
  CLI::Option* cache_flag_ = nullptr;
  SceneFlags flags_;
  int threads_ = 0;
  bool no_plots_ = false, keep_going_ = false;
};

}  // namespace

std::unique_ptr<Command> RunCommand() { return std::make_unique<RunSubcommand>(); }

}  // namespace taskff::cli
