// The zero learner: U = 0 for every task, never updated — the baseline every result
// is compared with.
#pragma once

#include "learners/learner.h"

namespace taskff {

class ZeroLearner final : public Learner {
 public:
  /// No options: any key is an error.
  ZeroLearner(const Json& options, const LearnerContext& context);

  using Learner::Predict;  // the allocating conveniences
  using Learner::Propose;

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "zero";
  std::string name() const override { return kName; }
  std::unique_ptr<Learner> Clone() const override { return std::make_unique<ZeroLearner>(*this); }
  Json options() const override { return Json::object(); }
  void Propose(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> u) override;
  void Predict(const Eigen::Ref<const Eigen::VectorXd>& p,
               Eigen::Ref<Eigen::VectorXd> u) const override;
  Outcome Observe(const Eigen::Ref<const Eigen::VectorXd>& p,
                  const Eigen::Ref<const Eigen::VectorXd>& u, const TaskResult& result) override;

 protected:
  Json State() const override { return Json::object(); }
  void SetState(const Json& /*state*/) override {}
};

}  // namespace taskff
