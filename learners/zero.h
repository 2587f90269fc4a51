// The zero learner: U = 0 for every task, never updated — the baseline every result
// is compared with. The smallest learner the interface allows: a constructor and a
// prediction.
#pragma once

#include "learners/learner.h"

namespace taskff {

class ZeroLearner final : public LearnerBase<ZeroLearner> {
 public:
  /// No options: any key is an error.
  ZeroLearner(const Json& options, const LearnerContext& context);

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "zero";
  static constexpr char kDescription[] = "U = 0: the baseline every R is measured against";

 protected:
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override;
};

}  // namespace taskff
