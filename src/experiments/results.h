// The result files of a run and their plots: curve.csv's columns, heldout.csv and
// heldout_curve.csv, summary.json (with the events' recovery figures), the learning
// curve and the test-motion figures (Figs. 5–8); and a finished run read back from its
// folder (for comparisons and sweeps).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "src/experiments/checkpoint.h"
#include "src/experiments/scene.h"
#include "src/io/json_util.h"
#include "src/io/text.h"

namespace taskff {

struct Checkpoint {
  int tasks = 0;         // learned tasks at the snapshot
  double mean_y0 = 0;    // mean ‖Y(U=0)‖ over the held-out set
  double mean_y = 0;     // mean ‖Y(U=Predict)‖
  double reduction = 0;  // R = mean_y0 / mean_y
  int diverged = 0;      // held-out tasks that diverged (counted as ‖Y‖ = ∞)
  LearningRuns runs;     // what the learner had spent at the snapshot (SPEC §9)
  // New-task refinement (heldout.refine = J > 1, the final checkpoint): R_j for j = 1 … J,
  // R_1 = reduction; else empty.
  std::vector<double> refinement;
  // Per held-out task (a run read back from its folder: heldout.csv; else empty): ‖Y‖ at
  // U = 0 on the plant the checkpoint was measured on, and with the learner's feedforward
  // (+∞: diverged); the final checkpoint's after j = 2 … J runs of the refinement.
  std::vector<double> norm_y0 = {}, norm_y = {};
  std::vector<std::vector<double>> refined_norm_y = {};
};

// Every plant run of a run, by purpose (SPEC §9).
struct PlantRuns {
  LearningRuns learning;  // the learner's: its tasks', its probes and its offline model's
  long heldout = 0;       // the evaluation's (U = 0, the snapshots, the refinement)
  Json ToJson() const {
    Json j = learning.ToJson();
    j["heldout"] = heldout;
    return j;
  }
};

struct RunResult {
  std::vector<Checkpoint> checkpoints;  // in task order; the last is the final one
  std::vector<double> online_norm_y;    // ‖Y(k)‖ of the learning sequence
  PlantRuns plant_runs;                 // the totals
  Json summary;                         // what summary.json holds (deterministic)
  Json timing;                          // what timing.json holds (wall-clock times)
};

/// R in every table, CSV file and plot (SPEC §6): a number when it is finite and positive;
/// otherwise the run has none, it diverged (a held-out mean ‖Y‖ that is not finite). A
/// diverged R ranks below every number, as kDivergedR (−∞): a median over seeds that falls
/// on a diverged run says so, and a diverged run never reaches a "tasks to R = 10".
inline constexpr double kDivergedR = -std::numeric_limits<double>::infinity();
/// A checkpoint's R if it is a number (finite, > 0), else kDivergedR (∞/∞ is NaN: diverged
/// too). Only for an R that exists: a missing one is NaN, and is not passed through this.
double RankedR(double r);
/// A table's R: "diverged", "—" for NaN (none), else format(r, digits) (FormatFixed,
/// FormatSignificant).
std::string RCell(double r, int digits, std::string (*format)(double, int) = &FormatFixed);
/// A CSV file's R: "diverged", "" for NaN (none), else FormatDouble(r).
std::string RField(double r);
/// A JSON R: "diverged", null for NaN (none), else the number.
Json RJson(double r);

/// Every file a run writes into its folder, the plots' scripts and logs and the motion
/// strip (the program's, RunOptions::extra_files) included: what its folder's marker lists
/// (output_folder.h), what a new run clears and what the seal covers.
std::vector<std::string> RunFileNames();
/// The rows of DIR/curve.csv a resume keeps (`kept`: the header and one row per task)
/// must be the checkpoint's: the header of np task parameters, per task k ≤ tasks.size()
/// its task tasks[k-1] and its ‖Y‖ norm_y[k-1]. A curve.csv of another run is
/// std::invalid_argument, never mixed in.
void CheckCurveRows(const std::string& dir, const std::string& kept, int np,
                    const std::vector<Eigen::VectorXd>& tasks, const std::vector<double>& norm_y);

/// ",p1,p2,…,p<np>": the task columns of curve.csv and heldout.csv.
std::string PColumns(int np);
/// The mean of v (0 for none).
double Mean(const std::vector<double>& v);

/// heldout.csv (‖Y‖ per held-out task: at U = 0 on the plant of each epoch, then at each
/// checkpoint `at`, then after j = 2 … J runs of the refinement, `refined`, if any) and
/// heldout_curve.csv (the means per checkpoint, with the learning runs spent).
void WriteHeldoutFiles(const std::string& dir, const std::vector<Eigen::VectorXd>& tasks,
                       const std::vector<std::vector<double>>& zero, const std::vector<int>& at,
                       const std::vector<std::vector<double>>& snapshots,
                       const std::vector<std::vector<double>>& refined,
                       const std::vector<Checkpoint>& checkpoints);

/// What summary.json holds, less the learner's report and the events (deterministic).
Json RunSummary(const Scene& scene, const RunResult& result,
                const std::map<std::string, int>& outcomes);
/// The recovery figures of event e (docs/scenes.md: scene events).
Json EventRecovery(const Scene& scene, std::size_t e, const RunResult& result);

/// fig5_learning_curve.png and, when a test motion was recorded (its channels, t, q1 … qN,
/// gamma1 …, u1 …: motion_columns; none: empty), Figs. 6–8, per joint by the channels'
/// names, T (motion_time) marked.
void DrawRunPlots(const std::string& dir, const Scene& scene, const RunResult& result, int np,
                  const std::vector<std::string>& motion_columns, double motion_time);
/// The links of a recorded motion: its channels q1, q2, … (0 for none).
std::size_t LinksOf(const std::vector<std::string>& motion_columns);
/// Joint i's name (0-based) in plots: the papers' shoulder and elbow for two links, else
/// shoulder, joint 2, joint 3, ….
std::string JointName(std::size_t i, std::size_t links);

/// A finished run's results read back from its folder (summary.json, curve.csv,
/// timing.json): checkpoints, online ‖Y‖, summary and timing. Every file is checked
/// against the run's seal first (ReadRunFile). Throws std::invalid_argument naming the
/// folder or the file if it is not a finished run's, or a file is missing, cut, changed or
/// malformed.
RunResult LoadRunResult(const std::string& dir);
/// The text of a file of a finished run's folder, checked against the run's seal before it
/// is believed (output_folder.h: ReadSealedFile); std::invalid_argument naming the folder
/// or the file otherwise.
std::string ReadRunFile(const std::string& dir, const std::string& name);

/// A run's figures as text: its scene, R at every checkpoint with the learning runs spent,
/// the refinement's R_j, the time split and where its results are (what `taskff run`
/// prints, and a sweep cell's log).
std::string RunSummaryText(const Scene& scene, const RunResult& result, const std::string& dir);

/// test_motion_learned.csv and test_motion_zero.csv in dir: the motion of task p with U = u
/// and with U = 0 on `plant` (the papers' Figs. 6–8). Returns the channels recorded.
std::vector<std::string> WriteTestMotionFiles(const std::string& dir, Plant& plant,
                                              const Eigen::VectorXd& p, const Eigen::VectorXd& u);

/// The time of one task at the bare-stepping cost, the median of five measurements, where
/// the plant can measure it (the arm); nullopt otherwise. The unit of the speed targets.
std::optional<double> BareSteppingTask(const Plant& plant);

}  // namespace taskff
