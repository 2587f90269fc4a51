#include "src/numerics/certainty_equivalent.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

#include "src/io/json_util.h"

namespace taskff {

bool CertaintyEquivalentOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!NonNegative(rho))
    os << "rho must be ≥ 0, got " << rho;
  else if (!NonNegative(mu))
    os << "mu must be ≥ 0, got " << mu;
  else if (!Positive(ridge))
    os << "ridge must be positive, got " << ridge;
  if (why != nullptr) *why = os.str();
  return os.str().empty();
}

CertaintyEquivalentSolver::CertaintyEquivalentSolver(int nu, int na, int capacity)
    : nu_(nu), na_(na) {
  if (nu < 1 || na < 1)
    throw std::invalid_argument("certainty-equivalent solve: NU and Na must be ≥ 1");
  capacity = std::max(1, capacity);
  phi_.resize(na, capacity);
  gtg_.resize(nu * nu, capacity);
  gtz_.resize(nu, capacity);
  ztz_.resize(capacity);
  blocks_.resize(nu * nu, na * (na + 1) / 2);
  a_.resize(nu * na, nu * na);
  b_.resize(nu * na);
  llt_.compute(Eigen::MatrixXd::Identity(1, 1));  // a defined status for copies
}

void CertaintyEquivalentSolver::Grow() {
  const Eigen::Index capacity = 2 * phi_.cols();
  phi_.conservativeResize(Eigen::NoChange, capacity);
  gtg_.conservativeResize(Eigen::NoChange, capacity);
  gtz_.conservativeResize(Eigen::NoChange, capacity);
  ztz_.conservativeResize(capacity);
}

void CertaintyEquivalentSolver::Add(const Eigen::Ref<const Eigen::VectorXd>& phi,
                                    const Eigen::Ref<const Eigen::MatrixXd>& g,
                                    const Eigen::Ref<const Eigen::VectorXd>& z) {
  if (phi.size() != na_ || g.cols() != nu_ || g.rows() != z.size()) {
    throw std::invalid_argument("certainty-equivalent solve: task of the wrong size");
  }
  if (size_ == phi_.cols()) Grow();
  phi_.col(size_) = phi;
  Eigen::Map<Eigen::MatrixXd>(gtg_.col(size_).data(), nu_, nu_).noalias() = g.transpose() * g;
  gtz_.col(size_).noalias() = g.transpose() * z;
  ztz_[size_] = z.squaredNorm();
  ++size_;
}

// a_ (lower triangle) and b_ of the normal equations in the header.
void CertaintyEquivalentSolver::Assemble(const CertaintyEquivalentOptions& o,
                                         const Eigen::Ref<const Eigen::MatrixXd>& k_old) {
  const auto phi = phi_.leftCols(size_);
  w_.resize(size_, na_ * (na_ + 1) / 2);
  for (int j = 0, col = 0; j < na_; ++j) {
    for (int l = j; l < na_; ++l, ++col)
      w_.col(col) = phi.row(j).transpose().cwiseProduct(phi.row(l).transpose());
  }
  blocks_.noalias() = gtg_.leftCols(size_) * w_;
  const Eigen::MatrixXd phiphi = phi * phi.transpose();  // Na × Na, for the ρ and μ terms
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(nu_, nu_);
  for (int j = 0, col = 0; j < na_; ++j) {
    for (int l = j; l < na_; ++l, ++col) {
      // Block (l, j) of the lower triangle is the transpose of block (j, l).
      Eigen::Map<const Eigen::MatrixXd> block(blocks_.col(col).data(), nu_, nu_);
      a_.block(nu_ * l, nu_ * j, nu_, nu_) =
          block.transpose() + (o.rho + o.mu) * phiphi(j, l) * eye;
    }
  }
  a_.diagonal().array() += o.ridge;
  // The right side for the change ΔK = K − K_old: minus the cost's gradient at K_old,
  // Σ_k (Ĝ_kᵀẐ_k + (Ĝ_kᵀĜ_k + ρI) K_old Φ_k) Φ_kᵀ. Solving for ΔK rather than K keeps
  // the round-off of this ill-conditioned system proportional to the gradient: solved for
  // K, the error in directions the tasks do not reach grew with ‖K‖ at every solve.
  Eigen::MatrixXd gradient_u = gtz_.leftCols(size_);  // NU × S
  Eigen::VectorXd u_old(nu_);
  for (int s = 0; s < size_; ++s) {
    u_old.noalias() = k_old * phi.col(s);
    gradient_u.col(s).noalias() +=
        Eigen::Map<const Eigen::MatrixXd>(gtg_.col(s).data(), nu_, nu_) * u_old;
    gradient_u.col(s) += o.rho * u_old;
  }
  Eigen::MatrixXd rhs = -gradient_u * phi.transpose();  // NU × Na
  b_ = Eigen::Map<const Eigen::VectorXd>(rhs.data(), rhs.size());
}

bool CertaintyEquivalentSolver::Solve(const CertaintyEquivalentOptions& options,
                                      const Eigen::Ref<const Eigen::MatrixXd>& k_old,
                                      Eigen::MatrixXd* k) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("certainty-equivalent solve: " + why);
  if (k_old.rows() != nu_ || k_old.cols() != na_) {
    throw std::invalid_argument("certainty-equivalent solve: K_old must be NU × Na");
  }
  if (size_ == 0) return false;
  Assemble(options, k_old);
  llt_.compute(a_);  // reads the lower triangle only
  if (llt_.info() != Eigen::Success) return false;
  llt_.solveInPlace(b_);
  if (!b_.allFinite()) return false;
  *k = k_old + Eigen::Map<const Eigen::MatrixXd>(b_.data(), nu_, na_);
  return true;
}

double CertaintyEquivalentSolver::ModelCost(const Eigen::Ref<const Eigen::MatrixXd>& k,
                                            double rho) const {
  double cost = 0;
  Eigen::VectorXd u(nu_);
  for (int s = 0; s < size_; ++s) {
    u.noalias() = k * phi_.col(s);
    Eigen::Map<const Eigen::MatrixXd> gtg(gtg_.col(s).data(), nu_, nu_);
    cost += ztz_[s] + 2 * gtz_.col(s).dot(u) + u.dot(gtg * u) + rho * u.squaredNorm();
  }
  return cost;
}

}  // namespace taskff
