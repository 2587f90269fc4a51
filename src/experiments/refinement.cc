#include "src/experiments/refinement.h"

#include <cmath>
#include <stdexcept>

namespace taskff {

TaskRefinement::TaskRefinement(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p, int budget,
                               double first_norm)
    : plant_(plant), p_(p), budget_(budget), first_norm_(first_norm) {}

TaskResult TaskRefinement::Spend(const Eigen::Ref<const Eigen::VectorXd>& p,
                                 const Eigen::Ref<const Eigen::VectorXd>& u) {
  if (!open_) {
    throw std::logic_error(
        "a learner ran the plant outside its Refine call (a refinement is valid only during "
        "the call it was handed to)");
  }
  if (runs() >= budget_) {
    throw std::logic_error("the learner's refinement spent more than its budget of " +
                           std::to_string(budget_) + " runs after run 1");
  }
  return plant_->Run(p, u);
}

TaskResult TaskRefinement::Apply(const Eigen::Ref<const Eigen::VectorXd>& u) {
  TaskResult r = Spend(p_, u);
  applied_.push_back(r.ok() ? r.y.norm() : INFINITY);
  return r;
}

TaskResult TaskRefinement::Run(const Eigen::Ref<const Eigen::VectorXd>& p,
                               const Eigen::Ref<const Eigen::VectorXd>& u,
                               const std::string& purpose) {
  CheckProbePurpose(purpose);
  TaskResult r = Spend(p, u);
  applied_.push_back(NAN);  // a probe: no applied result
  return r;
}

std::vector<double> TaskRefinement::NormsByRuns() const {
  std::vector<double> by_runs{first_norm_};
  for (int j = 0; j < budget_; ++j) {
    const bool applied = j < runs() && !std::isnan(applied_[j]);
    by_runs.push_back(applied ? applied_[j] : by_runs.back());
  }
  return by_runs;
}

}  // namespace taskff
