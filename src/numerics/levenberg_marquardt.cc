#include "src/numerics/levenberg_marquardt.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace taskff {

bool LevenbergMarquardtOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (max_iterations < 1)
    os << "max_iterations must be ≥ 1, got " << max_iterations;
  else if (max_attempts < 1)
    os << "max_attempts must be ≥ 1, got " << max_attempts;
  else if (!(initial_damping > 0) || !std::isfinite(initial_damping))
    os << "initial_damping must be positive and finite, got " << initial_damping;
  else if (!(min_damping > 0))
    os << "min_damping must be positive, got " << min_damping;
  else if (!(cost_tolerance >= 0) || !(gradient_tolerance >= 0) || !(step_tolerance >= 0))
    os << "the tolerances must be ≥ 0";
  if (why != nullptr) *why = os.str();
  return os.str().empty();
}

const char* ToString(LmStatus status) { return NameOf(status, kLmStatusNames); }

namespace {

// The damping μ and its rule (the header): Accept after an accepted step with its gain
// ratio, Reject after a rejected one.
class Damping {
 public:
  explicit Damping(const LevenbergMarquardtOptions& o)
      : rule_(o.damping), mu_(std::max(o.initial_damping, o.min_damping)), floor_(o.min_damping) {}
  double mu() const { return mu_; }
  void Accept(double gain_ratio) {
    if (rule_ == LevenbergMarquardtOptions::Damping::kFixedFactors) {
      mu_ = std::max(mu_ / 3, floor_);
      return;
    }
    const double r = std::isfinite(gain_ratio) ? std::clamp(gain_ratio, 0.0, 1.0) : 0.0;
    mu_ = std::max(floor_, mu_ * std::max(1.0 / 3, 1 - std::pow(2 * r - 1, 3)));
    growth_ = 2;
  }
  void Reject() {
    if (rule_ == LevenbergMarquardtOptions::Damping::kFixedFactors) {
      mu_ *= 4;
      return;
    }
    mu_ = std::min(mu_ * growth_, 1e300);
    growth_ = std::min(2 * growth_, 1e30);
  }

 private:
  LevenbergMarquardtOptions::Damping rule_;
  double mu_, floor_, growth_ = 2;
};

}  // namespace

LevenbergMarquardtSummary MinimizeLeastSquares(LeastSquaresProblem* problem, double cost,
                                               const LevenbergMarquardtOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("Levenberg–Marquardt options: " + why);
  LevenbergMarquardtSummary summary;
  if (!std::isfinite(cost)) return summary;  // kFailed
  summary.cost.push_back(cost);
  Damping damping(o);
  for (int iteration = 1;; ++iteration) {
    if (iteration > o.max_iterations) {
      summary.status = LmStatus::kMaxIterations;
      break;
    }
    summary.iterations = iteration;
    summary.gradient.push_back(problem->Linearize());
    if (!std::isfinite(summary.gradient.back())) {  // no model to solve: where it is
      summary.status = LmStatus::kNoLinearization;
      break;
    }
    if (o.gradient_tolerance > 0 &&
        summary.gradient.back() <= o.gradient_tolerance * summary.gradient.front()) {
      summary.status = LmStatus::kGradientConverged;
      break;
    }
    double decrease = -1;
    for (int attempt = 0; attempt < o.max_attempts && decrease < 0; ++attempt) {
      const double mu = damping.mu();
      if (!problem->SolveDamped(mu)) {
        damping.Reject();
        continue;
      }
      const double trial = problem->TrialCost();
      if (!(trial < cost)) {
        damping.Reject();
        continue;
      }
      decrease = cost - trial;
      damping.Accept(problem->GainRatio(decrease));
      problem->AcceptTrial();
      cost = trial;
      summary.cost.push_back(cost);
      summary.damping.push_back(mu);
    }
    if (decrease < 0) {
      summary.status = LmStatus::kNoDescent;
      break;
    }
    if (decrease <= o.cost_tolerance * cost) {
      summary.status = LmStatus::kCostConverged;
      break;
    }
    if (o.step_tolerance > 0 &&
        problem->StepNorm() <= o.step_tolerance * (problem->ParameterNorm() + o.step_tolerance)) {
      summary.status = LmStatus::kStepConverged;
      break;
    }
  }
  return summary;
}

DampedStep::DampedStep(int nu) : gtg_(nu, nu), a_(nu, nu), b_(nu) {
  ldlt_.compute(Eigen::MatrixXd::Identity(nu, nu));  // a defined status for copies
}

bool DampedStep::Compute(const Eigen::Ref<const Eigen::MatrixXd>& g,
                         const Eigen::Ref<const Eigen::VectorXd>& y,
                         const Eigen::Ref<const Eigen::VectorXd>& u, double rho, double mu,
                         Eigen::Ref<Eigen::VectorXd> s) {
  gtg_.noalias() = g.transpose() * g;
  b_.noalias() = g.transpose() * y;
  b_ += rho * u;
  return FromNormal(gtg_, b_, rho, mu, s);
}

bool DampedStep::FromNormal(const Eigen::Ref<const Eigen::MatrixXd>& gtg,
                            const Eigen::Ref<const Eigen::VectorXd>& b, double rho, double mu,
                            Eigen::Ref<Eigen::VectorXd> s) {
  a_ = gtg;
  a_.diagonal().array() += rho + mu;
  ldlt_.compute(a_);
  if (ldlt_.info() != Eigen::Success || !ldlt_.isPositive()) return false;
  s = -ldlt_.solve(b);
  return s.allFinite();
}

}  // namespace taskff
