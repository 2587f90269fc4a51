// The main job's report: finished runs of the same tasks side by side (tools/main.sh:
// the papers' learner and the least-squares learner on the Fig. 5 tasks).
//
// The runs must share the plant, the chained task sequence (the tasks of the shorter run
// are the first tasks of the longer one, checked row by row in curve.csv) and the
// held-out set (its seed and count, and the same mean ‖Y(U = 0)‖); otherwise there is
// nothing to compare and the report refuses, naming what differs.
//
// Into its folder: main_table.md and main_table.csv (R at every checkpoint of either
// run, a shorter run's last value carried and marked; the online reduction; the learning
// runs spent, the refinement's R_j and the time; R within budgets of learning runs),
// runs_plot.csv/.png (held-out R against the learning runs spent, runs_plot.h),
// learning_curves.csv/.png (online ‖Y‖ and held-out mean ‖Y‖ of every run against
// tasks), test_motion.csv/.png (the feedforward u(t) of every run on the test motion,
// and the joint deformation q − γ with zero feedforward and with each run's).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "src/io/output_folder.h"
#include "src/plants/trajectory.h"

namespace taskff {

struct ReportRun {
  std::string label;  // [A-Za-z0-9_.-], 1 to 40 characters: the table's column
  std::string dir;    // a finished run's folder (taskff run --out)
  // A comparison's median seed: its own task sequence (the same plant and held-out set as
  // the others, checked; the sequence is the seed's).
  bool own_sequence = false;
};

/// "label=dir" as the command line gives it; throws std::invalid_argument naming it.
ReportRun ParseReportRun(const std::string& text);

/// The runs of a comparison folder (`taskff compare --out`: sweep.json) to report: each
/// learner's median seed by its final held-out R (the lower middle of an even count), named
/// by its label; *chosen (if given) receives a line per learner naming the seed. Throws
/// std::invalid_argument naming a cell that is not a finished run.
std::vector<ReportRun> ComparisonMedianRuns(const std::string& comparison_dir,
                                            std::string* chosen = nullptr);

/// Writes the report of `runs` into out_dir (a new or empty folder, or a report's: an
/// earlier report's files are removed first) and returns the table as Markdown;
/// extra_files(folder) adds the caller's (motion_strip.png, a video) under the folder's
/// claim (names not in ReportFileNames Own-ed first).
/// Every run file is checked against its run's seal before it is read. Throws
/// std::invalid_argument if out_dir is, contains or lies inside a run's folder, the runs are
/// not of the same tasks (naming what differs), a label repeats, or a run's files are not
/// whole.
std::string WriteRunsReport(const std::string& out_dir, const std::vector<ReportRun>& runs,
                            const std::function<void(OutputFolder&)>& extra_files = {});
/// The files a report writes (its folder's marker lists them).
std::vector<std::string> ReportFileNames();

}  // namespace taskff
