// Experiments: the learning loop, the held-out evaluation, the result files.
//
// RunScene owns the task sequence, the metrics and the files; the plant and the
// learner know nothing of them. Per task k: U = Propose(p_k), Y = plant(p_k, U),
// Observe(p_k, U, Y); a row of curve.csv (flushed). The held-out set (SPEC §6) is
// evaluated with frozen snapshots of the learner at the scene's `heldout.at` task
// counts and at the end, on background threads while learning goes on:
//   R = mean ‖Y(U = 0)‖ / mean ‖Y(U = Predict(p))‖ over the held-out tasks.
#pragma once

#include <string>
#include <vector>

#include "learners/learner.h"
#include "src/io/csv.h"
#include "src/io/json_util.h"
#include "src/experiments/scene.h"

namespace taskff {

struct RunOptions {
  std::string out_dir;    // created if missing; must be writable
  std::string cache_dir;  // offline node optima ("" = no cache)
  int threads = 0;        // held-out and offline workers; 0 = all cores
  bool progress = true;   // a progress line on stderr
  bool plots = true;      // and the scene's output.plots
  bool resume = false;    // continue from out_dir/checkpoint.json
};

struct Checkpoint {
  int tasks = 0;            // learned tasks at the snapshot
  double mean_y0 = 0;       // mean ‖Y(U=0)‖ over the held-out set
  double mean_y = 0;        // mean ‖Y(U=Predict)‖
  double reduction = 0;     // R = mean_y0 / mean_y
  int diverged = 0;         // held-out tasks that diverged (counted as ‖Y‖ = ∞)
};

struct RunResult {
  std::vector<Checkpoint> checkpoints;  // in task order; the last is the final one
  std::vector<double> online_norm_y;    // ‖Y(k)‖ of the learning sequence
  Json summary;                         // what summary.json holds (deterministic)
  Json timing;                          // what timing.json holds (wall-clock times)
};

/// The learner context of a scene: sizes, box, the offline model (for learners that
/// use one), cache and threads.
LearnerContext MakeLearnerContext(const Scene& scene, const LearnerSpec& spec, const Plant& plant,
                                  const RunOptions& options);

/// The scene's learner with its seed option derived from the scene seed when the
/// learner takes one and the scene does not set it.
std::unique_ptr<Learner> MakeSceneLearner(const Scene& scene, const LearnerSpec& spec,
                                          const LearnerContext& context);

/// The folder name of a comparison's run under cells/: "<label>_seed=<seed>" (SafeName).
std::string CompareRunName(const std::string& label, std::uint64_t seed);

/// The median of v, and MedianAndRange: out[0..2] = median, min, max. NaN for an empty v.
double Median(std::vector<double> v);
void MedianAndRange(std::vector<double> v, double* out);

/// The sealed payload of dir/checkpoint.json (scene, scene_file, progress, learner …).
/// Throws std::runtime_error "cannot resume: no checkpoint in 'dir'" if there is none,
/// std::invalid_argument if it is not a whole checkpoint.
Json OpenCheckpoint(const std::string& dir);

/// A finished run's results read back from its folder (summary.json, curve.csv,
/// timing.json): checkpoints, online ‖Y‖, summary and timing. Throws std::runtime_error
/// naming the folder if a file is missing or malformed.
RunResult LoadRunResult(const std::string& dir);

/// The learners' offline work (compare.learners with offline work, e.g. best_fit) done
/// once, on `jobs` threads, into the cache, before the runs that share it start.
void PrecomputeOffline(const Scene& scene, int jobs, const std::string& cache_dir);

/// The comparison files of finished runs, as `taskff compare` writes them:
/// comparison.md/.csv, comparison_heldout.csv and comparison_curves.csv with their
/// plots. dirs[l][s]: the folder of compare.learners[l] on seed s (every learner the
/// same seeds). Returns the table as JSON.
Json WriteComparisonOfRuns(const Scene& scene, const std::string& out_dir,
                           const std::vector<std::vector<std::string>>& dirs);

/// Checks what loading a scene does not: its learner's options against its plant.
/// Throws std::invalid_argument naming the scene and the field (as RunScene would).
void CheckSceneRunnable(const Scene& scene);

/// Runs the experiment and writes into options.out_dir: curve.csv (flushed per task),
/// timing.csv, heldout.csv, heldout_curve.csv, summary.json, timing.json,
/// learner_state.json, checkpoint.json (every scene.checkpoint_every tasks and at the
/// end) and the plots. Every file but timing.* is the same for the same scene and seed,
/// also across a kill and --resume. Throws std::runtime_error if the folder cannot be
/// written (before any work is done).
RunResult RunScene(const Scene& scene, const RunOptions& options);

/// A comparison in this process: every learner of scene.compare × every seed, `jobs` at
/// a time, on the same task sequences; writes cells/<label>_seed=<s>/…, comparison.csv,
/// comparison.md and the learning-curve plot. Returns the table as JSON. (`taskff
/// compare` runs the same cells as a sweep, src/experiments/sweep.h, so that it can be planned for a
/// cluster and collected; its files are the same.)
Json RunComparison(const Scene& scene, const std::string& out_dir, int jobs,
                   const std::string& cache_dir);

/// A finite number as a JSON number; NaN and ±∞ as the strings "nan", "inf", "-inf".
Json JsonNumber(double x);

/// A learner restored from a learner_state.json written by RunScene, with the scene
/// it came from. Throws std::invalid_argument for a file that is not such a state.
struct SavedLearner {
  Scene scene;
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Learner> learner;
};
SavedLearner LoadSavedLearner(const std::string& path, const std::string& cache_dir);
/// The same from a state's payload (what names it in messages).
SavedLearner SavedLearnerFromPayload(const Json& payload, const std::string& what, const std::string& cache_dir);

}  // namespace taskff
