// Levenberg–Marquardt, the one solver of taskff's least-squares fits, in the manner of
// Ceres' tiny_solver.h: Options with their defaults, a Summary with a Status, the loop
// apart from the problem. After Marquardt (1963), with the damping rule of Nielsen (1999)
// (Madsen, Nielsen and Tingleff, "Methods for non-linear least squares problems", 2004).
//
// The problem owns its model and its linear algebra (a dense NU × NU system for one task,
// the certainty-equivalent solve over many for best_fit); the solver owns the iteration:
//   cost c₀ given; for each iteration (one linearization, e.g. fresh Jacobians):
//     g = Linearize();  stop if g ≤ gradient_tolerance · g₀, or (kNoLinearization) if g is
//     not a number (a perturbed evaluation failed: the problem's model is not usable there)
//     for at most max_attempts damped solves, μ from the damping rule:
//       a trial point from the damped model (μ); accepted if its true cost c < the cost,
//       else μ grows and the model is solved again
//     stop (kNoDescent) if no attempt was accepted; stop (kCostConverged) if the accepted
//     step lowered the cost by ≤ cost_tolerance · c; stop (kStepConverged) if ‖Δx‖ ≤
//     step_tolerance · (‖x‖ + step_tolerance); stop (kMaxIterations) after max_iterations.
// The damping rules: kFixedFactors, μ ÷ 3 on an accepted step and × 4 on a rejected one
// (offline per-task fits: node optima, the ceiling); kGainRatio, Nielsen's
// μ ← μ · max(1/3, 1 − (2r − 1)³) with r the gain ratio (actual over predicted decrease)
// and ν ← 2 on an accepted step, μ ← μν, ν ← 2ν on a rejected one (best_fit, whose damping
// must be able to fall far below the weakest curvature: SPEC §8).
//
// DampedStep is the step itself for one task's model Y ≈ Y₀ + G ΔU [S 44], [T 50]:
//   s = −(GᵀG + (ρ + μ)I)⁻¹ (GᵀY + ρU),
// the minimizer of ‖Y + G s‖² + ρ‖U + s‖² + μ‖s‖², with its workspace sized once.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "src/io/enum_names.h"

namespace taskff {

struct LevenbergMarquardtOptions {
  enum class Damping {
    kFixedFactors,  // μ ÷ 3 accepted, × 4 rejected
    kGainRatio,     // Nielsen (1999)
  };
  int max_iterations = 30;        // linearizations at most
  int max_attempts = 12;          // damped solves per linearization before kNoDescent
  double initial_damping = 1e-4;  // μ₀ (in the problem's units: scale it to its curvature)
  double min_damping = 1e-300;    // μ ≥ this, always
  Damping damping = Damping::kFixedFactors;
  double cost_tolerance = 1e-12;  // converged: an accepted step lowers c by ≤ this · c
  double gradient_tolerance = 0;  // converged: g ≤ this · g₀ (0: not checked)
  double step_tolerance = 0;  // converged: ‖Δx‖ ≤ this · (‖x‖ + this) (0: not checked)
  bool IsValid(std::string* why) const;
};

enum class LmStatus {
  kCostConverged,      // an accepted step lowered the cost by at most cost_tolerance of it
  kGradientConverged,  // the gradient fell to gradient_tolerance of its first value
  kStepConverged,      // the step fell below step_tolerance
  kNoDescent,          // no damping of max_attempts gave a lower cost
  kMaxIterations,      // max_iterations linearizations, no tolerance met
  kFailed,             // the problem could not be evaluated at the start
  kNoLinearization,    // a linearization failed (NaN): stopped at the last accepted point
};
inline constexpr EnumName<LmStatus> kLmStatusNames[] = {
    {LmStatus::kCostConverged, "cost"},
    {LmStatus::kGradientConverged, "gradient"},
    {LmStatus::kStepConverged, "step"},
    {LmStatus::kNoDescent, "no_descent"},
    {LmStatus::kMaxIterations, "max_iterations"},
    {LmStatus::kFailed, "failed"},
    {LmStatus::kNoLinearization, "no_linearization"}};
const char* ToString(LmStatus status);

struct LevenbergMarquardtSummary {
  LmStatus status = LmStatus::kFailed;
  int iterations = 0;            // linearizations
  std::vector<double> cost;      // [0] at the start, then after each accepted step
  std::vector<double> damping;   // μ of each accepted step
  std::vector<double> gradient;  // at each linearization
  /// Stopped by a tolerance (the cost, the gradient or the step).
  bool converged() const {
    return status == LmStatus::kCostConverged || status == LmStatus::kGradientConverged ||
           status == LmStatus::kStepConverged;
  }
};

/// A least-squares problem as the solver sees it: a current point and a trial point.
class LeastSquaresProblem {
 public:
  virtual ~LeastSquaresProblem() = default;
  /// Linearizes at the current point (fresh Jacobians, for instance); returns the size of
  /// the gradient there (any consistent norm; NaN if the linearization failed).
  virtual double Linearize() = 0;
  /// Solves the model damped by μ for a trial point; false if the solve failed.
  virtual bool SolveDamped(double mu) = 0;
  /// The true cost at the trial point, +∞ if it cannot be evaluated (a diverged task).
  virtual double TrialCost() = 0;
  /// The gain ratio of the trial: the actual decrease `actual` over the model's (kGainRatio).
  virtual double GainRatio(double actual) const = 0;
  /// Makes the trial point the current one.
  virtual void AcceptTrial() = 0;
  /// ‖Δx‖ of the step just accepted and ‖x‖ after it (for step_tolerance).
  virtual double StepNorm() const = 0;
  virtual double ParameterNorm() const = 0;
};

/// Minimizes from the current point, whose cost is `cost`. Throws std::invalid_argument
/// on bad options; a NaN or infinite start gives kFailed.
LevenbergMarquardtSummary MinimizeLeastSquares(LeastSquaresProblem* problem, double cost,
                                               const LevenbergMarquardtOptions& options);

/// The damped Gauss–Newton step of one task (header). Allocates nothing after construction.
class DampedStep {
 public:
  explicit DampedStep(int nu);
  /// *s = −(GᵀG + (ρ + μ)I)⁻¹ (GᵀY + ρU) for G (NY × NU), Y (NY), U (NU); false (s
  /// unchanged) if the matrix is not positive definite. The factorization is LDLᵀ (robust
  /// where GᵀG is singular and ρ + μ tiny).
  bool Compute(const Eigen::Ref<const Eigen::MatrixXd>& g,
               const Eigen::Ref<const Eigen::VectorXd>& y,
               const Eigen::Ref<const Eigen::VectorXd>& u, double rho, double mu,
               Eigen::Ref<Eigen::VectorXd> s);
  /// The same from GᵀG and the gradient b = GᵀY + ρU, kept by a caller that solves one
  /// linearization for several μ: *s = −(GᵀG + (ρ + μ)I)⁻¹ b.
  bool FromNormal(const Eigen::Ref<const Eigen::MatrixXd>& gtg,
                  const Eigen::Ref<const Eigen::VectorXd>& b, double rho, double mu,
                  Eigen::Ref<Eigen::VectorXd> s);

 private:
  Eigen::MatrixXd gtg_;  // NU × NU
  Eigen::MatrixXd a_;    // NU × NU
  Eigen::VectorXd b_;    // NU
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

}  // namespace taskff
