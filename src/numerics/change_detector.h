// A change detector for a learner's prediction error: a one-sided CUSUM (Page, 1954) on
// the log of a positive statistic x_k (the norm of the model's prediction error) against
// its own running level, so that it needs no noise model and no scale:
//   r_k = log x_k − L_{k−1},   S_k = max(0, S_{k−1} + r_k − drift),   alarm when S_k > h,
//   L_k = (1 − α) L_{k−1} + α log x_k,  α = 1 / memory.
// A sustained rise of the error by a factor e^drift or more accumulates in S; single
// hard tasks decay back to zero. The first `warmup` steps (after the start and after
// each alarm) only estimate the level. After an alarm S = 0 and the level restarts.
#pragma once

#include <string>

#include "src/io/json_util.h"

namespace taskff {

// The defaults were chosen on the fault scene's validation runs (seeds 101–102, with and
// without the fault; docs/results/faults_payload_noise.md): without a change S stayed ≤ 4.9, after
// the fault it reached 9.2–11 within 30 tasks.
struct CusumOptions {
  double threshold = 7.0;  // h
  double drift = 0.25;     // allowance per step, in log units (e^0.25 ≈ 1.28)
  double memory = 40.0;    // 1/α, in steps
  int warmup = 20;         // steps before alarms are possible
  /// False, with the option and value in *why, if an option is invalid.
  bool IsValid(std::string* why) const;
};

class CusumDetector {
 public:
  /// Throws std::invalid_argument for invalid options.
  explicit CusumDetector(const CusumOptions& options);
  /// One step; true on an alarm. A non-finite or non-positive x is skipped (false).
  bool Step(double x);
  double statistic() const { return s_; }
  double level() const { return level_; }  // L, in log units
  /// S, L and the steps since the (re)start, for saving; SetState throws
  /// std::invalid_argument naming `what` for a malformed state.
  Json State() const;
  void SetState(const Json& state, const std::string& what);

 private:
  CusumOptions options_;
  double s_ = 0;
  double level_ = 0;
  long steps_ = 0;  // since the start or the last alarm
};

}  // namespace taskff
