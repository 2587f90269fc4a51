// A run's results as the program holds them (checkpoints, online ‖Y‖, the plant runs by
// purpose, summary and timing) and how every table, CSV file and plot writes its R
// (SPEC §6): a number, or "diverged".
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "src/experiments/checkpoint.h"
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
  long plant() const { return learning.total() + heldout; }  // every run of the plant
  /// Runs of the offline model per run of the plant (what a model-based learner's compute
  /// costs beside what it spends), 0 without plant runs.
  double model_per_plant_run() const {
    return plant() > 0 ? static_cast<double>(learning.model) / static_cast<double>(plant()) : 0.0;
  }
  Json ToJson() const {
    Json j = learning.ToJson();
    j["heldout"] = heldout;
    if (learning.model > 0) j["model_per_plant_run"] = model_per_plant_run();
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

/// The mean of v (0 for none).
double Mean(const std::vector<double>& v);

}  // namespace taskff
