#include "learners/zero.h"

namespace taskff {

ZeroLearner::ZeroLearner(const Json& options, const LearnerContext& context)
    : LearnerBase(context, OptionReader(options, LearnerWho(kName)).Finish()) {}

void ZeroLearner::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& /*p*/,
                            Eigen::Ref<Eigen::VectorXd> u) const {
  u.setZero();
}

}  // namespace taskff
