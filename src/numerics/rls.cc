#include "src/numerics/rls.h"

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "src/io/json_util.h"

namespace taskff {

bool RlsOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(forgetting > 0 && forgetting <= 1))
    os << "forgetting must be in (0, 1], got " << forgetting;
  else if (!Positive(delta))
    os << "delta must be positive, got " << delta;
  else if (!NonNegative(deadzone))
    os << "deadzone must be ≥ 0, got " << deadzone;
  if (why != nullptr) *why = os.str();
  return os.str().empty();
}

RecursiveLeastSquares::RecursiveLeastSquares(int m, int n, const RlsOptions& options)
    : options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("recursive least squares: " + why);
  if (m < 1 || n < 1) {
    throw std::invalid_argument("recursive least squares: sizes must be ≥ 1, got " +
                                std::to_string(m) + " × " + std::to_string(n));
  }
  p_.resize(n, n);
  px_.resize(n);
  e_.resize(m);
  ResetCovariance();
}

void RecursiveLeastSquares::ResetCovariance() {
  p_.setIdentity();
  p_ /= options_.delta;
}

RlsStatus RecursiveLeastSquares::Update(Eigen::Ref<Eigen::MatrixXd> theta,
                                        const Eigen::Ref<const Eigen::VectorXd>& x,
                                        const Eigen::Ref<const Eigen::VectorXd>& y,
                                        Eigen::Ref<Eigen::VectorXd> e) {
  e = y;
  e.noalias() -= theta * x;
  if (!(e.norm() > options_.deadzone)) return RlsStatus::kInsideDeadzone;
  return UpdateWithError(theta, x, e);
}

RlsStatus RecursiveLeastSquares::UpdateWithError(Eigen::Ref<Eigen::MatrixXd> theta,
                                                 const Eigen::Ref<const Eigen::VectorXd>& x,
                                                 const Eigen::Ref<const Eigen::VectorXd>& e) {
  px_.noalias() = p_.selfadjointView<Eigen::Lower>() * x;
  const double denominator = options_.forgetting + x.dot(px_);
  if (!(denominator > 0) || !std::isfinite(denominator)) return RlsStatus::kRejected;
  // Θ += e gᵀ with g = Px / denominator.
  e_ = e / denominator;
  theta.noalias() += e_ * px_.transpose();
  // P = (P − (Px)(Px)ᵀ / denominator) / λ, lower triangle only.
  p_.selfadjointView<Eigen::Lower>().rankUpdate(px_, -1.0 / denominator);
  if (options_.forgetting != 1.0) p_.triangularView<Eigen::Lower>() *= 1.0 / options_.forgetting;
  return RlsStatus::kUpdated;
}

Eigen::MatrixXd RecursiveLeastSquares::Covariance() const {
  Eigen::MatrixXd full = p_.selfadjointView<Eigen::Lower>();
  return full;
}

void RecursiveLeastSquares::SetCovariance(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                          const std::string& what) {
  if (p.rows() != p_.rows() || p.cols() != p_.cols()) {
    throw std::invalid_argument(what + ": expected " + std::to_string(p_.rows()) + " × " +
                                std::to_string(p_.cols()) + ", got " + std::to_string(p.rows()) +
                                " × " + std::to_string(p.cols()));
  }
  if (!p.isApprox(p.transpose(), 0.0) || !p.allFinite())
    throw std::invalid_argument(what + ": not symmetric and finite");
  p_ = p;
}

}  // namespace taskff
