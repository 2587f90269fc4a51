// Sensitivity update [S 5] (Problem 3): model-based Jacobian, online update of K.
//
// Offline (from the context's model): node optima U*(Q_j) and Jacobians G*(Q_j), as for
// fixed interpolation; K0 = [U*_j] H⁻¹ [S 41]; Γ = [vec G*_j] H⁻¹ [S 57], so
// Ĝ(p) = reshape(Γ Φ(p)). Online, after task k with U = K Φ(p) and measured Y:
//   ΔU = −(Ĝ(p)ᵀĜ(p) + (ρ+μ)I)⁻¹ (Ĝ(p)ᵀ Y + ρ U)           [S 60]
//   if ‖ΔU‖ > Δ:  K += ΔU Φ(p)ᵀ / ‖Φ(p)‖²                    [S 63] (errata: +)
//
// Options: kernel, nodes, width; rho, mu, deadzone (online); "offline": the LM
// options of the node optima (rho defaults to the online rho).
#pragma once

#include <Eigen/Cholesky>
#include <utility>

#include "learners/learner.h"
#include "src/numerics/rbf.h"
#include "src/plants/lm.h"

namespace taskff {

class SensitivityLearner final : public Learner {
 public:
  SensitivityLearner(const Json& options, const LearnerContext& context);
  /// Validates the options only (no offline work).
  static void CheckOptions(const Json& options, const LearnerContext& context);

  using Learner::Predict;  // the allocating conveniences
  using Learner::Propose;

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "sensitivity";
  std::string name() const override { return kName; }
  std::unique_ptr<Learner> Clone() const override {
    return std::make_unique<SensitivityLearner>(*this);
  }
  Json options() const override { return options_; }
  void Propose(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> u) override;
  void Predict(const Eigen::Ref<const Eigen::VectorXd>& p,
               Eigen::Ref<Eigen::VectorXd> u) const override;
  Outcome Observe(const Eigen::Ref<const Eigen::VectorXd>& p,
                  const Eigen::Ref<const Eigen::VectorXd>& u, const TaskResult& result) override;

  const Eigen::MatrixXd& weights() const { return k_; }
  /// Ĝ(p), NY × NU.
  Eigen::MatrixXd Jacobian(const Eigen::Ref<const Eigen::VectorXd>& p) const;

 protected:
  Json State() const override;
  void SetState(const Json& state) override;

 private:
  struct Config;
  SensitivityLearner(Config config, const LearnerContext& context, std::in_place_t);

  Json options_;
  RbfNetwork net_;
  double rho_, mu_, deadzone_;
  Eigen::MatrixXd k_;      // NU × Na (state)
  Eigen::MatrixXd gamma_;  // NY·NU × Na, column-major vec of Ĝ (fixed offline)
  // Workspace.
  Eigen::VectorXd phi_, gvec_, du_;
  Eigen::MatrixXd a_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace taskff
