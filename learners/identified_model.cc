#include "learners/identified_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "src/io/text.h"
#include "src/numerics/random.h"

namespace taskff {

namespace {

std::string IdentifiedWho() { return LearnerWho(IdentifiedModel::kName); }

const std::vector<std::string> kDefaultIdentify = {"stiffness", "rotor_inertia", "drive_damping",
                                                   "payload"};

// The names of the plant's identifiable values (Plant::identifiable), as a list for messages.
std::vector<std::string> Identifiable(const LearnerContext& c) {
  std::vector<std::string> names;
  for (const IdentifiableValue& v : c.identifiable) names.push_back(v.name);
  return names;
}

std::vector<std::string> ReadIdentify(OptionReader* r, const LearnerContext& c) {
  const std::vector<std::string> known = Identifiable(c);
  const std::string one_of = OneOf(known);
  const Json* given = r->Raw("identify");
  if (given == nullptr) return kDefaultIdentify;
  if (given->is_string() && given->get<std::string>() == "all") return known;
  std::vector<std::string> names;
  const bool list = given->is_array() && !given->empty() && given->size() <= known.size();
  for (std::size_t i = 0; list && i < given->size(); ++i) {
    const Json& x = (*given)[i];
    if (!x.is_string() ||
        std::find(known.begin(), known.end(), x.get<std::string>()) == known.end() ||
        std::find(names.begin(), names.end(), x.get<std::string>()) != names.end())
      r->Fail("identify", *given,
              "entry " + std::to_string(i + 1) + " is not one of " + one_of + " (each once)");
    names.push_back(x.get<std::string>());
  }
  if (!list)
    r->Fail("identify", *given,
            "must be \"all\" or a list of 1 to " + std::to_string(known.size()) + " of " + one_of);
  return names;
}

// The typical size of a value the plant names (its start draw's range when it starts at 0).
double ScaleOf(const LearnerContext& c, const std::string& name) {
  for (const IdentifiableValue& v : c.identifiable)
    if (v.name == name) return v.scale;
  return 1;
}

Eigen::MatrixXd Columns(const std::vector<MeasuredRun>& runs, Eigen::VectorXd MeasuredRun::*field,
                        int rows) {
  Eigen::MatrixXd m(rows, static_cast<Eigen::Index>(runs.size()));
  for (std::size_t i = 0; i < runs.size(); ++i)
    m.col(static_cast<Eigen::Index>(i)) = runs[i].*field;
  return m;
}

}  // namespace

struct IdentifiedModel::Config {
  Json options;
  IdentificationOptions identify;
  TaskPlanOptions lm;
  ModelPlanOptions plans;
  double refine_mu = 0;
  bool refine_ilc = false;
  int window = 0, gap = 0;
  int starts = 1;
  bool by_misfit = false;
  double misfit_tolerance = 0;
  std::optional<RbfNetwork> residual;
  double residual_mu = 0;
  std::optional<RlsOptions> residual_rls;

  // "residual": {"kernel", "nodes", "width", "mu"}, read as a network's options.
  void ParseResidual(OptionReader* r, const LearnerContext& context) {
    const Json* given = r->Raw("residual");
    if (given == nullptr || given->is_null()) return;
    if (!given->is_object())
      r->Fail("residual", *given, "must be an object of network options and mu");
    OptionReader s(*given, IdentifiedWho(), "option", "residual.");
    residual = ReadRbfOptions(&s, context);
    residual_mu = s.Number("mu", 1e-4, "≥ 0", NonNegative);
    if (s.Raw("update") != nullptr) {
      const std::string update = s.String("update", "lms");
      if (update != "lms" && update != "rls") s.Fail("update", update, "must be lms or rls");
      if (update == "rls") {
        RlsOptions rls;
        rls.delta = s.Number("delta", 1e-3, "positive", Positive);
        rls.forgetting =
            s.Number("forgetting", 1.0, "in (0, 1]", [](double x) { return x > 0 && x <= 1; });
        residual_rls = rls;
      }
    }
    resolved_residual = s.Finish();
  }
  Json resolved_residual;

  // identify_when, misfit_tolerance; refine. Recorded only when given.
  void ParseSchedule(OptionReader* r) {
    if (r->Raw("identify_when") != nullptr) {
      const std::string when = r->String("identify_when", "schedule");
      if (when != "schedule" && when != "misfit")
        r->Fail("identify_when", when, "must be schedule or misfit");
      by_misfit = when == "misfit";
    }
    if (r->Raw("misfit_tolerance") != nullptr)
      misfit_tolerance = r->Number("misfit_tolerance", 1e-4, "positive", Positive);
    else
      misfit_tolerance = 1e-4;
    if (r->Raw("refine") != nullptr) {
      const std::string refine = r->String("refine", "broyden");
      if (refine != "broyden" && refine != "ilc")
        r->Fail("refine", refine, "must be broyden or ilc");
      refine_ilc = refine == "ilc";
    }
  }

  // warm_start and its settings (model_plans.h). Recorded only when given.
  void ParsePlans(OptionReader* r) {
    plans.plan = lm;
    if (r->Raw("warm_start") != nullptr) plans.warm = r->Bool("warm_start", false);
    if (r->Raw("warm_iterations") != nullptr)
      plans.warm_iterations = r->Integer("warm_iterations", plans.warm_iterations, 1, 1000);
    if (r->Raw("warm_broyden") != nullptr)
      plans.broyden = r->Integer("warm_broyden", plans.broyden, 0, 1000);
    if (r->Raw("warm_window") != nullptr)
      plans.window = r->Integer("warm_window", plans.window, 1, 1000);
    if (r->Raw("warm_tangent") != nullptr) plans.tangent = r->Bool("warm_tangent", false);
    if (r->Raw("warm_heldout") != nullptr) {
      const std::string from = r->String("warm_heldout", "frozen");
      if (from != "frozen" && from != "current")
        r->Fail("warm_heldout", from, "must be frozen or current");
      plans.heldout_current = from == "current";
    }
    if (r->Raw("warm_mu") != nullptr)
      plans.warm_mu = r->Number("warm_mu", 1e-4, "positive", Positive);
    if (r->Raw("warm_fresh") != nullptr) plans.fresh = r->Bool("warm_fresh", false);
    if (r->Raw("warm_heldout_iterations") != nullptr)
      plans.heldout_iterations = r->Integer("warm_heldout_iterations", 0, 1, 1000);
  }

  static Config Parse(const Json& options, const LearnerContext& context) {
    OptionReader r(options, IdentifiedWho());
    Config f;
    f.identify.parameters = ReadIdentify(&r, context);
    f.window = r.Integer("window", 40, 1, 10000);
    f.gap = r.Integer("identify_gap", 50, 1, 1000000);
    f.identify.max_iterations = r.Integer("identify_iterations", 15, 1, 1000);
    f.identify.fd_step = r.Number("identify_fd_step", 1e-5, "positive", Positive);
    f.identify.prior_weight = r.Number("identify_prior", 0.0, "≥ 0", NonNegative);
    f.identify.threads = context.threads;
    TaskPlanOptions plan;
    plan.rho = 3e-9;
    plan.solver.max_iterations = 20;
    plan.solver.cost_tolerance = 1e-9;
    f.lm = TaskPlanOptions::FromReader(&r, plan);
    const std::string differences = r.String("differences", "forward");
    const std::optional<Differences> named = ValueOf(differences, kDifferencesNames);
    if (!named) r.Fail("differences", differences, "must be " + NamesOf(kDifferencesNames));
    f.lm.differences = *named;
    f.refine_mu = r.Number("refine_mu", 1e-8, "≥ 0", NonNegative);
    f.starts = r.Integer("identify_starts", 4, 1, 100);
    f.ParseSchedule(&r);
    f.ParsePlans(&r);
    f.ParseResidual(&r, context);
    if (f.lm.rho + f.refine_mu <= 0)
      r.Fail("refine_mu", f.refine_mu, "rho + refine_mu must be > 0");
    f.options = r.Finish();
    f.options["identify"] = f.identify.parameters;
    if (f.residual) f.options["residual"] = f.resolved_residual;
    return f;
  }
};

void IdentifiedModel::CheckOptions(const Json& options, const LearnerContext& context) {
  Config::Parse(options, context);
}

IdentifiedModel::IdentifiedModel(const Json& options, const LearnerContext& context)
    : IdentifiedModel(Config::Parse(options, context), context, std::in_place) {}

IdentifiedModel::IdentifiedModel(const Config& c, const LearnerContext& context, std::in_place_t)
    : LearnerBase(context, c.options),
      identify_(c.identify),
      lm_(c.lm),
      refine_mu_(c.refine_mu),
      refine_ilc_(c.refine_ilc),
      window_(c.window),
      gap_(c.gap),
      starts_(c.starts),
      by_misfit_(c.by_misfit),
      misfit_tol_(c.misfit_tolerance),
      residual_net_(c.residual),
      residual_mu_(c.residual_mu),
      plans_(c.plans, context.box()) {
  if (residual_net_) k_r_ = Eigen::MatrixXd::Zero(context.nu, residual_net_->size());
  if (residual_net_ && c.residual_rls)
    residual_rls_.emplace(context.nu, residual_net_->size(), *c.residual_rls);
  if (!context.model)
    throw std::invalid_argument(IdentifiedWho() + " needs an offline model to identify");
  try {
    start_ = StartValues(*context.model, identify_.parameters);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(IdentifiedWho() + ": option 'identify': " + e.what());
  }
  values_ = start_;
  Rebuild();
}

void IdentifiedModel::Rebuild() {
  current_ = context().model->WithParameters(values_);
  current_key_ = values_.dump();
}

void IdentifiedModel::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                                Eigen::Ref<Eigen::VectorXd> u) const {
  u = plans_.Predict(*current_, current_key_, p);
  if (residual_net_) u.noalias() += k_r_ * residual_net_->Regressor(p);
}

void IdentifiedModel::DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                                Eigen::Ref<Eigen::VectorXd> u) {
  const TaskPlan plan = plans_.Propose(*current_, p, residual_net_.has_value());
  if (plan.saturated) ++plans_saturated_;
  u = plan.u;
  last_plan_ = plan.u;
  last_g_.resize(0, 0);
  if (!residual_net_) return;
  u.noalias() += k_r_ * residual_net_->Regressor(p);
  if (plan.status != LmStatus::kFailed) last_g_ = plan.jacobian;
}

// The residual's correction from the Gauss–Newton step the run implies with the plan's
// Jacobian (the header): LMS [S 60, 63] (the step itself, normalized), or RLS on its target.
void IdentifiedModel::UpdateResidual(const TaskRecord& task) {
  if (!residual_net_ || last_g_.rows() != ny()) return;
  const Eigen::VectorXd phi = residual_net_->Regressor(task.p);
  DampedStep step(nu());
  Eigen::VectorXd du(nu());
  if (!step.Compute(last_g_, task.result.y, task.u, lm_.rho, residual_mu_, du)) return;
  if (!residual_rls_) {
    k_r_.noalias() += du * phi.transpose() / phi.squaredNorm();
    return;
  }
  Eigen::VectorXd e(nu());
  residual_rls_->Update(k_r_, phi, task.u - last_plan_ + du, e);
}

void IdentifiedModel::Keep(MeasuredRun run) {
  runs_.push_back(std::move(run));
  if (static_cast<int>(runs_.size()) > window_) runs_.erase(runs_.begin());
}

Outcome IdentifiedModel::DoObserve(const TaskRecord& task) {
  UpdateResidual(task);
  last_g_.resize(0, 0);
  Keep(MeasuredRun{task.p, task.u, task.result.y});
  ++tasks_;
  return Outcome::kUpdated;  // a run kept
}

// The identification, when one is due (after the task's run is kept).
void IdentifiedModel::DoExplore(const TaskRecord& task, Probes* /*probes*/) {
  if (!task.result.ok() || !IdentificationDue(task)) return;
  Reidentify();
  next_identify_ =
      std::min(tasks_ + gap_, std::max(tasks_ + 1, static_cast<long>(std::ceil(1.5 * tasks_))));
}

// By the schedule; with identify_when "misfit", after the first three tasks only when the
// run is not what the model predicts: ‖Ŷ − Y‖² > 4 r̄ + tolerance · ‖Y‖², r̄ the last fit's
// mean squared residual per run (one model run). Outside its class the model never
// predicts Y whole: what it misses is the fit's residual, not a change.

bool IdentifiedModel::IdentificationDue(const TaskRecord& task) {
  if (!by_misfit_ || tasks_ <= 3) return tasks_ >= next_identify_;
  const std::unique_ptr<Plant> model = current_->Clone();
  const TaskResult predicted = model->Run(task.p, task.u);
  if (!predicted.ok()) return true;
  return (predicted.y - task.result.y).squaredNorm() >
         4 * fit_level_ + misfit_tol_ * task.result.y.squaredNorm();
}

// From the last estimate on the runs kept; the model rebuilt with the new values. An
// identification whose cost is not finite (the model diverged on every trial) keeps them.
void IdentifiedModel::Reidentify() {
  Identification id = Identify(*context().model, values_, runs_, identify_, &start_);
  identification_runs_ += id.runs;
  double y2 = 0;
  for (const MeasuredRun& r : runs_) y2 += r.y.squaredNorm();
  // A fit that leaves more than kFitted of Σ‖Y‖²: a local minimum, perhaps; the other starts.
  for (int s = 1; s < starts_ && !(id.data_cost <= kFitted * y2); ++s) {
    Identification other = Identify(*context().model, OtherStart(s), runs_, identify_, &start_);
    identification_runs_ += other.runs;
    if (other.cost < id.cost) id = std::move(other);
  }
  ++identifications_;
  last_ = id.ToJson();
  last_["tasks"] = tasks_;
  if (!std::isfinite(id.cost) || id.cost > id.cost_start) return;
  fit_level_ = id.data_cost / static_cast<double>(runs_.size());
  values_ = id.values;
  Rebuild();
  plans_.ModelChanged();
}

// Start s of the identification: the model's values, each times a factor in [0.5, 1.5] (a
// zero one: a value in [0, its scale]), a pure function of s.
Json IdentifiedModel::OtherStart(int s) const {
  Rng rng(DeriveSeed(static_cast<std::uint64_t>(s), "identified_model start"));
  Json start = start_;
  for (auto& [key, value] : start.items()) {
    const double scale = ScaleOf(context(), key);
    const auto draw = [&](double x) {
      return x > 0 ? x * rng.Uniform(0.5, 1.5) : rng.Uniform(0, scale);
    };
    if (value.is_number()) {
      value = draw(value.get<double>());
    } else {
      for (Json& x : value) x = draw(x.get<double>());
    }
  }
  return start;
}

// Gauss–Newton steps on the plant from the plan, with the identified model's Jacobian there:
// by central differences, or by the tangent equations where the plans use them (the model's
// Y at U a run more: what a model without them differences forward from).
void IdentifiedModel::DoRefine(const TaskRecord& first, Refinement* refinement) const {
  const std::unique_ptr<Plant> model = current_->Clone();
  Eigen::MatrixXd g;
  try {
    if (lm_.differences == Differences::kTangent) {
      const TaskResult at_u = model->Run(first.p, first.u);
      if (!at_u.ok()) return;
      model->Jacobian(first.p, first.u, at_u.y, lm_.fd_step, Differences::kTangent, &g);
    } else {
      g = CentralDifferenceJacobian(model.get(), first.p, first.u, lm_.fd_step);
    }
  } catch (const std::runtime_error&) {
    return;  // the model diverges near the plan: no slope to step with
  }
  GaussNewtonRefinement(std::move(g), lm_.rho, refine_mu_, first.u, first.result, refinement,
                        refine_ilc_);
}

Json IdentifiedModel::DoReport() const {
  Json report{{"identifications", identifications_},
              {"identification_runs", identification_runs_},
              {"runs_kept", runs_.size()},
              {"plans_saturated", plans_saturated_},
              {"values", values_}};
  if (!last_.is_null()) report["last"] = last_;
  return report;
}

Json IdentifiedModel::DoSaveState() const {
  return Json{
      {"values", values_},
      {"p", MatrixToJson(Columns(runs_, &MeasuredRun::p, np()), "p")},
      {"u", MatrixToJson(Columns(runs_, &MeasuredRun::u, nu()), "u")},
      {"y", MatrixToJson(Columns(runs_, &MeasuredRun::y, ny()), "y")},
      {"tasks", tasks_},
      {"next_identify", next_identify_},
      {"identifications", identifications_},
      {"identification_runs", identification_runs_},
      {"last", last_},
      {"fit_level", fit_level_},
      {"plans_saturated", plans_saturated_},
      {"plans", plans_.ToJson()},
      {"residual", residual_net_ ? MatrixToJson(k_r_, "K_r") : Json()},
      {"residual_p", residual_rls_ ? MatrixToJson(residual_rls_->Covariance(), "P") : Json()}};
}

void IdentifiedModel::DoLoadState(const Json& state) {
  const std::string what = IdentifiedWho() + " state ";
  const Eigen::MatrixXd p = MatrixFromJson(state.at("p"), what + "p", np(), -1);
  const Eigen::Index n = p.cols();
  if (n > window_) throw std::invalid_argument(what + "holds more runs than its window");
  const Eigen::MatrixXd u = MatrixFromJson(state.at("u"), what + "u", nu(), n);
  const Eigen::MatrixXd y = MatrixFromJson(state.at("y"), what + "y", ny(), n);
  // The values of the parameters it identifies, each shaped as the model's, that the model
  // takes; the variant built here is the one it plans on.
  const Json values = state.at("values");
  const bool shaped =
      values.is_object() && values.size() == start_.size() &&
      std::all_of(start_.items().begin(), start_.items().end(), [&](const auto& kv) {
        const Json* v = values.contains(kv.key()) ? &values.at(kv.key()) : nullptr;
        return v != nullptr && v->type() == kv.value().type() && v->size() == kv.value().size();
      });
  if (!shaped)
    throw std::invalid_argument(what + "values: not one value of each of " + start_.dump());
  std::shared_ptr<const Plant> current;
  try {
    current = context().model->WithParameters(values);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + "values: " + e.what());
  }
  std::vector<MeasuredRun> runs;
  for (Eigen::Index i = 0; i < n; ++i) runs.push_back(MeasuredRun{p.col(i), u.col(i), y.col(i)});
  constexpr long long kMax = std::numeric_limits<long>::max();
  const long tasks = IntegerIn(state.at("tasks"), what + "tasks", 0, kMax);
  const long next = IntegerIn(state.at("next_identify"), what + "next_identify", 1, kMax);
  const int identifications = static_cast<int>(
      IntegerIn(state.at("identifications"), what + "identifications", 0, OptionReader::kMaxInt));
  const long identification_runs =
      IntegerIn(state.at("identification_runs"), what + "identification_runs", 0, kMax);
  if (residual_net_)
    k_r_ = MatrixFromJson(state.at("residual"), what + "residual", nu(), residual_net_->size());
  if (residual_rls_)
    residual_rls_->SetCovariance(MatrixFromJson(state.at("residual_p"), what + "residual_p",
                                                residual_net_->size(), residual_net_->size()),
                                 what + "residual_p");
  const double fit_level = state.at("fit_level").get<double>();
  if (!NonNegative(fit_level)) throw std::invalid_argument(what + "fit_level: must be ≥ 0");
  const long saturated = IntegerIn(state.at("plans_saturated"), what + "plans_saturated", 0, kMax);
  plans_.FromJson(state.at("plans"), np(), nu(), ny(), what + "plans ");
  runs_ = std::move(runs);
  fit_level_ = fit_level;
  plans_saturated_ = saturated;
  tasks_ = tasks;
  next_identify_ = next;
  identifications_ = identifications;
  identification_runs_ = identification_runs;
  last_ = state.at("last");
  values_ = values;
  current_ = std::move(current);
  current_key_ = values_.dump();
}

}  // namespace taskff
