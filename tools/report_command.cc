#include "tools/report_command.h"

#include <cstdio>
#include <iostream>

#include "src/experiments/experiment.h"
#ifdef TASKFF_WITH_RENDER
#include "src/rendering/render_motion.h"
#include "src/rendering/video_pipe.h"
#endif

void AddReport(CLI::App& app, ReportArgs* a) {
  CLI::App* r = app.add_subcommand(
      "report",
      "Finished runs of the same tasks side by side: one table, plots, a strip, a video.");
  r->add_option("runs", a->runs, "LABEL=DIR of each run (taskff run --out DIR), 2 to 8")
      ->required();
  r->add_option("--out", a->out, "Output folder of the report")->required();
  r->add_option("--video", a->video,
                "Also the test motion as a video, a panel per run and zero feedforward");
}

namespace {

#ifdef TASKFF_WITH_RENDER
// motion_strip.png: a row per run's recorded test motion, and zero feedforward below. A
// picture, not a result: a one-line notice if it cannot be drawn.
void WriteStripAndVideo(const ReportArgs& a, const std::vector<taskff::ReportRun>& runs) {
  try {
    taskff::SavedLearner first =
        taskff::LoadSavedLearner(runs[0].dir + "/learner_state.json", a.cache);
    const taskff::ArmPlant* arm = taskff::RenderableArm(*first.plant);
    const std::optional<Eigen::VectorXd> p = first.plant->test_motion();
    if (arm == nullptr || !p) return;
    std::vector<taskff::Trajectory> motions;
    for (const taskff::ReportRun& r : runs)
      motions.push_back(taskff::ReadTrajectoryCsv(r.dir + "/test_motion_learned.csv"));
    motions.push_back(taskff::ReadTrajectoryCsv(runs[0].dir + "/test_motion_zero.csv"));
    std::vector<taskff::StripRow> rows;
    for (std::size_t i = 0; i < runs.size(); ++i) rows.push_back({runs[i].label, &motions[i]});
    rows.push_back({"zero feedforward", &motions.back()});
    taskff::RenderMotionStrip(*arm, *p, rows, a.out + "/motion_strip.png");
    if (a.video.empty()) return;
    if (!taskff::FfmpegAvailable()) {
      std::fprintf(stderr, "taskff report: ffmpeg not found, no video\n");
      return;
    }
    std::vector<taskff::MotionPanel> panels = {{runs[0].label, first.learner->Predict(*p)}};
    for (std::size_t i = 1; i < runs.size(); ++i) {  // the first run's state is loaded above
      taskff::SavedLearner saved =
          taskff::LoadSavedLearner(runs[i].dir + "/learner_state.json", a.cache);
      panels.push_back({runs[i].label, saved.learner->Predict(*p)});
    }
    panels.push_back({"zero feedforward", Eigen::VectorXd::Zero(arm->nu())});
    taskff::MotionOptions o;
    o.render.width = 320 * static_cast<int>(panels.size());
    o.render.height = 360;
    o.frames = false;
    o.video = a.video;
    taskff::RenderMotionPanels(*arm, *p, panels, "", o);
    std::printf("  %s\n", a.video.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "taskff report: no motion strip or video: %s\n", e.what());
  }
}
#endif

}  // namespace

int RunReport(const ReportArgs& a) {
  std::vector<taskff::ReportRun> runs;
  for (const std::string& r : a.runs) runs.push_back(taskff::ParseReportRun(r));
  const std::string table = taskff::WriteRunsReport(a.out, runs);
  std::cout << table;
#ifdef TASKFF_WITH_RENDER
  WriteStripAndVideo(a, runs);
#endif
  std::printf("  report in %s (main_table.md, learning_curves.png, test_motion.png%s)\n",
              a.out.c_str(),
#ifdef TASKFF_WITH_RENDER
              ", motion_strip.png"
#else
              ""
#endif
  );
  return 0;
}
