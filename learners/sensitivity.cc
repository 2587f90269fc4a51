#include "learners/sensitivity.h"

#include "learners/fixed_interpolation.h"

namespace taskff {

struct SensitivityLearner::Config {
  Json options;
  RbfNetwork net;
  double rho, mu, deadzone;
  TaskPlanOptions lm;

  static Config Parse(const Json& options, const LearnerContext& ctx) {
    OptionReader r(options, LearnerWho(SensitivityLearner::kName));
    RbfNetwork net = ReadRbfOptions(&r, ctx);
    const double rho = r.Number("rho", 1e-6, "≥ 0", NonNegative);
    const double mu = r.Number("mu", 1e-5, "≥ 0", NonNegative);
    const double deadzone = r.Number("deadzone", 0.0, "≥ 0", NonNegative);
    if (rho + mu <= 0) r.Fail("mu", mu, "rho + mu must be positive");
    const Json* offline = r.Object("offline");
    Json offline_options = offline != nullptr ? *offline : Json::object();
    if (!offline_options.contains("rho")) offline_options["rho"] = rho;
    OptionReader lr(offline_options, LearnerWho(SensitivityLearner::kName) + " option 'offline'");
    const TaskPlanOptions lm = TaskPlanOptions::FromReader(&lr);
    Json resolved = r.Finish();
    resolved["offline"] = lr.Finish();
    return Config{resolved, std::move(net), rho, mu, deadzone, lm};
  }
};

void SensitivityLearner::CheckOptions(const Json& options, const LearnerContext& context) {
  Config::Parse(options, context);
}

SensitivityLearner::SensitivityLearner(const Json& options, const LearnerContext& context)
    : SensitivityLearner(Config::Parse(options, context), context, std::in_place) {}

SensitivityLearner::SensitivityLearner(Config cfg, const LearnerContext& context, std::in_place_t)
    : LearnerBase(context, std::move(cfg.options)),
      net_(std::move(cfg.net)),
      rho_(cfg.rho),
      mu_(cfg.mu),
      deadzone_(cfg.deadzone) {
  const NodeOptima nodes = OfflineNodeOptima(context, net_, cfg.lm, name());
  k_ = InterpolateAtNodes(net_, nodes.u);
  Eigen::MatrixXd gvecs(context.ny * context.nu, net_.size());
  for (int j = 0; j < net_.size(); ++j) {
    gvecs.col(j) = Eigen::Map<const Eigen::VectorXd>(nodes.jacobian[j].data(), gvecs.rows());
  }
  gamma_ = InterpolateAtNodes(net_, gvecs);
  phi_.resize(net_.size());
  gvec_.resize(gvecs.rows());
  du_.resize(context.nu);
  a_.resize(context.nu, context.nu);
  // Factor once so the solver is sized and its status set (a default LLT leaves it
  // unset, and copying that, as Clone() does, reads an indeterminate value).
  llt_.compute(Eigen::MatrixXd::Identity(context.nu, context.nu));
}

Eigen::MatrixXd SensitivityLearner::Jacobian(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const Eigen::VectorXd g = gamma_ * net_.Regressor(p);
  return Eigen::Map<const Eigen::MatrixXd>(g.data(), ny(), nu());
}

void SensitivityLearner::DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                                   Eigen::Ref<Eigen::VectorXd> u) {
  net_.Regressor(p, phi_);
  u.noalias() = k_ * phi_;
}

void SensitivityLearner::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                                   Eigen::Ref<Eigen::VectorXd> u) const {
  u.noalias() = k_ * net_.Regressor(p);
}

Outcome SensitivityLearner::DoObserve(const TaskRecord& task) {
  net_.Regressor(task.p, phi_);
  gvec_.noalias() = gamma_ * phi_;
  const Eigen::Map<const Eigen::MatrixXd> g(gvec_.data(), ny(), nu());
  a_.noalias() = g.transpose() * g;
  a_.diagonal().array() += rho_ + mu_;
  du_.noalias() = g.transpose() * task.result.y;
  du_ += rho_ * task.u;
  llt_.compute(a_);
  llt_.solveInPlace(du_);
  du_ *= -1.0;
  if (!(du_.norm() > deadzone_)) return Outcome::kInsideDeadzone;
  du_ /= phi_.squaredNorm();
  k_.noalias() += du_ * phi_.transpose();
  return Outcome::kUpdated;
}

Json SensitivityLearner::DoSaveState() const { return Json{{"K", MatrixToJson(k_, "K")}}; }

void SensitivityLearner::DoLoadState(const Json& state) {
  k_ = MatrixFromJson(state.at("K"), "sensitivity state K", k_.rows(), k_.cols());
}

}  // namespace taskff
