// taskff report: finished runs of the same tasks side by side (the main job's last step):
// the table and plots of src/experiments/report.h, and where the render library is built,
// a motion strip with a row per run and zero feedforward, and a video with a panel per run
// and zero feedforward.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "src/cli/cli.h"
#include "src/experiments/experiment.h"
#include "src/io/files.h"
#ifdef TASKFF_WITH_RENDER
#include "src/rendering/render_motion.h"
#include "src/rendering/video_pipe.h"
#endif

namespace taskff::cli {

namespace {

#ifdef TASKFF_WITH_RENDER
// motion_strip.png: a row per run's recorded test motion, and zero feedforward below. A
// picture, not a result: a one-line notice if it cannot be drawn.
void WriteStripAndVideo(const std::string& out, const std::string& video, const std::string& cache,
                        const std::vector<ReportRun>& runs) {
  try {
    SavedLearner first = LoadSavedLearner(runs[0].dir + "/learner_state.json", cache);
    const ArmPlant* arm = RenderableArm(*first.plant);
    const std::optional<Eigen::VectorXd> p = first.plant->test_motion();
    if (arm == nullptr || !p) return;
    std::vector<Trajectory> motions;
    for (const ReportRun& r : runs)
      motions.push_back(ReadRunMotion(r.dir, "test_motion_learned.csv"));
    motions.push_back(ReadRunMotion(runs[0].dir, "test_motion_zero.csv"));
    std::vector<StripRow> rows;
    for (std::size_t i = 0; i < runs.size(); ++i) rows.push_back({runs[i].label, &motions[i]});
    rows.push_back({"zero feedforward", &motions.back()});
    RenderMotionStrip(*arm, *p, rows, out + "/motion_strip.png");
    if (video.empty()) return;
    if (!FfmpegAvailable()) {
      std::fprintf(stderr, "taskff report: ffmpeg not found, no video\n");
      return;
    }
    std::vector<MotionPanel> panels = {{runs[0].label, first.learner->Predict(*p)}};
    for (std::size_t i = 1; i < runs.size(); ++i) {  // the first run's state is loaded above
      SavedLearner saved = LoadSavedLearner(runs[i].dir + "/learner_state.json", cache);
      panels.push_back({runs[i].label, saved.learner->Predict(*p)});
    }
    panels.push_back({"zero feedforward", Eigen::VectorXd::Zero(arm->nu())});
    MotionOptions o;
    o.render.width = 320 * static_cast<int>(panels.size());
    o.render.height = 360;
    o.frames = false;
    o.video = video;
    RenderMotionPanels(*arm, *p, panels, "", o);
    std::printf("  %s\n", video.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "taskff report: no motion strip or video: %s\n", e.what());
  }
}
#endif

class Report final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* r = app.add_subcommand(
        "report",
        "Finished runs of the same tasks side by side: one table, plots, a strip, a video.");
    r->add_option("runs", runs_,
                  "LABEL=DIR of each run (taskff run --out DIR), 2 to 8; or one comparison "
                  "folder (taskff compare --out DIR): each learner's median seed")
        ->required();
    r->add_option("--out", out_, "Output folder of the report")->required();
    r->add_option("--video", video_,
                  "Also the test motion as a video, a panel per run and zero feedforward");
    return r;
  }

  int Run() override {
    std::vector<ReportRun> runs;
    if (runs_.size() == 1 && runs_[0].find('=') == std::string::npos &&
        std::filesystem::exists(runs_[0] + "/sweep.json")) {  // a comparison: median seeds
      std::string chosen;
      runs = ComparisonMedianRuns(runs_[0], &chosen);
      std::printf(
          "the median seed of each learner of %s (every seed, with intervals: its "
          "comparison_runs.png and comparison.md):\n%s",
          runs_[0].c_str(), chosen.c_str());
    } else {
      for (const std::string& r : runs_) runs.push_back(ParseReportRun(r));
    }
#ifdef TASKFF_WITH_RENDER
    std::cout << WriteRunsReport(out_, runs, [&](OutputFolder& folder) {
      const std::filesystem::path video(video_);  // the report's own file, when it is inside
      if (!video_.empty() && ResolvedPath(video.parent_path().string()) == ResolvedPath(out_))
        folder.Own({video.filename().string()});
      WriteStripAndVideo(folder.dir(), video_, DefaultCacheDir(), runs);
    });
    const char* strip = ", runs_plot.png, motion_strip.png";
#else
    std::cout << WriteRunsReport(out_, runs);
    const char* strip = ", runs_plot.png";
#endif
    std::printf("  report in %s (main_table.md, learning_curves.png, test_motion.png%s)\n",
                out_.c_str(), strip);
    return kExitOk;
  }

 private:
  std::vector<std::string> runs_;  // LABEL=DIR
  std::string out_, video_;
};

}  // namespace

std::unique_ptr<Command> ReportCommand() { return std::make_unique<Report>(); }

}  // namespace taskff::cli
