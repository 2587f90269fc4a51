// Fixed RBF interpolation of offline optima [S 3.4] (Problem 1).
//
// Offline: U*(Q_j) at every RBF node by Levenberg–Marquardt on the context's model
// plant (learners/node_optima.h; nodes in parallel; cached in the context's cache folder), then
// K = [U*_1 … U*_Na] H⁻¹ [S 41]. Online: U = K Φ(p), no update. With the true model,
// its error is the approximation floor δU of the network [S 43].
//
// Options: kernel, nodes, width (the RBF network); rho, mu, max_iterations, fd_step,
// tolerance (the offline LM).
#pragma once

#include <utility>

#include "learners/learner_toolkit.h"
#include "learners/node_optima.h"
#include "src/numerics/rbf.h"

namespace taskff {

class FixedInterpolation final : public LearnerBase<FixedInterpolation, FixedWeightsLearner> {
 public:
  FixedInterpolation(const Json& options, const LearnerContext& context);
  /// Validates the options only (no offline work).
  static void CheckOptions(const Json& options, const LearnerContext& context);

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "fixed_interpolation";
  static constexpr char kDescription[] =
      "exact RBF interpolation of the model's offline optima at the nodes [S 3.4]";

  const NodeOptima& node_optima() const { return nodes_; }
  double condition_number() const { return condition_; }

 private:
  struct Config;
  FixedInterpolation(Config config, const LearnerContext& context, std::in_place_t);

  NodeOptima nodes_;
  double condition_ = 0;
};

}  // namespace taskff
