#include "learners/zero.h"

namespace taskff {

ZeroLearner::ZeroLearner(const Json& options, const LearnerContext& context) : Learner(context) {
  OptionReader(options, LearnerWho(ZeroLearner::kName)).Finish();
}

void ZeroLearner::Propose(const Eigen::Ref<const Eigen::VectorXd>& p,
                          Eigen::Ref<Eigen::VectorXd> u) {
  Predict(p, u);
}

void ZeroLearner::Predict(const Eigen::Ref<const Eigen::VectorXd>& /*p*/,
                          Eigen::Ref<Eigen::VectorXd> u) const {
  u.setZero();
}

Outcome ZeroLearner::Observe(const Eigen::Ref<const Eigen::VectorXd>& /*p*/,
                             const Eigen::Ref<const Eigen::VectorXd>& /*u*/,
                             const TaskResult& result) {
  return result.ok() ? Outcome::kNoUpdate : Outcome::kDivergedTask;
}

}  // namespace taskff
