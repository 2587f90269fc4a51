// The network's floor (SPEC §8): the best K of a given RBF network over the task box,
// found offline on the true plant. No learner with that network can do much better;
// its held-out R separates a learner's own error from the network's approximation
// error. (The papers' floor, fixed_interpolation, interpolates node optima instead.)
//
//   min_K  Σ_{i≤M} ‖S(KΦ_i, p_i)‖² + ρ‖KΦ_i‖²   over M training tasks p_i uniform in
//   the box, from their own seed (never the held-out set's),
// by Gauss–Newton with Levenberg–Marquardt damping, from K = 0. One iteration:
//   Y_i = S(KΦ_i, p_i), G_i = ∂S/∂U at KΦ_i (central differences, 2·NU runs a task);
//   Z_i = Y_i − G_i KΦ_i; K_new = the certainty-equivalent solve (src/certainty_equivalent.h)
//   with Ĝ_i = G_i, Ẑ_i = Z_i and step weight μ (the LM damping);
//   accepted if the true cost falls (μ ÷ 3), else μ × 4 and solved again.
// It stops when an accepted step lowers the cost by less than `tolerance` of it, or
// after max_iterations Jacobian evaluations. The plant runs on context.threads clones.
// The result is cached like the node optima (key: model, network, training set, ρ and
// the solver options), with the cost of every iteration, so a floor can be shown to be
// converged.
//
// Options: kernel, nodes, width (the network); rho (ρ); training (M), training_seed;
// mu (initial damping), ridge (ε), max_iterations, tolerance, fd_step.
#pragma once

#include <utility>
#include <vector>

#include "learners/learner.h"
#include "src/rbf.h"

namespace taskff {

struct BestFitReport {
  std::vector<double>
      cost;  // the mean cost Σ_i (‖Y_i‖² + ρ‖U_i‖²) / M after each accepted step; [0] at K = 0
  std::vector<double> mean_norm_y;  // mean ‖Y_i‖ over the training tasks, the same instants
  int iterations = 0;               // Jacobian evaluations
  bool converged = false;           // stopped by the tolerance, not by max_iterations
};

class BestFit final : public FixedWeightsLearner {
 public:
  BestFit(const Json& options, const LearnerContext& context);
  /// Validates the options only (no offline work).
  static void CheckOptions(const Json& options, const LearnerContext& context);

  std::string name() const override { return "best_fit"; }
  std::unique_ptr<Learner> Clone() const override { return std::make_unique<BestFit>(*this); }
  Json options() const override { return options_; }

  const BestFitReport& report() const { return report_; }
  /// The training tasks, Np × M.
  const Eigen::MatrixXd& training() const { return training_; }

 private:
  struct Config;
  BestFit(Config config, const LearnerContext& context, std::in_place_t);
  void Fit(const Config& config);
  bool LoadCache(const std::string& file, const Json& key);
  void WriteCache(const std::string& file, const Json& key) const;

  Json options_;
  Eigen::MatrixXd training_;  // Np × M
  BestFitReport report_;
};

}  // namespace taskff
