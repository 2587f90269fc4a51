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

#include "learners/learner_toolkit.h"
#include "src/numerics/rbf.h"
#include "src/plants/task_plan.h"

namespace taskff {

class SensitivityLearner final : public LearnerBase<SensitivityLearner> {
 public:
  SensitivityLearner(const Json& options, const LearnerContext& context);
  /// Validates the options only (no offline work).
  static void CheckOptions(const Json& options, const LearnerContext& context);

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "sensitivity";
  static constexpr char kDescription[] =
      "the sensitivity update: K corrected along the model's Jacobians interpolated over p [S 60, "
      "63]";
  const Eigen::MatrixXd& weights() const { return k_; }
  /// Ĝ(p), NY × NU.
  Eigen::MatrixXd Jacobian(const Eigen::Ref<const Eigen::VectorXd>& p) const;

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
  SensitivityLearner(Config config, const LearnerContext& context, std::in_place_t);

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
