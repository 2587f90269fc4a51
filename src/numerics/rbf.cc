#include "src/numerics/rbf.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "src/numerics/svd.h"

namespace taskff {

const char* ToString(RbfKernel kernel) { return NameOf(kernel, kRbfKernelNames); }

RbfKernel ParseRbfKernel(const std::string& name) {
  if (const auto k = ValueOf(name, kRbfKernelNames)) return *k;
  throw std::invalid_argument("kernel must be " + NamesOf(kRbfKernelNames) + ", got '" + name +
                              "'");
}

RbfNetwork::RbfNetwork(const TaskBox& box, std::vector<int> nodes_per_axis, double width,
                       RbfKernel kernel)
    : RbfNetwork(box, std::move(nodes_per_axis), std::vector<double>(box.dim(), width), kernel) {}

long long NodeCount(const std::vector<int>& nodes_per_axis, long long cap) {
  long long product = 1;
  for (int n : nodes_per_axis) product = std::min(product * std::max(n, 1), cap + 1);
  return product;
}

RbfNetwork::RbfNetwork(const TaskBox& box, std::vector<int> nodes_per_axis,
                       std::vector<double> widths, RbfKernel kernel)
    : nodes_(std::move(nodes_per_axis)), widths_(std::move(widths)), kernel_(kernel) {
  std::ostringstream why;
  if (static_cast<int>(nodes_.size()) != box.dim()) {
    why << "RBF grid: nodes has " << nodes_.size() << " entries, the task box has " << box.dim()
        << " dimensions";
  } else if (nodes_.empty()) {
    why << "RBF grid: empty grid";
  } else if (widths_.size() != nodes_.size()) {
    why << "RBF width: " << widths_.size() << " entries, the task box has " << box.dim()
        << " dimensions";
  }
  for (std::size_t a = 0; a < widths_.size() && why.str().empty(); ++a) {
    if (!(widths_[a] > 0) || !std::isfinite(widths_[a])) {
      why << "RBF width must be positive, got " << widths_[a];
      if (widths_.size() > 1) why << " on axis " << a + 1;
    }
  }
  for (std::size_t i = 0; i < nodes_.size() && why.str().empty(); ++i) {
    if (nodes_[i] < 1) why << "RBF grid: nodes[" << i << "] = " << nodes_[i] << " must be ≥ 1";
  }
  if (why.str().empty() && NodeCount(nodes_, kMaxRbfNodes) > kMaxRbfNodes)
    why << "RBF grid: more than " << kMaxRbfNodes << " nodes in all";
  if (!why.str().empty()) throw std::invalid_argument(why.str());

  scale_.resize(box.dim());
  for (int a = 0; a < box.dim(); ++a)
    scale_[a] = widths_[a] == widths_[0] ? 1.0 : widths_[0] / widths_[a];
  int total = 1;
  for (int n : nodes_) total *= n;
  centers_.resize(total, box.dim());
  for (int j = 0; j < total; ++j) {
    int rest = j;
    for (int a = 0; a < box.dim(); ++a) {
      const int n = nodes_[a];
      const int i = rest % n;
      rest /= n;
      const double lo = box.lower()[a], hi = box.upper()[a];
      centers_(j, a) = n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n - 1);
    }
  }
}

double RbfNetwork::Kernel(double r2) const {
  const double x = r2 / (widths_[0] * widths_[0]);
  switch (kernel_) {
    case RbfKernel::kGaussian:
      return std::exp(-x);
    case RbfKernel::kMultiquadric:
      return std::sqrt(1.0 + x);
    case RbfKernel::kInverseMultiquadric:
      return 1.0 / std::sqrt(1.0 + x);
  }
  return 0.0;
}

void RbfNetwork::Regressor(const Eigen::Ref<const Eigen::VectorXd>& p,
                           Eigen::Ref<Eigen::VectorXd> phi) const {
  for (int j = 0; j < size(); ++j) {
    double r2 = 0;
    for (int a = 0; a < dim(); ++a) {
      const double d = (p[a] - centers_(j, a)) * scale_[a];
      r2 += d * d;
    }
    phi[j] = Kernel(r2);
  }
}

Eigen::VectorXd RbfNetwork::Regressor(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  Eigen::VectorXd phi(size());
  Regressor(p, phi);
  return phi;
}

Eigen::MatrixXd RbfNetwork::InterpolationMatrix() const {
  Eigen::MatrixXd h(size(), size());
  for (int i = 0; i < size(); ++i) {
    Regressor(centers_.row(i).transpose(), h.col(i));
  }
  return h;
}

namespace {

constexpr double kMaxCondition = 1e14;

void CheckCondition(double cond, const char* what) {
  if (!(cond < kMaxCondition)) {
    std::ostringstream os;
    os << what << " is singular (condition number " << cond << " ≥ " << kMaxCondition
       << "): use fewer nodes, a smaller width or more regularization";
    throw std::runtime_error(os.str());
  }
}

}  // namespace

Eigen::MatrixXd InterpolateAtNodes(const RbfNetwork& net,
                                   const Eigen::Ref<const Eigen::MatrixXd>& values,
                                   SolveReport* report) {
  if (values.cols() != net.size()) {
    std::ostringstream os;
    os << "RBF interpolation: expected values at " << net.size() << " nodes, got " << values.cols();
    throw std::invalid_argument(os.str());
  }
  const Eigen::MatrixXd h = net.InterpolationMatrix();
  const double cond = ConditionNumber(h);
  if (report != nullptr) report->condition_number = cond;
  CheckCondition(cond, "RBF interpolation matrix H");
  // H is symmetric: W H = V  ⇔  H Wᵀ = Vᵀ. LU with partial pivoting serves every
  // kernel (the multiquadric H is not positive definite).
  return h.partialPivLu().solve(values.transpose()).transpose();
}

Eigen::MatrixXd FitRegularized(const RbfNetwork& net,
                               const Eigen::Ref<const Eigen::MatrixXd>& points,
                               const Eigen::Ref<const Eigen::MatrixXd>& outputs, double alpha,
                               SolveReport* report) {
  if (points.rows() != net.dim() || points.cols() != outputs.cols()) {
    std::ostringstream os;
    os << "RBF fit: points must be " << net.dim() << " × N and outputs n × N, got " << points.rows()
       << " × " << points.cols() << " and " << outputs.rows() << " × " << outputs.cols();
    throw std::invalid_argument(os.str());
  }
  if (!(alpha >= 0)) throw std::invalid_argument("RBF fit: alpha must be ≥ 0");
  Eigen::MatrixXd phi(net.size(), points.cols());
  for (Eigen::Index i = 0; i < points.cols(); ++i) net.Regressor(points.col(i), phi.col(i));
  Eigen::MatrixXd a = phi * phi.transpose();
  a.diagonal().array() += alpha;
  const double cond = ConditionNumber(a);
  if (report != nullptr) report->condition_number = cond;
  CheckCondition(cond, "RBF fit matrix αI + ΦΦᵀ");
  return a.ldlt().solve(phi * outputs.transpose()).transpose();
}

bool ProjectionUpdate(Eigen::Ref<Eigen::MatrixXd> theta, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& y, double deadzone, double alpha,
                      Eigen::Ref<Eigen::VectorXd> e) {
  e = y;
  e.noalias() -= theta * x;
  if (!(e.norm() > deadzone)) return false;
  const double denom = alpha + x.squaredNorm();
  if (!(denom > 0)) return false;
  e /= denom;  // scale in place: the outer product then needs no temporary
  theta.noalias() += e * x.transpose();
  e *= denom;
  return true;
}

}  // namespace taskff
