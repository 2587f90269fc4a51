// One run of a scene: the learning loop, the held-out checkpoints, the checkpoint file and
// the results, in files by concern (heldout_pool.h, checkpoint.h, results.h).
//
// RunScene owns the task sequence, the metrics and the files; the plant and the
// learner know nothing of them. Per task k: U = Propose(p_k), Y = plant(p_k, U),
// Observe(p_k, U, Y); a row of curve.csv (flushed). The held-out set (SPEC §6) is
// evaluated with frozen snapshots of the learner at the scene's `heldout.at` task
// counts and at the end, on background threads while learning goes on:
//   R = mean ‖Y(U = 0)‖ / mean ‖Y(U = Predict(p))‖ over the held-out tasks.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "learners/learner.h"
#include "src/experiments/results.h"
#include "src/experiments/scene.h"

namespace taskff {

struct RunOptions {
  std::string out_dir;    // created if missing; must be writable
  std::string cache_dir;  // offline node optima ("" = no cache)
  int threads = 0;        // held-out and offline workers; 0 = all cores
  bool progress = true;   // a progress line on stderr
  bool plots = true;      // and the scene's output.plots
  bool resume = false;    // continue from out_dir/checkpoint.json
  /// Asked after every task; true stops the run with RunInterrupted (the Python module
  /// asks whether Ctrl-C was pressed). Null: never.
  std::function<bool()> interrupted;
};

/// A run stopped by RunOptions::interrupted: its checkpoint is the last one written.
struct RunInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using Clock = std::chrono::steady_clock;
inline double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
/// `requested` worker threads, or all cores for 0 (the program's and Python's policy).
int WorkerThreads(int requested);
/// The offline cache the program and Python use by default: $TASKFF_CACHE, else
/// ~/.cache/taskff, else .taskff_cache.
std::string DefaultCacheDir();

/// The learner context of a scene: sizes, box, the offline model (for learners that
/// use one), cache and threads.
LearnerContext MakeLearnerContext(const Scene& scene, const LearnerSpec& spec, const Plant& plant,
                                  const RunOptions& options);

/// The scene's learner with its seed option derived from the scene seed when the
/// learner takes one and the scene does not set it.
std::unique_ptr<Learner> MakeSceneLearner(const Scene& scene, const LearnerSpec& spec,
                                          const LearnerContext& context);

/// A learner's options are part of the scene: checked before any work or any file, and
/// reported with the scene's file and `field`. Throws std::invalid_argument.
void CheckSceneLearner(const Scene& scene, const LearnerSpec& spec, const std::string& field,
                       const Plant& plant);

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

/// A run's figures as text: its scene, R at every checkpoint with the learning runs spent,
/// the refinement's R_j, the time split and where its results are (what `taskff run`
/// prints, and a sweep cell's log).
std::string RunSummaryText(const Scene& scene, const RunResult& result, const std::string& dir);

}  // namespace taskff
