#include "src/plants/task_plan.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "src/io/stop.h"

namespace taskff {

LevenbergMarquardtOptions PlanSolverDefaults() {
  LevenbergMarquardtOptions solver;
  solver.max_iterations = 40;
  solver.initial_damping = 1e-4;
  solver.cost_tolerance = 1e-12;
  solver.damping = LevenbergMarquardtOptions::Damping::kFixedFactors;
  return solver;
}

bool TaskPlanOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!NonNegative(rho))
    os << "rho must be ≥ 0, got " << rho;
  else if (!Positive(solver.initial_damping))
    os << "mu must be positive, got " << solver.initial_damping;
  else if (solver.max_iterations < 1)
    os << "max_iterations must be ≥ 1, got " << solver.max_iterations;
  else if (!Positive(fd_step))
    os << "fd_step must be positive, got " << fd_step;
  else if (!NonNegative(solver.cost_tolerance))
    os << "tolerance must be ≥ 0, got " << solver.cost_tolerance;
  if (why != nullptr) *why = os.str();
  return os.str().empty();
}

Json TaskPlanOptions::ToJson() const {
  return Json{{"rho", rho},
              {"mu", solver.initial_damping},
              {"max_iterations", solver.max_iterations},
              {"fd_step", fd_step},
              {"tolerance", solver.cost_tolerance}};
}

TaskPlanOptions TaskPlanOptions::FromReader(OptionReader* r) {
  return FromReader(r, TaskPlanOptions());
}

TaskPlanOptions TaskPlanOptions::FromReader(OptionReader* r, const TaskPlanOptions& defaults) {
  TaskPlanOptions o = defaults;
  o.rho = r->Number("rho", o.rho, "≥ 0", NonNegative);
  o.solver.initial_damping = r->Number("mu", o.solver.initial_damping, "positive", Positive);
  o.solver.max_iterations = r->Integer("max_iterations", o.solver.max_iterations, 1);
  o.fd_step = r->Number("fd_step", o.fd_step, "positive", Positive);
  o.solver.cost_tolerance = r->Number("tolerance", o.solver.cost_tolerance, "≥ 0", NonNegative);
  return o;
}

Eigen::MatrixXd CentralDifferenceJacobian(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                                          const Eigen::Ref<const Eigen::VectorXd>& u, double step) {
  Eigen::MatrixXd g;
  plant->Jacobian(p, u, Eigen::VectorXd(), step, Differences::kCentral, &g);
  return g;
}

Eigen::MatrixXd ForwardDifferenceJacobian(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                                          const Eigen::Ref<const Eigen::VectorXd>& u,
                                          const Eigen::Ref<const Eigen::VectorXd>& y, double step) {
  Eigen::MatrixXd g;
  plant->Jacobian(p, u, y, step, Differences::kForward, &g);
  return g;
}

namespace {

// ∂Y/∂U at the current point of *res by o's differences; counts the runs.
Eigen::MatrixXd TaskJacobian(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                             const TaskPlanOptions& o, TaskPlan* res) {
  Eigen::MatrixXd g;
  const double runs = plant->Jacobian(p, res->u, res->y, o.fd_step, o.differences, &g);
  res->evaluations += static_cast<int>(std::ceil(runs));
  return g;
}

// One task's cost J(U) = ‖Y(U)‖² + ρ‖U‖² as the solver sees it: linearized by differences,
// the trial point a DampedStep from the current U. Counts its runs in *res.
class TaskCost final : public LeastSquaresProblem {
 public:
  TaskCost(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p, const TaskPlanOptions& o,
           const Eigen::MatrixXd* g0, TaskPlan* res)
      : plant_(plant), p_(p), o_(o), res_(res), step_(plant->nu()), s_(plant->nu()) {
    if (g0 != nullptr) g_ = *g0;
  }

  // A fresh Jacobian, but where one is given or Broyden's updates of it are still to be used.
  double Linearize() override {
    ThrowIfStopRequested("a plan");
    const bool reuse = g_.size() > 0 && (res_->iterations == 0 || updated_ < o_.broyden_iterations);
    if (reuse) {
      ++updated_;
    } else {
      g_ = TaskJacobian(plant_, p_, o_, res_);
      updated_ = 0;
    }
    gtg_ = g_.transpose() * g_;
    grad_ = g_.transpose() * res_->y + o_.rho * res_->u;
    if (res_->iterations++ == 0) res_->gradient_start = grad_.norm();
    return grad_.norm();
  }
  const Eigen::MatrixXd& jacobian() const { return g_; }
  bool SolveDamped(double mu) override {
    if (!step_.FromNormal(gtg_, grad_, o_.rho, mu, s_)) return false;
    trial_u_ = res_->u + s_;
    return true;
  }
  double TrialCost() override {
    trial_ = plant_->Run(p_, trial_u_);
    ++res_->evaluations;
    if (!trial_.ok()) return INFINITY;
    // Broyden's update [S 50] from every trial: G += (ΔY − GΔU) ΔUᵀ / ‖ΔU‖².
    if (o_.broyden_iterations > 0 && s_.squaredNorm() > 0)
      g_ += (trial_.y - res_->y - g_ * s_) * s_.transpose() / s_.squaredNorm();
    return trial_.y.squaredNorm() + o_.rho * trial_u_.squaredNorm();
  }
  double GainRatio(double /*actual*/) const override { return NAN; }  // kFixedFactors
  void AcceptTrial() override {
    res_->u = trial_u_;
    res_->y = trial_.y;
    res_->saturated = trial_.saturated;
  }
  double StepNorm() const override { return s_.norm(); }
  double ParameterNorm() const override { return res_->u.norm(); }

 private:
  Plant* plant_;
  Eigen::VectorXd p_;
  const TaskPlanOptions& o_;
  TaskPlan* res_;
  DampedStep step_;
  Eigen::MatrixXd g_, gtg_;  // the Jacobian in use, its normal matrix
  int updated_ = 0;          // linearizations on Broyden's updates since a fresh Jacobian
  Eigen::VectorXd grad_, s_, trial_u_;
  TaskResult trial_;
};

void CheckPlanOptions(const TaskPlanOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("plan options: " + why);
}

}  // namespace

TaskPlan PlanTask(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                  const Eigen::Ref<const Eigen::VectorXd>& u0, const TaskPlanOptions& o,
                  const Eigen::MatrixXd* jacobian0) {
  CheckPlanOptions(o);  // before the first run
  return PlanTaskFrom(plant, p, u0, plant->Run(p, u0), o, jacobian0);
}

TaskPlan PlanTaskFrom(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                      const Eigen::Ref<const Eigen::VectorXd>& u0, const TaskResult& r,
                      const TaskPlanOptions& o, const Eigen::MatrixXd* jacobian0) {
  CheckPlanOptions(o);
  TaskPlan res;
  res.u = u0;
  ++res.evaluations;
  if (!r.ok()) {
    res.message = "initial task diverged: " + r.message;
    return res;
  }
  res.y = r.y;
  res.saturated = r.saturated;
  if (jacobian0 != nullptr &&
      (jacobian0->rows() != plant->ny() || jacobian0->cols() != plant->nu()))
    throw std::invalid_argument("plan: a starting Jacobian of " +
                                std::to_string(jacobian0->rows()) + " × " +
                                std::to_string(jacobian0->cols()) + ", not NY × NU");
  TaskCost cost(plant, p, o, jacobian0, &res);
  const LevenbergMarquardtSummary summary =
      MinimizeLeastSquares(&cost, res.y.squaredNorm() + o.rho * res.u.squaredNorm(), o.solver);
  res.status = summary.status;
  res.cost = summary.cost.back();
  if (!o.final_jacobian) {
    res.jacobian = cost.jacobian();  // the last one in use
    return res;
  }
  res.jacobian = TaskJacobian(plant, p, o, &res);
  res.gradient_end = (res.jacobian.transpose() * res.y + o.rho * res.u).norm();
  return res;
}

}  // namespace taskff
