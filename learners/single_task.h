// Single-task learning [S 4], [T II] (Problem 2): one fixed task p, repeated.
//
// Levenberg–Marquardt with a constant μ [S 44], the one solver's damped step
// (src/numerics/levenberg_marquardt.h, DampedStep):
//   U ← U − ((ρ+μ)I + ĜᵀĜ)⁻¹ (ρU + Ĝᵀ Ŷ)
// with the Jacobian estimate Ĝ from one of:
//   "given":      fixed, by finite differences of the context's model at (p, U = 0);
//                 Ŷ = the measured Y. Converges if σ̄(Ĝ − G) < 2ρ/√(ρ+μ) [S 48].
//   "broyden":    starts from the model's Ĝ (zero without a model) and is updated after
//                 every task with s = U_k − U_{k−1}, w = Y_k − Y_{k−1} [S 50]:
//                 Ĝ += (w − Ĝ s) sᵀ / (c² + ‖s‖²); Ŷ = the measured Y.
//   "projection": the affine model θ = [Ẑ/c, Ĝ], W = [c; U], from zero, by the one-step
//                 projection update with deadzone θ += a (Y − θW) Wᵀ/‖W‖² [S 52], [T 10,
//                 16]; the step [T 11] uses the model's Ŷ = ĜU + Ẑ and is taken before
//                 the next task, so inside the deadzone the state is unchanged.
// The applied input is U + ξ(k), |ξ_i(k)| ≤ a/k (self-excitation, needed by
// "projection" to identify Ĝ).
//
// Options: task (the fixed p; default: the first one proposed for), jacobian, rho, mu,
// c, deadzone, excitation, excitation_decay (inverse_k | none), seed, fd_step (for
// "given"/"broyden").
#pragma once

#include "learners/learner.h"
#include "src/numerics/levenberg_marquardt.h"

namespace taskff {

class SingleTaskLearner final : public LearnerBase<SingleTaskLearner> {
 public:
  enum class Jacobian { kGiven, kBroyden, kProjection };

  SingleTaskLearner(const Json& options, const LearnerContext& context);

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "single_task";
  static constexpr char kDescription[] =
      "Levenberg–Marquardt on one task, with a given, Broyden-updated or projection-estimated "
      "Jacobian [S 44]";
  /// Replaces Ĝ (the "given" and "broyden" variants), e.g. with a known Jacobian.
  void SetJacobian(const Eigen::Ref<const Eigen::MatrixXd>& g);
  const Eigen::MatrixXd& jacobian() const { return g_; }
  const Eigen::VectorXd& input() const { return u_; }  // the learned U

 protected:
  void DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) override;
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override;
  Outcome DoObserve(const TaskRecord& task) override;
  Json DoSaveState() const override;
  void DoLoadState(const Json& state) override;

 private:
  struct Config;
  SingleTaskLearner(const Config& config, const LearnerContext& context, std::in_place_t);
  // The one task: set by the first call, refused if another comes.
  void CheckOneTask(const Eigen::Ref<const Eigen::VectorXd>& p);
  void LmStep(const Eigen::Ref<const Eigen::VectorXd>& base,
              const Eigen::Ref<const Eigen::VectorXd>& y);

  Jacobian variant_;
  double rho_, mu_, c_, deadzone_, excitation_, fd_step_;
  std::uint64_t seed_;
  bool decay_ = true;  // |ξ(k)| ≤ a/k, or ≤ a
  // State.
  bool has_task_ = false;
  Eigen::VectorXd task_;   // np
  Eigen::VectorXd u_;      // NU: the learned U
  Eigen::MatrixXd g_;      // NY × NU: Ĝ
  Eigen::MatrixXd theta_;  // NY × (NU+1): [Ẑ/c, Ĝ] ("projection")
  bool has_previous_ = false;
  Eigen::VectorXd u_prev_;  // NU ("broyden")
  Eigen::VectorXd y_prev_;  // NY
  long tasks_ = 0;
  // Workspace.
  Eigen::VectorXd w_, e_, s_, yhat_, xi_;
  DampedStep step_;
};

}  // namespace taskff
