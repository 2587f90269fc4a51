// Fixed RBF interpolation of offline optima [S 3.4] (Problem 1).
//
// Offline: U*(Q_j) at every RBF node by Levenberg–Marquardt on the context's model
// plant (src/lm.h; nodes in parallel; cached in the context's cache folder), then
// K = [U*_1 … U*_Na] H⁻¹ [S 41]. Online: U = K Φ(p), no update. With the true model,
// its error is the approximation floor δU of the network [S 43].
//
// Options: kernel, nodes, width (the RBF network); rho, mu, max_iterations, fd_step,
// tolerance (the offline LM).
#pragma once

#include <utility>

#include "learners/learner.h"
#include "src/lm.h"
#include "src/rbf.h"

namespace taskff {

/// The node optima of the context's model for a network (cached if the context has
/// a cache folder). Throws std::invalid_argument if the context has no model.
NodeOptima OfflineNodeOptima(const LearnerContext& context, const RbfNetwork& net,
                             const LmOptions& lm, const std::string& learner);

class FixedInterpolation final : public Learner {
 public:
  FixedInterpolation(const Json& options, const LearnerContext& context);
  /// Validates the options only (no offline work).
  static void CheckOptions(const Json& options, const LearnerContext& context);

  using Learner::Predict;  // the allocating conveniences
  using Learner::Propose;

  std::string name() const override { return "fixed_interpolation"; }
  std::unique_ptr<Learner> Clone() const override { return std::make_unique<FixedInterpolation>(*this); }
  Json options() const override { return options_; }
  void Propose(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> u) override;
  void Predict(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> u) const override;
  Outcome Observe(const Eigen::Ref<const Eigen::VectorXd>& p, const Eigen::Ref<const Eigen::VectorXd>& u,
                  const TaskResult& result) override;

  const RbfNetwork& network() const { return net_; }
  const Eigen::MatrixXd& weights() const { return k_; }  // K, NU × Na
  const NodeOptima& node_optima() const { return nodes_; }
  double condition_number() const { return condition_; }

 protected:
  Json State() const override;
  void SetState(const Json& state) override;

 private:
  struct Config;
  FixedInterpolation(Config config, const LearnerContext& context, std::in_place_t);

  Json options_;
  RbfNetwork net_;
  NodeOptima nodes_;
  Eigen::MatrixXd k_;  // NU × Na
  double condition_ = 0;
};

}  // namespace taskff
