// What several learners share, apart from the interface (learner.h): the fixed-weights base
// of the offline learners (U = KΦ(p)), the RBF network's options and its default grid
// ([S 3], [T V-B, VI-B]), the damped Gauss–Newton refinement of a new task with Broyden's
// update (SPEC §9, [S 50]) and the self-excitation of [T 53].
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "learners/learner.h"
#include "src/numerics/levenberg_marquardt.h"
#include "src/numerics/rbf.h"

namespace taskff {

/// Base of the offline learners whose online behaviour is U = KΦ(p) with a K fixed
/// before the first task (fixed_interpolation, best_fit): Propose = Predict, no update,
/// and the state is K (NU × Na).
class FixedWeightsLearner : public Learner {
 public:
  const RbfNetwork& network() const { return net_; }
  const Eigen::MatrixXd& weights() const { return k_; }  // K, NU × Na

 protected:
  /// K = 0 until the derived learner sets it.
  FixedWeightsLearner(LearnerContext context, RbfNetwork net, Json options);
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override;
  Json DoSaveState() const override;
  void DoLoadState(const Json& state) override;

  RbfNetwork net_;
  Eigen::MatrixXd k_;  // NU × Na
};

/// Limits of "nodes": the least-squares learners hold matrices of (13·Na)² doubles, 1.4 GB
/// at Na = 1000.
inline constexpr int kMaxNodesPerAxis = 64;
inline constexpr int kMaxNodes = 1000;

/// The default grid of "nodes", from the task box: 6 × 6 on a box of two parameters (the
/// illustrative example, [T V-B]); else a node every π/4 or so on each axis (its range over
/// π/4, rounded, plus one; 2 to 9), the papers' reading of the arm's 3 × 3 × 5 mesh
/// [T VI-B], which this gives for its box; the widest axes thinned to at most
/// kMaxDefaultNodes (a three-link arm's box gives 2 × 2 × 2 × 3 × 3: the full 3 × 3 × 3 × 3 × 5
/// grid is 405 nodes, whose least-squares matrices took 11 GB), so that a default network is
/// one every learner can hold; "nodes" sets a larger one.
inline constexpr int kMaxDefaultNodes = 100;
std::vector<int> DefaultRbfGrid(const LearnerContext& context);

/// Reads the RBF network options "kernel", "nodes" (per axis) and "width". Defaults:
/// Gaussian; DefaultRbfGrid; width 1.5 grid spacings of the first axis with more than one
/// node. "width" is a number (every axis) or one width per task parameter.
RbfNetwork ReadRbfOptions(OptionReader* reader, const LearnerContext& context);

/// A refinement by damped Gauss–Newton steps (SPEC §9), the per-task correction of the
/// learners with a slope: from run 1 (u, first), every run left is
///   U ← U_b − (ĜᵀĜ + (ρ + μ)I)⁻¹ (ĜᵀY_b + ρU_b)
/// from the best point b so far (the lowest ‖Y‖² + ρ‖U‖²), with Ĝ = g at first and updated
/// after every step by Broyden's rule [S 50], Ĝ += (ΔY − ĜΔU) ΔUᵀ / ‖ΔU‖² (not after a step
/// too short for the secant to be above round-off). Stops when a run diverges.
/// With `adaptive` (SPEC §11 (b): model-based ILC under model error), μ grows × 4 after a
/// run that is not better and falls ÷ 3 (to the given μ at least) after one that is.
void GaussNewtonRefinement(Eigen::MatrixXd g, double rho, double mu,
                           const Eigen::Ref<const Eigen::VectorXd>& u, const TaskResult& first,
                           Refinement* refinement, bool adaptive = false);

/// The self-excitation ξ(k) of [T 53]: uniform, |ξ_i(k)| ≤ amplitude / k, a pure
/// function of (seed, k), so it needs no saved state. Allocates nothing.
void SelfExcitation(std::uint64_t seed, long k, double amplitude, Eigen::Ref<Eigen::VectorXd> xi);

}  // namespace taskff
