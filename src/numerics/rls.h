// Recursive least squares for a matrix of parameters, y ≈ Θ x (SPEC §8).
//
// Θ is m × n, x ∈ R^n, y ∈ R^m; every row of Θ shares the one covariance P (n × n),
// since every row sees the same regressor. Start Θ = 0, P = I/δ. One step with the
// prediction error e = y − Θx:
//   g = P x / (λ + xᵀ P x),   Θ += e gᵀ,   P = (P − g xᵀ P) / λ.
// With no deadzone this is exactly the weighted ridge solution
//   Θ = argmin Σ_k λ^(N−k) ‖y_k − Θ x_k‖² + λ^N δ ‖Θ‖²_F,
// the reference of the tests. The deadzone skips a step (no forgetting either) when
// ‖e‖ ≤ Δ, as [T 55] does for the projection.
//
// Round-off: P is kept symmetric by construction — only its lower triangle is stored
// and updated, as the rank-one downdate P −= (Px)(Px)ᵀ / (λ + xᵀPx), and every product
// reads it as a self-adjoint view. This halves the update's work and removes the
// asymmetry that makes the textbook form drift. Positive definiteness is guarded, not
// assumed: a step whose denominator λ + xᵀPx is not positive and finite is refused
// (kRejected), leaving Θ and P as they were. A square-root (or UD) form would keep P
// positive definite in every case, at about twice the work per step; the guard plus the
// symmetric form has been enough on the ranges here (P0 = I/δ, λ ≥ 0.9; see the tests).
//
// Per-step work is O(n² + mn); a step allocates nothing.
#pragma once

#include <Eigen/Core>
#include <string>

namespace taskff {

struct RlsOptions {
  double forgetting = 1.0;  // λ ∈ (0, 1]: weight λ^(N−k) on the k-th of N data points
  double delta = 1e-3;      // prior P0 = I/δ, δ > 0: the ridge weight on ‖Θ‖²_F
  double deadzone = 0.0;    // Δ ≥ 0: no step when ‖y − Θx‖ ≤ Δ
  bool IsValid(std::string* why) const;
};

enum class RlsStatus {
  kUpdated,         // Θ and P changed
  kInsideDeadzone,  // ‖e‖ ≤ Δ: nothing changed
  kRejected,        // λ + xᵀPx not positive and finite: nothing changed
};

/// The covariance P and the update rule; Θ lives with its owner and is passed in, so
/// that a learner can switch between this and the projection [T 54] on the same Θ.
class RecursiveLeastSquares {
 public:
  /// P = I/δ (n × n); Θ's rows m. Throws std::invalid_argument on bad options or sizes.
  RecursiveLeastSquares(int m, int n, const RlsOptions& options);

  /// One step on the pair (x, y): e = y − Θx, then the update above. e receives the
  /// prediction error (before the step). Allocates nothing.
  RlsStatus Update(Eigen::Ref<Eigen::MatrixXd> theta, const Eigen::Ref<const Eigen::VectorXd>& x,
                   const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::Ref<Eigen::VectorXd> e);
  /// The same step with the error given: Θ += e gᵀ (for the control update, whose
  /// target is Θx + e). No deadzone. Allocates nothing.
  RlsStatus UpdateWithError(Eigen::Ref<Eigen::MatrixXd> theta,
                            const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& e);

  /// The full symmetric covariance (allocates; for tests, inspection and saving).
  Eigen::MatrixXd Covariance() const;
  /// Sets P (n × n, symmetric); throws std::invalid_argument naming `what` otherwise.
  void SetCovariance(const Eigen::Ref<const Eigen::MatrixXd>& p, const std::string& what);
  /// Resets P to I/δ (a restart of the estimator's confidence; Θ is the owner's).
  void ResetCovariance();
  const RlsOptions& options() const { return options_; }

 private:
  RlsOptions options_;
  Eigen::MatrixXd p_;   // n × n, lower triangle holds P (the upper is not read)
  Eigen::VectorXd px_;  // n, workspace P x
  Eigen::VectorXd e_;   // m, workspace
};

}  // namespace taskff
