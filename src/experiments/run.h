// One run of a scene: the learning loop, the held-out checkpoints, the checkpoint file and
// the results, in files by concern (heldout_pool.h, checkpoint.h, run_files.h, run_logs.h).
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
#include "src/experiments/run_result.h"
#include "src/experiments/scene.h"
#include "src/experiments/scene_learner.h"
#include "src/io/output_folder.h"
#include "src/io/stop.h"

namespace taskff {

struct RunOptions {
  std::string out_dir;    // created if missing; must be writable
  std::string cache_dir;  // offline node optima ("" = no cache)
  int threads = 0;        // held-out and offline workers; 0 = all cores
  bool progress = true;   // a progress line on stderr
  bool plots = true;      // and the scene's output.plots
  bool resume = false;    // continue from out_dir/checkpoint.json
  /// The caller's claim of out_dir (a sweep cell's, held while it checks the cell), or
  /// null: RunScene claims it (output_folder.h: a new or empty folder, or a run's).
  OutputFolder* folder = nullptr;
  /// Files of the caller's (the motion strip) written into out_dir once the results are,
  /// under the folder's claim and before its seal (names not in RunFileNames Own-ed
  /// first). Null: none.
  std::function<void(OutputFolder& folder)> extra_files;
  /// Asked after every task; true stops the run with RunInterrupted (the Python module
  /// asks whether Ctrl-C was pressed). Null: never.
  std::function<bool()> interrupted;
};

/// A run stopped by RunOptions::interrupted: its checkpoint is the last one written.

using Clock = std::chrono::steady_clock;
inline double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
/// Runs the experiment and writes into options.out_dir: curve.csv (flushed per task),
/// timing.csv, heldout.csv, heldout_curve.csv, summary.json, timing.json,
/// learner_state.json, checkpoint.json (every scene.checkpoint_every tasks and at the
/// end) and the plots; at the end the run's files are sealed (output_folder.h). Every
/// file but timing.* is the same for the same scene and seed, also across a kill and
/// --resume. A fresh run into a folder of an earlier run removes that run's files first;
/// a resume refuses a checkpoint whose inputs (the model files, the cached offline
/// results) changed since. Throws std::invalid_argument for a folder that is not a run's,
/// std::runtime_error if it cannot be written (before any work is done).
RunResult RunScene(const Scene& scene, const RunOptions& options);

}  // namespace taskff
