// The network's floor (SPEC §8): the best K of a given RBF network over the task box,
// found offline on the true plant. No learner with that network can do much better;
// its held-out R separates a learner's own error from the network's approximation
// error. (The papers' floor, fixed_interpolation, interpolates node optima instead.)
//
//   min_K  Σ_{i≤M} ‖S(KΦ_i, p_i)‖² + ρ‖KΦ_i‖²   over M training tasks p_i uniform in
//   the box, from their own seed (never the held-out set's),
// by Gauss–Newton with Levenberg–Marquardt damping, from K = 0. One iteration:
//   Y_i = S(KΦ_i, p_i), G_i = ∂S/∂U at KΦ_i (central differences, 2·NU runs a task);
//   Z_i = Y_i − G_i KΦ_i; K_new = the certainty-equivalent solve
//   (src/numerics/certainty_equivalent.h) with Ĝ_i = G_i, Ẑ_i = Z_i and step weight μ (the LM
//   damping); accepted if the true cost falls, else μ grows and the step is solved again —
//   the one solver's iteration (src/numerics/levenberg_marquardt.h, Nielsen's damping rule).
// μ starts at `damping` × the largest curvature max_i max diag(G_iᵀG_i) at K = 0 and may
// fall to 1e-16 of it: the weak directions of ∂S/∂U (σ₈ ≈ 1e-5 on the arm, σ² ≈ 1e-10
// against a largest σ² ≈ 2e-4) are reached only by a nearly undamped step. (Held near
// 1e-6, as before this solver, μ stalled the fit at about half of its floor.)
// It stops, converged, when an accepted step lowers the cost by less than `tolerance` of
// it, when the gradient ‖Σ_i (G_iᵀY_i + ρU_i)Φ_iᵀ‖_F has fallen below
// `gradient_tolerance` of its value at the start, or when the step ‖ΔK‖_F is below
// `step_tolerance`·(‖K‖_F + step_tolerance); not converged when no μ gives a descent
// (no_descent) or after max_iterations Jacobian evaluations. The plant runs on context.threads
// clones. The result is cached like the node optima (key: model, network, training set,
// ρ, the solver and its options), with the cost, damping and gradient of every iteration,
// so a floor can be shown to be converged; the saved state holds K and that report, so
// restoring it (taskff eval, taskff render) does no offline work.
//
// Options: kernel, nodes, width (the network); rho (ρ); training (M), training_seed;
// damping (initial μ relative to the curvature), ridge (ε), max_iterations, tolerance,
// gradient_tolerance, step_tolerance, fd_step; start_state (a best_fit learner_state.json
// to start from instead of K = 0) and start_perturbation (its K perturbed by that
// relative rms, seeded by training_seed), to show that two starts end at one cost.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "learners/learner_toolkit.h"
#include "src/numerics/certainty_equivalent.h"
#include "src/numerics/levenberg_marquardt.h"
#include "src/numerics/rbf.h"

namespace taskff {

struct BestFitReport {
  std::vector<double>
      cost;  // the mean cost Σ_i (‖Y_i‖² + ρ‖U_i‖²) / M after each accepted step; [0] at the start
  std::vector<double> mean_norm_y;  // mean ‖Y_i‖ over the training tasks, the same instants
  std::vector<double> mu;           // the damping of each accepted step
  std::vector<double> gradient;  // ‖∇_K‖_F / M at each Jacobian evaluation; [0] at the start
  int iterations = 0;            // Jacobian evaluations
  bool converged = false;        // stopped by a tolerance (cost, gradient or step)
  std::string stopped_by;        // cost | gradient | step | no_descent | max_iterations
  long runs = 0;                 // plant runs of the fit (SPEC §9), kept in the cache
};

class BestFit final : public LearnerBase<BestFit, FixedWeightsLearner> {
 public:
  BestFit(const Json& options, const LearnerContext& context);
  /// Validates the options only (no offline work).
  static void CheckOptions(const Json& options, const LearnerContext& context);

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "best_fit";
  static constexpr char kDescription[] =
      "the network's floor: the least-squares best K over training tasks of the true plant "
      "(offline)";

  const BestFitReport& report() const { return report_; }
  /// The training tasks, Np × M.
  const Eigen::MatrixXd& training() const { return training_; }

 protected:
  Json DoReport() const override;
  Json DoSaveState() const override;  // K and the report
  void DoLoadState(const Json& state) override;

 private:
  struct Config;
  BestFit(Config config, const LearnerContext& context, std::in_place_t);
  void Fit(const Config& config);
  double Linearize(const Config& config, const Eigen::MatrixXd& y,
                   const std::vector<Eigen::MatrixXd>& g, CertaintyEquivalentSolver* solver) const;
  class FitProblem;  // the fit as the solver sees it (best_fit.cc)
  void Start(const Config& config);
  bool LoadCache(const Json& key);
  void WriteCache(const Json& key) const;

  Eigen::MatrixXd training_;  // Np × M
  BestFitReport report_;
};

}  // namespace taskff
