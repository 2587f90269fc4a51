// The numerics layer (src/numerics/, taskff_numerics): RBF networks, B-splines, least
// squares (RLS, the certainty-equivalent solve), the change detector, task boxes and
// random streams; plain mathematics on Eigen, above io only.
//
// Radial basis function networks on a uniform grid over a task box ([S 3], [T V]).
//
// Kernels [S 25] of r = ‖p − Q_j‖ and width d: Gaussian exp(−r²/d²), Hardy
// multiquadric (1 + r²/d²)^{1/2}, inverse multiquadric (1 + r²/d²)^{−1/2}. Centers Q_j on
// a uniform grid with the given number of nodes per axis (first axis fastest).
// The width may differ per axis, d_a, for task parameters of different ranges (a payload
// in kg next to angles in rad): r²/d² is then Σ_a (p_a − Q_ja)²/d_a², computed as
// Σ_a ((p_a − Q_ja)·d_1/d_a)² / d_1², so that equal widths give the isotropic numbers
// bit for bit.
// Regressor Φ(p) = [h(p − Q_1) … h(p − Q_Na)]ᵀ [S 33]. Also: exact interpolation
// K = [U_1 … U_Na] H⁻¹ [S 41, 42], the regularized batch fit θ = 𝐘Φᵀ(αI + ΦΦᵀ)⁻¹
// [S 32], and the recursive projection update with deadzone [S 36, 38]. Systems are
// solved by factorization, never by an explicit inverse.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "src/io/enum_names.h"
#include "src/numerics/task_box.h"

namespace taskff {

enum class RbfKernel { kGaussian, kMultiquadric, kInverseMultiquadric };
inline constexpr EnumName<RbfKernel> kRbfKernelNames[] = {
    {RbfKernel::kGaussian, "gaussian"},
    {RbfKernel::kMultiquadric, "multiquadric"},
    {RbfKernel::kInverseMultiquadric, "inverse_multiquadric"}};
const char* ToString(RbfKernel kernel);
/// Throws std::invalid_argument naming the value.
RbfKernel ParseRbfKernel(const std::string& name);

/// The most nodes a network may have (the learners allow far fewer; this guards the
/// count's arithmetic and the centers' memory for any caller).
inline constexpr int kMaxRbfNodes = 1000000;
/// The product of nodes_per_axis (entries below 1 count as 1), saturated at cap + 1 so
/// that it cannot overflow: "more than cap" is a comparison with cap.
long long NodeCount(const std::vector<int>& nodes_per_axis, long long cap);

class RbfNetwork {
 public:
  /// nodes_per_axis: one entry ≥ 1 per box dimension (an axis with 1 node puts it at
  /// the middle), at most kMaxRbfNodes in all; width d > 0. Throws std::invalid_argument
  /// on bad arguments.
  RbfNetwork(const TaskBox& box, std::vector<int> nodes_per_axis, double width,
             RbfKernel kernel = RbfKernel::kGaussian);
  /// The same with one width d_a > 0 per box dimension.
  RbfNetwork(const TaskBox& box, std::vector<int> nodes_per_axis, std::vector<double> widths,
             RbfKernel kernel = RbfKernel::kGaussian);

  int size() const { return static_cast<int>(centers_.rows()); }  // Na
  int dim() const { return static_cast<int>(centers_.cols()); }   // Np
  double width() const { return widths_[0]; }                     // d_1
  const std::vector<double>& widths() const { return widths_; }   // d_a, one per axis
  RbfKernel kernel() const { return kernel_; }
  const std::vector<int>& nodes_per_axis() const { return nodes_; }
  const Eigen::MatrixXd& centers() const { return centers_; }  // Na × Np, a row per node

  /// The kernel h as a function of r², the squared distance in units of the first axis
  /// (Σ_a ((p_a − Q_ja)·d_1/d_a)²).
  double Kernel(double r2) const;
  /// Φ(p) into phi (Na). Allocates nothing.
  void Regressor(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> phi) const;
  Eigen::VectorXd Regressor(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Interpolation matrix H = {h(Q_i − Q_j)} [S 42], Na × Na.
  Eigen::MatrixXd InterpolationMatrix() const;

 private:
  std::vector<int> nodes_;
  std::vector<double> widths_;  // d_a
  Eigen::VectorXd scale_;       // d_1/d_a (all 1 when isotropic)
  RbfKernel kernel_;
  Eigen::MatrixXd centers_;  // Na × Np
};

struct SolveReport {
  double condition_number = 0;  // 2-norm condition of the system matrix
};

/// Exact interpolation [S 41]: weights W (n × Na) with W Φ(Q_j) = values.col(j) for
/// every node. values: n × Na. Throws std::runtime_error if H is singular (condition
/// above 1e14), with the condition number in the message.
Eigen::MatrixXd InterpolateAtNodes(const RbfNetwork& net,
                                   const Eigen::Ref<const Eigen::MatrixXd>& values,
                                   SolveReport* report = nullptr);

/// Regularized batch fit [S 32]: θ = 𝐘 Φᵀ (α I + Φ Φᵀ)⁻¹ for samples p_i (columns of
/// points, Np × N) and outputs 𝐘 (n × N). α ≥ 0; throws if the system is singular.
Eigen::MatrixXd FitRegularized(const RbfNetwork& net,
                               const Eigen::Ref<const Eigen::MatrixXd>& points,
                               const Eigen::Ref<const Eigen::MatrixXd>& outputs, double alpha,
                               SolveReport* report = nullptr);

/// Recursive projection update with deadzone [S 36, 38]:
///   e = y − θ x;  if ‖e‖ > deadzone: θ += e xᵀ / (α + ‖x‖²).
/// Returns true if θ changed. e receives the prediction error. Allocates nothing.
bool ProjectionUpdate(Eigen::Ref<Eigen::MatrixXd> theta, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& y, double deadzone, double alpha,
                      Eigen::Ref<Eigen::VectorXd> e);

}  // namespace taskff
