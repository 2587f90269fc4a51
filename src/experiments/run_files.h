// The result files a run writes into its folder (docs/cli.md: a run's folder): their names,
// heldout.csv and heldout_curve.csv, summary.json (with the events' recovery figures), the
// test motion's CSV files, the check a resume makes of curve.csv, and the run's figures as
// text (what `taskff run` prints).
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "src/experiments/run_result.h"
#include "src/experiments/scene.h"
#include "src/plants/plant.h"

namespace taskff {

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

/// What summary.json holds (deterministic): the scene, R at every checkpoint and the runs
/// spent, the online figures with the learner's outcomes, the learner's report (unless
/// null), what the plant ran with (plant_parameters: of the plant at the start, then after
/// each event; null: the plant lists none) and each event's recovery figures (docs/scenes.md:
/// scene events).
Json RunSummary(const Scene& scene, const RunResult& result,
                const std::map<std::string, int>& outcomes, const Json& learner_report,
                const std::vector<Json>& plant_parameters);

/// Where a run's time went (s), for timing.json.
struct RunTimes {
  double total_s = 0, offline_s = 0, model_runs_s = 0, physics_s = 0, learner_s = 0;
  double heldout_tail_s = 0;  // waiting for the held-out evaluation after the last task
  int threads = 1;
  bool resumed = false;
};
/// timing.json: the times, and the speed target's unit — one task at the bare-stepping cost
/// (bare_task, where the plant can measure it: the arm), else the measured cost of a run —
/// with the budget it gives: the online runs one after another, the probes (run in batches)
/// and the held-out runs spread over the threads.
Json TimingJson(const RunTimes& times, const PlantRuns& runs, std::optional<double> bare_task);

/// A run's figures as text: its scene, R at every checkpoint with the learning runs spent,
/// the refinement's R_j, the time split and where its results are (what `taskff run`
/// prints, and a sweep cell's log).
std::string RunSummaryText(const Scene& scene, const RunResult& result, const std::string& dir);

/// test_motion_learned.csv and test_motion_zero.csv in dir: the motion of task p with U = u
/// and with U = 0 on `plant` (the papers' Figs. 6–8). Returns the channels recorded.
std::vector<std::string> WriteTestMotionFiles(const std::string& dir, Plant& plant,
                                              const Eigen::VectorXd& p, const Eigen::VectorXd& u);

/// test_motion_learned.csv and test_motion_zero.csv in dir: the motion of task p with U = u
/// and with U = 0 on `plant` (the papers' Figs. 6–8). Returns the channels recorded.
std::vector<std::string> WriteTestMotionFiles(const std::string& dir, Plant& plant,
                                              const Eigen::VectorXd& p, const Eigen::VectorXd& u);

}  // namespace taskff
