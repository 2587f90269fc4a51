#include "learners/single_task.h"

#include <stdexcept>

#include "learners/learner_toolkit.h"
#include "src/numerics/rbf.h"
#include "src/plants/task_plan.h"

namespace taskff {

struct SingleTaskLearner::Config {
  Json options;
  std::vector<double> task;
  Jacobian variant = Jacobian::kProjection;
  double rho = 0, mu = 0, c = 1, deadzone = 0, excitation = 0, fd_step = 0;
  std::uint64_t seed = 0;
  bool decay = true;

  static Config Parse(const Json& options, const LearnerContext& context) {
    OptionReader r(options, LearnerWho(SingleTaskLearner::kName));
    Config f;
    f.task = r.NumberVector("task", {});
    const std::string jacobian = r.String("jacobian", "projection");
    if (jacobian == "given")
      f.variant = Jacobian::kGiven;
    else if (jacobian == "broyden")
      f.variant = Jacobian::kBroyden;
    else if (jacobian == "projection")
      f.variant = Jacobian::kProjection;
    else
      r.Fail("jacobian", jacobian, "must be given, broyden or projection");
    f.rho = r.Number("rho", 1e-6, "≥ 0", NonNegative);
    f.mu = r.Number("mu", 1e-5, "≥ 0", NonNegative);
    if (f.rho + f.mu <= 0) r.Fail("mu", f.mu, "rho + mu must be positive");
    f.c = r.Number("c", 1.0, "positive", Positive);
    f.deadzone = r.Number("deadzone", 0.0, "≥ 0", NonNegative);
    f.excitation =
        r.Number("excitation", f.variant == Jacobian::kProjection ? 1.0 : 0.0, "≥ 0", NonNegative);
    const std::string decay = r.String("excitation_decay", "inverse_k");
    if (decay != "inverse_k" && decay != "none")
      r.Fail("excitation_decay", decay, "must be inverse_k or none");
    f.decay = decay == "inverse_k";
    f.seed = static_cast<std::uint64_t>(r.Integer("seed", 0, 0));
    f.fd_step = r.Number("fd_step", 1e-3, "positive", Positive);
    if (!f.task.empty() && static_cast<int>(f.task.size()) != context.np) {
      r.Fail("task", f.task, "needs " + std::to_string(context.np) + " values");
    }
    f.options = r.Finish();
    return f;
  }
};

SingleTaskLearner::SingleTaskLearner(const Json& options, const LearnerContext& context)
    : SingleTaskLearner(Config::Parse(options, context), context, std::in_place) {}

SingleTaskLearner::SingleTaskLearner(const Config& f, const LearnerContext& context,
                                     std::in_place_t)
    : LearnerBase(context, f.options),
      variant_(f.variant),
      rho_(f.rho),
      mu_(f.mu),
      c_(f.c),
      deadzone_(f.deadzone),
      excitation_(f.excitation),
      fd_step_(f.fd_step),
      seed_(f.seed),
      decay_(f.decay),
      step_(context.nu) {
  const int nu = context.nu, ny = context.ny;
  u_ = Eigen::VectorXd::Zero(nu);
  g_ = Eigen::MatrixXd::Zero(ny, nu);
  theta_ = Eigen::MatrixXd::Zero(ny, nu + 1);
  u_prev_ = Eigen::VectorXd::Zero(nu);
  y_prev_ = Eigen::VectorXd::Zero(ny);
  w_.resize(nu + 1);
  e_.resize(ny);
  s_.resize(nu);
  yhat_.resize(ny);
  xi_.resize(nu);
  if (!f.task.empty()) CheckOneTask(Eigen::Map<const Eigen::VectorXd>(f.task.data(), context.np));
}

void SingleTaskLearner::CheckOneTask(const Eigen::Ref<const Eigen::VectorXd>& p) {
  if (has_task_) {
    if (p != task_) {
      throw std::invalid_argument(LearnerWho(SingleTaskLearner::kName) +
                                  " learns one task; it was given another");
    }
    return;
  }
  task_ = p;
  has_task_ = true;
  if (variant_ != Jacobian::kProjection && context().model) {
    std::unique_ptr<Plant> model = context().model->Clone();
    g_ = CentralDifferenceJacobian(model.get(), task_, Eigen::VectorXd::Zero(nu()), fd_step_);
  }
}

void SingleTaskLearner::SetJacobian(const Eigen::Ref<const Eigen::MatrixXd>& g) {
  if (g.rows() != ny() || g.cols() != nu()) throw std::invalid_argument("SetJacobian: wrong shape");
  g_ = g;
}

// U ← base − ((ρ+μ)I + ĜᵀĜ)⁻¹ (ρ base + Ĝᵀ y).
void SingleTaskLearner::LmStep(const Eigen::Ref<const Eigen::VectorXd>& base,
                               const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (step_.Compute(g_, y, base, rho_, mu_, s_)) u_ = base + s_;  // the one solver's step
}

void SingleTaskLearner::DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                                  Eigen::Ref<Eigen::VectorXd> u) {
  CheckOneTask(p);
  if (variant_ == Jacobian::kProjection) {
    // The step [T 11] on the current affine model, before the task is run.
    g_ = theta_.rightCols(nu());
    yhat_ = c_ * theta_.col(0);
    yhat_.noalias() += g_ * u_;
    LmStep(u_, yhat_);
  }
  ++tasks_;
  u = u_;
  if (excitation_ > 0) {
    SelfExcitation(seed_, tasks_, excitation_, xi_);
    if (!decay_) xi_ *= static_cast<double>(tasks_);  // |ξ| ≤ a instead of a/k
    u += xi_;
  }
}

void SingleTaskLearner::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& /*p*/,
                                  Eigen::Ref<Eigen::VectorXd> u) const {
  u = u_;
}

Outcome SingleTaskLearner::DoObserve(const TaskRecord& task) {
  CheckOneTask(task.p);
  const Eigen::Ref<const Eigen::VectorXd>& u = task.u;
  const TaskResult& result = task.result;
  switch (variant_) {
    case Jacobian::kProjection: {
      w_[0] = c_;
      w_.tail(nu()) = u;
      return ProjectionUpdate(theta_, w_, result.y, deadzone_, 0.0, e_) ? Outcome::kUpdated
                                                                        : Outcome::kInsideDeadzone;
    }
    case Jacobian::kBroyden:
      if (has_previous_) {
        s_ = u - u_prev_;
        e_ = result.y - y_prev_;  // w
        e_.noalias() -= g_ * s_;
        e_ /= c_ * c_ + s_.squaredNorm();
        g_.noalias() += e_ * s_.transpose();
      }
      u_prev_ = u;
      y_prev_ = result.y;
      has_previous_ = true;
      LmStep(u, result.y);
      return Outcome::kUpdated;
    case Jacobian::kGiven:
      LmStep(u, result.y);
      return Outcome::kUpdated;
  }
  return Outcome::kNoUpdate;
}

Json SingleTaskLearner::DoSaveState() const {
  Json j{{"u", MatrixToJson(u_, "u")},
         {"G", MatrixToJson(g_, "G")},
         {"theta", MatrixToJson(theta_, "theta")},
         {"u_prev", MatrixToJson(u_prev_, "u_prev")},
         {"y_prev", MatrixToJson(y_prev_, "y_prev")},
         {"has_previous", has_previous_},
         {"tasks", tasks_},
         {"has_task", has_task_}};
  if (has_task_) j["task"] = MatrixToJson(task_, "task");
  return j;
}

void SingleTaskLearner::DoLoadState(const Json& s) {
  u_ = MatrixFromJson(s.at("u"), "single_task state u", nu(), 1);
  g_ = MatrixFromJson(s.at("G"), "single_task state G", ny(), nu());
  theta_ = MatrixFromJson(s.at("theta"), "single_task state theta", ny(), nu() + 1);
  u_prev_ = MatrixFromJson(s.at("u_prev"), "single_task state u_prev", nu(), 1);
  y_prev_ = MatrixFromJson(s.at("y_prev"), "single_task state y_prev", ny(), 1);
  has_previous_ = s.at("has_previous").get<bool>();
  tasks_ = IntegerAs<long>(s.at("tasks"), "tasks");
  has_task_ = s.at("has_task").get<bool>();
  if (has_task_) task_ = MatrixFromJson(s.at("task"), "single_task state task", np(), 1);
}

}  // namespace taskff
