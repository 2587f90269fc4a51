// Adaptive affine RBF learner [S 6], [T III] (Problem 4): starts knowing nothing.
//
// Affine model of the plant, Y ≈ Θ Φ̄(p, U), Φ̄(p, U) = Φ(p) ⊗ [c; U] [T 44, 45], so
// Ĝ(p) = Σ_j φ_j(p) Θ_j[:, 1:] and Ẑ(p) = c Σ_j φ_j(p) Θ_j[:, 0] (Θ_j the j-th block of
// NU + 1 columns). One task k with parameters p, in this order (SPEC §4):
//   Propose:  U0 = K Φ(p); Ŷ = Ĝ U0 + Ẑ;
//             s = −((ρ+μ)I + ĜᵀĜ)⁻¹ (ĜᵀŶ + ρ U0)            [T 52] (errata: Ĝᵀ)
//             K += s Φ(p)ᵀ / ‖Φ(p)‖²;  U = K Φ(p) + ξ(k)     [T 53], |ξ_i(k)| ≤ a/k
//   Observe:  e = Y − Θ Φ̄(p, U); if ‖e‖ > Δ: Θ += e Φ̄ᵀ / ‖Φ̄‖²   [T 54, 55]
// Θ = 0 and K = 0 at the start. Per-task updates allocate nothing.
//
// The least-squares counterparts of both updates (SPEC §8) are options; the papers'
// algorithm above is the default:
//   model_update = rls: Θ by recursive least squares over all tasks (src/numerics/rls.h), with
//     forgetting λ and prior P0 = I/δ, the same deadzone, instead of [T 54];
//   control_update = rls: the same step s, then K by recursive least squares on the
//     pairs (Φ(p), U0 + s): K += s gᵀ, g = P_KΦ/(λ_K + ΦᵀP_KΦ), instead of sΦᵀ/‖Φ‖²;
//   control_update = certainty_equivalent: every N tasks, K minimizes the current
//     model's cost over the tasks seen so far and the task about to run
//     (src/numerics/certainty_equivalent.h: ρ, step bound μ, ridge ε); the projection step
//     [T 52] on the tasks in between (ce_between = projection; none keeps K as the last
//     solve left it: with a small μ the step's weak directions swing K, and the held-out
//     R with it, by up to 4× between solves).
//   detector = cusum (with model_update = rls): a CUSUM on the model's prediction error
//     ‖Y − ΘΦ̄‖ before each update (src/numerics/change_detector.h). On an alarm the plant is
//     taken to have changed: P_Θ (and P_K) restart from I/δ, or are multiplied by
//     detector_inflate, so that the new tasks outweigh the old; Θ and K are kept. The
//     certainty-equivalent set holds task parameters only (its cost is the current model's), so it
//     is kept, unless detector_restart_ce. The task's outcome is "change".
//
// New-task refinement (Refine, SPEC §9): damped Gauss–Newton steps with the model's slope
// Ĝ(p), updated by Broyden's rule [S 50] between runs (GaussNewtonRefinement, learner.h),
// damping refine_mu (default μ).
//
// Options: kernel, nodes, width; rho (ρ), mu (μ), c, deadzone (Δ), excitation (a),
// excitation_decay (inverse_k: |ξ| ≤ a/k as in the papers; none: |ξ| ≤ a), seed (of ξ);
// model_update (projection | rls), forgetting (λ), delta (δ); control_update
// (projection | rls | certainty_equivalent), control_forgetting (λ_K), control_delta
// (δ_K), ce_every (N), ce_ridge (ε), ce_between (projection | none); detector (none | cusum),
// detector_threshold (h), detector_drift, detector_memory, detector_warmup, detector_restart_ce,
// detector_inflate; refine_mu.
#pragma once

#include <Eigen/Cholesky>
#include <optional>
#include <utility>

#include "learners/learner_toolkit.h"
#include "src/numerics/certainty_equivalent.h"
#include "src/numerics/change_detector.h"
#include "src/numerics/rbf.h"
#include "src/numerics/rls.h"

namespace taskff {

class AdaptiveAffine final : public LearnerBase<AdaptiveAffine> {
 public:
  AdaptiveAffine(const Json& options, const LearnerContext& context);

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "adaptive_affine";
  static constexpr char kDescription[] =
      "the papers' learner: an affine RBF model of Y(U) and K learned from nothing, with "
      "self-excitation [T]";
  const RbfNetwork& network() const { return net_; }
  const Eigen::MatrixXd& weights() const { return k_; }    // K, NU × Na
  const Eigen::MatrixXd& model() const { return theta_; }  // Θ, NY × Na(NU+1)
  long tasks() const { return tasks_; }
  /// Ĝ(p), Ẑ(p) of the current model.
  void ModelAt(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::MatrixXd* g,
               Eigen::VectorXd* z) const;

  // The three steps separately, for the benchmark (Propose = UpdateControl + Control).
  void UpdateControl(const Eigen::Ref<const Eigen::VectorXd>& p);  // [T 52] or its LS forms
  void Control(Eigen::Ref<Eigen::VectorXd> u);                     // [T 53]
  bool UpdateModel(const Eigen::Ref<const Eigen::VectorXd>& u,
                   const Eigen::Ref<const Eigen::VectorXd>& y);  // [T 54] or RLS
  /// The certainty-equivalent solve over the tasks seen and p (whatever ce_every says).
  /// Returns false if the solve failed (K unchanged).
  bool SolveCertaintyEquivalent(const Eigen::Ref<const Eigen::VectorXd>& p);

 protected:
  /// UpdateControl, then Control.
  void DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) override;
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override;
  Outcome DoObserve(const TaskRecord& task) override;
  void DoRefine(const TaskRecord& first, Refinement* refinement) const override;
  Json DoSaveState() const override;
  void DoLoadState(const Json& state) override;

 private:
  struct Config;
  AdaptiveAffine(Config config, const LearnerContext& context, std::in_place_t);
  void ModelAtPhi();                                            // g_, z_ from phi_
  void LmStep();                                                // s_ from phi_, g_, z_ [T 52]
  void FillPhiBar(const Eigen::Ref<const Eigen::VectorXd>& u);  // phibar_ from phi_ and u
  bool DetectChange(const Eigen::Ref<const Eigen::VectorXd>&
                        y);  // a detector step on phibar_; restarts on an alarm

  RbfNetwork net_;
  double rho_, mu_, c_, deadzone_, excitation_;
  std::uint64_t seed_;
  bool decay_;  // |ξ(k)| ≤ a/k (the papers') or ≤ a
  enum class ControlUpdate { kProjection, kRls, kCertaintyEquivalent } control_update_;
  int ce_every_;
  bool step_between_;  // the projection step [T 52] on the tasks between solves (ce_between)
  double refine_mu_;   // the refinement's damping (refine_mu, default μ)
  CertaintyEquivalentOptions ce_;
  // State.
  Eigen::MatrixXd k_;      // NU × Na
  Eigen::MatrixXd theta_;  // NY × Na(NU+1)
  long tasks_ = 0;
  std::optional<RecursiveLeastSquares> model_rls_;    // P of Θ, if model_update = rls
  std::optional<RecursiveLeastSquares> control_rls_;  // P_K of K, if control_update = rls
  std::optional<CusumDetector> detector_;             // if detector = cusum
  bool restart_ce_ = false;                           // an alarm also restarts the CE set
  double inflate_ = 0;                                // on an alarm P *= inflate_ (0: P = I/δ)
  Eigen::MatrixXd seen_;  // Np × capacity: the tasks seen (certainty_equivalent)
  long seen_count_ = 0;
  // Workspace, sized once (the certainty-equivalent solver grows with the tasks seen).
  std::optional<CertaintyEquivalentSolver> ce_solver_;
  Eigen::VectorXd phi_;     // Na
  Eigen::VectorXd phibar_;  // Na(NU+1)
  Eigen::MatrixXd g_;       // NY × NU
  Eigen::VectorXd z_;       // NY
  Eigen::VectorXd yhat_;    // NY
  Eigen::VectorXd e_;       // NY
  Eigen::VectorXd u0_;      // NU
  Eigen::VectorXd s_;       // NU
  Eigen::VectorXd xi_;      // NU
  Eigen::MatrixXd a_;       // NU × NU
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace taskff
