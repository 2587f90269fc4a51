#include "learners/adaptive_affine.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace taskff {

namespace {

// Options that apply only with one choice of an update: absent otherwise, refused if set.
void RefuseUnless(OptionReader* r, const Json& options, bool applies,
                  const std::vector<const char*>& keys, const std::string& condition) {
  if (applies) return;
  for (const char* key : keys) {
    if (options.is_object() && options.contains(key))
      r->Fail(key, options[key], "applies only with " + condition);
  }
}

RlsOptions ReadRls(OptionReader* r, const std::string& forgetting, const std::string& delta,
                   double deadzone) {
  RlsOptions o;
  o.forgetting = r->Number(forgetting, 1.0, "in (0, 1]", [](double x) { return x > 0 && x <= 1; });
  o.delta = r->Number(delta, o.delta, "positive", Positive);
  o.deadzone = deadzone;
  return o;
}

}  // namespace

struct AdaptiveAffine::Config {
  Json options;
  RbfNetwork net;
  double rho = 0, mu = 0, c = 0, deadzone = 0, excitation = 0;
  std::uint64_t seed = 0;
  bool decay = true;
  std::optional<RlsOptions> model_rls, control_rls;
  std::optional<CusumOptions> detector;
  bool restart_ce = false;
  double inflate = 0;  // 0: reset P to I/δ; > 1: P *= inflate
  ControlUpdate control_update = ControlUpdate::kProjection;
  int ce_every = 1;
  double ce_ridge = 0;
  bool step_between = true;
  double refine_mu = 0;  // the refinement's damping; μ unless given

  explicit Config(RbfNetwork network) : net(std::move(network)) {}

  static Config Parse(const Json& options, const LearnerContext& ctx) {
    OptionReader r(options, LearnerWho(AdaptiveAffine::kName));
    Config cfg(ReadRbfOptions(&r, ctx));
    // Defaults: the settings of the illustrative example [T V-B]; scenes set the arm's.
    cfg.rho = r.Number("rho", 4e-4, "≥ 0", NonNegative);
    cfg.mu = r.Number("mu", 5 * cfg.rho, "≥ 0", NonNegative);
    cfg.c = r.Number("c", 1.0, "positive", Positive);
    cfg.deadzone = r.Number("deadzone", 0.002, "≥ 0", NonNegative);
    cfg.excitation = r.Number("excitation", 1.0, "≥ 0", NonNegative);
    const std::string decay = r.String("excitation_decay", "inverse_k");
    if (decay != "inverse_k" && decay != "none")
      r.Fail("excitation_decay", decay, "must be inverse_k or none");
    cfg.decay = decay == "inverse_k";
    cfg.seed = static_cast<std::uint64_t>(r.Integer("seed", 0, 0));
    if (cfg.rho + cfg.mu <= 0)
      r.Fail("mu", cfg.mu, "rho + mu must be positive (the LM matrix must be invertible)");
    cfg.ParseUpdates(&r, options);
    // refine_mu, echoed in options() only when given (older states still load).
    cfg.refine_mu = cfg.mu;
    if (r.Raw("refine_mu") != nullptr)
      cfg.refine_mu = r.Number("refine_mu", cfg.mu, "≥ 0", NonNegative);
    if (cfg.rho + cfg.refine_mu <= 0)
      r.Fail("refine_mu", cfg.refine_mu, "rho + refine_mu must be positive");
    cfg.options = r.Finish();
    return cfg;
  }

  void ParseUpdates(OptionReader* r, const Json& given) {
    const std::string model = r->String("model_update", "projection");
    if (model != "projection" && model != "rls")
      r->Fail("model_update", model, "must be projection or rls");
    RefuseUnless(r, given, model == "rls", {"forgetting", "delta"}, "model_update = rls");
    if (model == "rls") model_rls = ReadRls(r, "forgetting", "delta", deadzone);
    const std::string control = r->String("control_update", "projection");
    if (control == "rls")
      control_update = ControlUpdate::kRls;
    else if (control == "certainty_equivalent")
      control_update = ControlUpdate::kCertaintyEquivalent;
    else if (control != "projection") {
      r->Fail("control_update", control, "must be projection, rls or certainty_equivalent");
    }
    RefuseUnless(r, given, control == "rls", {"control_forgetting", "control_delta"},
                 "control_update = rls");
    RefuseUnless(r, given, control == "certainty_equivalent",
                 {"ce_every", "ce_ridge", "ce_between"}, "control_update = certainty_equivalent");
    if (control == "rls") control_rls = ReadRls(r, "control_forgetting", "control_delta", 0.0);
    if (control == "certainty_equivalent") {
      ce_every = r->Integer("ce_every", 10, 1);
      ce_ridge = r->Number("ce_ridge", 1e-9, "positive", Positive);
      ParseBetween(r);
    }
    ParseDetector(r, given, model == "rls");
  }

  // ce_between, echoed in options() only when given (older states still load).
  void ParseBetween(OptionReader* r) {
    if (const Json* between = r->Raw("ce_between"); between != nullptr) {
      if (*between != "projection" && *between != "none")
        r->Fail("ce_between", *between, "must be projection or none");
      step_between = *between == "projection";
    }
  }

  void ParseDetector(OptionReader* r, const Json& given, bool rls) {
    // Echoed in options() only when given, so that states saved before the option existed
    // still load (their options must equal the learner's).
    const Json* given_name = r->Raw("detector");
    if (given_name != nullptr && !given_name->is_string())
      r->Fail("detector", *given_name, "must be none or cusum");
    const std::string name = given_name != nullptr ? given_name->get<std::string>() : "none";
    if (name != "none" && name != "cusum") r->Fail("detector", name, "must be none or cusum");
    if (name == "cusum" && !rls) r->Fail("detector", name, "applies only with model_update = rls");
    RefuseUnless(r, given, name == "cusum",
                 {"detector_threshold", "detector_drift", "detector_memory", "detector_warmup",
                  "detector_restart_ce", "detector_inflate"},
                 "detector = cusum");
    if (name != "cusum") return;
    CusumOptions o;
    o.threshold = r->Number("detector_threshold", o.threshold, "positive", Positive);
    o.drift = r->Number("detector_drift", o.drift, "≥ 0", NonNegative);
    o.memory = r->Number("detector_memory", o.memory, "≥ 1", [](double x) { return x >= 1; });
    o.warmup = r->Integer("detector_warmup", o.warmup, 1);
    restart_ce = r->Bool("detector_restart_ce", false);
    inflate = r->Number("detector_inflate", 0.0, "0 (reset) or > 1",
                        [](double x) { return x == 0 || x > 1; });
    detector = o;
  }
};

AdaptiveAffine::AdaptiveAffine(const Json& options, const LearnerContext& context)
    : AdaptiveAffine(Config::Parse(options, context), context, std::in_place) {}

AdaptiveAffine::AdaptiveAffine(Config cfg, const LearnerContext& context, std::in_place_t)
    : LearnerBase(context, std::move(cfg.options)),
      net_(std::move(cfg.net)),
      rho_(cfg.rho),
      mu_(cfg.mu),
      c_(cfg.c),
      deadzone_(cfg.deadzone),
      excitation_(cfg.excitation),
      seed_(cfg.seed),
      decay_(cfg.decay),
      control_update_(cfg.control_update),
      ce_every_(cfg.ce_every),
      step_between_(cfg.step_between),
      refine_mu_(cfg.refine_mu) {
  const int na = net_.size(), nu = context.nu, ny = context.ny;
  k_ = Eigen::MatrixXd::Zero(nu, na);
  theta_ = Eigen::MatrixXd::Zero(ny, na * (nu + 1));
  if (cfg.model_rls) model_rls_.emplace(ny, na * (nu + 1), *cfg.model_rls);
  if (cfg.control_rls) control_rls_.emplace(nu, na, *cfg.control_rls);
  if (cfg.detector) detector_.emplace(*cfg.detector);
  restart_ce_ = cfg.restart_ce;
  inflate_ = cfg.inflate;
  if (control_update_ == ControlUpdate::kCertaintyEquivalent) {
    ce_ = CertaintyEquivalentOptions{rho_, mu_, cfg.ce_ridge};
    ce_solver_.emplace(nu, na);
    seen_.resize(context.np, 64);
  }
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

namespace {

// Ĝ(p) = Σ_j φ_j Θ_G,j and Ẑ(p) = c Σ_j φ_j Θ_z,j [T 40], Θ's columns per node j being
// [θ_z,j, Θ_G,j] (1 + NU of them), for the regressor φ = Φ(p).
void AffineModel(const Eigen::MatrixXd& theta, double c, const Eigen::VectorXd& phi, int nu,
                 Eigen::MatrixXd* g, Eigen::VectorXd* z) {
  g->setZero();
  z->setZero();
  for (Eigen::Index j = 0; j < phi.size(); ++j) {
    const Eigen::Index col = j * (nu + 1);
    *z += (c * phi[j]) * theta.col(col);
    *g += phi[j] * theta.middleCols(col + 1, nu);
  }
}

}  // namespace

void AdaptiveAffine::ModelAtPhi() { AffineModel(theta_, c_, phi_, nu(), &g_, &z_); }

void AdaptiveAffine::ModelAt(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::MatrixXd* g,
                             Eigen::VectorXd* z) const {
  g->resize(g_.rows(), g_.cols());
  z->resize(z_.size());
  AffineModel(theta_, c_, net_.Regressor(p), nu(), g, z);
}

void AdaptiveAffine::LmStep() {
  yhat_ = z_;
  yhat_.noalias() += g_ * u0_;
  a_.noalias() = g_.transpose() * g_;
  a_.diagonal().array() += rho_ + mu_;
  s_.noalias() = g_.transpose() * yhat_;
  s_ += rho_ * u0_;
  llt_.compute(a_);
  llt_.solveInPlace(s_);  // s = −s_; the sign is applied by the caller
}

void AdaptiveAffine::UpdateControl(const Eigen::Ref<const Eigen::VectorXd>& p) {
  if (control_update_ == ControlUpdate::kCertaintyEquivalent && tasks_ % ce_every_ == 0 &&
      SolveCertaintyEquivalent(p)) {
    net_.Regressor(p, phi_);  // for Control()
    return;
  }
  net_.Regressor(p, phi_);
  if (control_update_ == ControlUpdate::kCertaintyEquivalent && !step_between_)
    return;  // K as the solve left it
  u0_.noalias() = k_ * phi_;
  ModelAtPhi();
  LmStep();
  if (control_rls_) {
    s_ = -s_;
    control_rls_->UpdateWithError(k_, phi_, s_);  // K += s gᵀ
    return;
  }
  s_ *= -1.0 / phi_.squaredNorm();  // the projection K += s Φᵀ/‖Φ‖²
  k_.noalias() += s_ * phi_.transpose();
}

bool AdaptiveAffine::SolveCertaintyEquivalent(const Eigen::Ref<const Eigen::VectorXd>& p) {
  ce_solver_->Clear();
  for (long i = 0; i <= seen_count_; ++i) {
    if (i < seen_count_)
      net_.Regressor(seen_.col(i), phi_);
    else
      net_.Regressor(p, phi_);
    ModelAtPhi();
    ce_solver_->Add(phi_, g_, z_);
  }
  return ce_solver_->Solve(ce_, k_, &k_);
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

void AdaptiveAffine::FillPhiBar(const Eigen::Ref<const Eigen::VectorXd>& u) {
  const int nu = this->nu();
  for (int j = 0; j < net_.size(); ++j) {
    const Eigen::Index col = static_cast<Eigen::Index>(j) * (nu + 1);
    phibar_[col] = phi_[j] * c_;
    phibar_.segment(col + 1, nu) = phi_[j] * u;
  }
}

bool AdaptiveAffine::DetectChange(const Eigen::Ref<const Eigen::VectorXd>& y) {
  e_ = y;
  e_.noalias() -= theta_ * phibar_;
  if (!detector_->Step(e_.norm())) return false;
  if (inflate_ > 0) {  // allocates, once per alarm
    model_rls_->SetCovariance(inflate_ * model_rls_->Covariance(), "P_Theta");
    if (control_rls_) control_rls_->SetCovariance(inflate_ * control_rls_->Covariance(), "P_K");
  } else {
    model_rls_->ResetCovariance();
    if (control_rls_) control_rls_->ResetCovariance();
  }
  if (restart_ce_) seen_count_ = 0;  // the certainty-equivalent set restarts with this task
  return true;
}

bool AdaptiveAffine::UpdateModel(const Eigen::Ref<const Eigen::VectorXd>& u,
                                 const Eigen::Ref<const Eigen::VectorXd>& y) {
  FillPhiBar(u);
  if (model_rls_) return model_rls_->Update(theta_, phibar_, y, e_) == RlsStatus::kUpdated;
  e_ = y;
  e_.noalias() -= theta_ * phibar_;
  if (!(e_.norm() > deadzone_)) return false;
  e_ /= phibar_.squaredNorm();
  theta_.noalias() += e_ * phibar_.transpose();
  return true;
}

void AdaptiveAffine::DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                               Eigen::Ref<Eigen::VectorXd> u) {
  UpdateControl(p);
  Control(u);
}

void AdaptiveAffine::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                               Eigen::Ref<Eigen::VectorXd> u) const {
  u.noalias() = k_ * net_.Regressor(p);
}

Outcome AdaptiveAffine::DoObserve(const TaskRecord& task) {
  net_.Regressor(task.p, phi_);
  bool change = false;
  if (detector_) {
    FillPhiBar(task.u);
    change = DetectChange(task.result.y);
  }
  if (ce_solver_) {
    if (seen_count_ == seen_.cols()) seen_.conservativeResize(Eigen::NoChange, 2 * seen_.cols());
    seen_.col(seen_count_++) = task.p;
  }
  const bool updated = UpdateModel(task.u, task.result.y);
  return change ? Outcome::kChangeDetected : updated ? Outcome::kUpdated : Outcome::kInsideDeadzone;
}

// The per-task correction of new-task refinement: damped Gauss–Newton steps with the
// model's slope Ĝ(p) and Broyden's update (GaussNewtonRefinement, learner.h).
void AdaptiveAffine::DoRefine(const TaskRecord& first, Refinement* refinement) const {
  Eigen::MatrixXd g;
  Eigen::VectorXd z;
  ModelAt(first.p, &g, &z);
  GaussNewtonRefinement(std::move(g), rho_, refine_mu_, first.u, first.result, refinement);
}

Json AdaptiveAffine::DoSaveState() const {
  Json state{
      {"K", MatrixToJson(k_, "K")}, {"Theta", MatrixToJson(theta_, "Theta")}, {"tasks", tasks_}};
  if (model_rls_) state["P_Theta"] = MatrixToJson(model_rls_->Covariance(), "P_Theta");
  if (control_rls_) state["P_K"] = MatrixToJson(control_rls_->Covariance(), "P_K");
  if (ce_solver_) state["seen"] = MatrixToJson(seen_.leftCols(seen_count_), "seen");
  if (detector_) state["detector"] = detector_->State();
  return state;
}

void AdaptiveAffine::DoLoadState(const Json& state) {
  const std::string what = "adaptive_affine state ";
  k_ = MatrixFromJson(state.at("K"), what + "K", k_.rows(), k_.cols());
  theta_ = MatrixFromJson(state.at("Theta"), what + "Theta", theta_.rows(), theta_.cols());
  tasks_ = IntegerAs<long>(state.at("tasks"), "tasks");
  if (model_rls_)
    model_rls_->SetCovariance(MatrixFromJson(state.at("P_Theta"), what + "P_Theta"),
                              what + "P_Theta");
  if (control_rls_)
    control_rls_->SetCovariance(MatrixFromJson(state.at("P_K"), what + "P_K"), what + "P_K");
  if (detector_) detector_->SetState(state.at("detector"), what + "detector");
  if (ce_solver_) {
    const Eigen::MatrixXd seen = MatrixFromJson(state.at("seen"), what + "seen", np(), -1);
    seen_count_ = seen.cols();
    seen_.resize(np(), std::max<Eigen::Index>(64, 2 * seen_count_));
    seen_.leftCols(seen_count_) = seen;
  }
}

}  // namespace taskff
