#include "learners/adaptive_affine.h"

#include <stdexcept>

namespace taskff {

struct AdaptiveAffine::Config {
  Json options;
  RbfNetwork net;
  double rho, mu, c, deadzone, excitation;
  std::uint64_t seed;
  bool decay;

  static Config Parse(const Json& options, const LearnerContext& ctx) {
    OptionReader r(options, "learner 'adaptive_affine'");
    RbfNetwork net = ReadRbfOptions(&r, ctx);
    // Defaults: the settings of the illustrative example [T V-B]; scenes set the arm's.
    const double rho = r.Number("rho", 4e-4, "≥ 0", NonNegative);
    const double mu = r.Number("mu", 5 * rho, "≥ 0", NonNegative);
    const double c = r.Number("c", 1.0, "positive", Positive);
    const double deadzone = r.Number("deadzone", 0.002, "≥ 0", NonNegative);
    const double excitation = r.Number("excitation", 1.0, "≥ 0", NonNegative);
    const std::string decay = r.String("excitation_decay", "inverse_k");
    if (decay != "inverse_k" && decay != "none") r.Fail("excitation_decay", decay, "must be inverse_k or none");
    const int seed = r.Integer("seed", 0, 0);
    if (rho + mu <= 0) r.Fail("mu", mu, "rho + mu must be positive (the LM matrix must be invertible)");
    return Config{r.Finish(), std::move(net), rho, mu, c, deadzone, excitation,
                  static_cast<std::uint64_t>(seed), decay == "inverse_k"};
  }
};

AdaptiveAffine::AdaptiveAffine(const Json& options, const LearnerContext& context)
    : AdaptiveAffine(Config::Parse(options, context), context, std::in_place) {}

AdaptiveAffine::AdaptiveAffine(Config cfg, const LearnerContext& context, std::in_place_t)
    : Learner(context),
      options_(std::move(cfg.options)),
      net_(std::move(cfg.net)),
      rho_(cfg.rho),
      mu_(cfg.mu),
      c_(cfg.c),
      deadzone_(cfg.deadzone),
      excitation_(cfg.excitation),
      seed_(cfg.seed),
      decay_(cfg.decay) {
  const int na = net_.size(), nu = context.nu, ny = context.ny;
  k_ = Eigen::MatrixXd::Zero(nu, na);
  theta_ = Eigen::MatrixXd::Zero(ny, na * (nu + 1));
  phi_.resize(na);
  phibar_.resize(na * (nu + 1));
  g_.resize(ny, nu);
  z_.resize(ny);
  yhat_.resize(ny);
  e_.resize(ny);
  u0_.resize(nu);
  s_.resize(nu);
  xi_.resize(nu);
  a_.resize(nu, nu);
  // Factor once so the solver is sized and its status set (a default LLT leaves it
  // unset, and copying that, as Clone() does, reads an indeterminate value).
  llt_.compute(Eigen::MatrixXd::Identity(nu, nu));
}

void AdaptiveAffine::ModelAtPhi() {
  const int nu = this->nu();
  g_.setZero();
  z_.setZero();
  for (int j = 0; j < net_.size(); ++j) {
    const Eigen::Index col = static_cast<Eigen::Index>(j) * (nu + 1);
    z_ += (c_ * phi_[j]) * theta_.col(col);
    g_ += phi_[j] * theta_.middleCols(col + 1, nu);
  }
}

void AdaptiveAffine::ModelAt(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::MatrixXd* g,
                             Eigen::VectorXd* z) const {
  AdaptiveAffine copy = *this;  // keeps this const; only for inspection
  copy.net_.Regressor(p, copy.phi_);
  copy.ModelAtPhi();
  *g = copy.g_;
  *z = copy.z_;
}

void AdaptiveAffine::UpdateControl(const Eigen::Ref<const Eigen::VectorXd>& p) {
  net_.Regressor(p, phi_);
  u0_.noalias() = k_ * phi_;
  ModelAtPhi();
  yhat_ = z_;
  yhat_.noalias() += g_ * u0_;
  a_.noalias() = g_.transpose() * g_;
  a_.diagonal().array() += rho_ + mu_;
  s_.noalias() = g_.transpose() * yhat_;
  s_ += rho_ * u0_;
  llt_.compute(a_);
  llt_.solveInPlace(s_);
  s_ *= -1.0 / phi_.squaredNorm();  // the projection K += s Φᵀ/‖Φ‖²
  k_.noalias() += s_ * phi_.transpose();
}

void AdaptiveAffine::Control(Eigen::Ref<Eigen::VectorXd> u) {
  ++tasks_;
  u.noalias() = k_ * phi_;
  if (excitation_ > 0) {
    SelfExcitation(seed_, tasks_, excitation_, xi_);
    if (!decay_) xi_ *= static_cast<double>(tasks_);  // |ξ| ≤ a instead of a/k
    u += xi_;
  }
}

bool AdaptiveAffine::UpdateModel(const Eigen::Ref<const Eigen::VectorXd>& u,
                                 const Eigen::Ref<const Eigen::VectorXd>& y) {
  const int nu = this->nu();
  for (int j = 0; j < net_.size(); ++j) {
    const Eigen::Index col = static_cast<Eigen::Index>(j) * (nu + 1);
    phibar_[col] = phi_[j] * c_;
    phibar_.segment(col + 1, nu) = phi_[j] * u;
  }
  e_ = y;
  e_.noalias() -= theta_ * phibar_;
  if (!(e_.norm() > deadzone_)) return false;
  e_ /= phibar_.squaredNorm();
  theta_.noalias() += e_ * phibar_.transpose();
  return true;
}

void AdaptiveAffine::Propose(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> u) {
  UpdateControl(p);
  Control(u);
}

void AdaptiveAffine::Predict(const Eigen::Ref<const Eigen::VectorXd>& p,
                             Eigen::Ref<Eigen::VectorXd> u) const {
  u.noalias() = k_ * net_.Regressor(p);
}

Outcome AdaptiveAffine::Observe(const Eigen::Ref<const Eigen::VectorXd>& p,
                                const Eigen::Ref<const Eigen::VectorXd>& u, const TaskResult& result) {
  if (!result.ok()) return Outcome::kDivergedTask;
  net_.Regressor(p, phi_);
  return UpdateModel(u, result.y) ? Outcome::kUpdated : Outcome::kInsideDeadzone;
}

Json AdaptiveAffine::State() const {
  return Json{{"K", MatrixToJson(k_, "K")}, {"Theta", MatrixToJson(theta_, "Theta")}, {"tasks", tasks_}};
}

void AdaptiveAffine::SetState(const Json& state) {
  k_ = MatrixFromJson(state.at("K"), "adaptive_affine state K", k_.rows(), k_.cols());
  theta_ = MatrixFromJson(state.at("Theta"), "adaptive_affine state Theta", theta_.rows(), theta_.cols());
  tasks_ = state.at("tasks").get<long>();
}

}  // namespace taskff
