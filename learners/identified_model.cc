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
            "must be a list of 1 to " + std::to_string(known.size()) + " of " + one_of);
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
  double refine_mu = 0;
  int window = 0, gap = 0;
  int starts = 1;
  std::optional<RbfNetwork> residual;
  double residual_mu = 0;

  // "residual": {"kernel", "nodes", "width", "mu"}, read as a network's options.
  void ParseResidual(OptionReader* r, const LearnerContext& context) {
    const Json* given = r->Raw("residual");
    if (given == nullptr || given->is_null()) return;
    if (!given->is_object())
      r->Fail("residual", *given, "must be an object of network options and mu");
    OptionReader s(*given, IdentifiedWho(), "option", "residual.");
    residual = ReadRbfOptions(&s, context);
    residual_mu = s.Number("mu", 1e-4, "≥ 0", NonNegative);
    resolved_residual = s.Finish();
  }
  Json resolved_residual;

  static Config Parse(const Json& options, const LearnerContext& context) {
    OptionReader r(options, IdentifiedWho());
    Config f;
    f.identify.parameters = ReadIdentify(&r, context);
    f.window = r.Integer("window", 40, 1, 10000);
    f.gap = r.Integer("identify_gap", 50, 1, 1000000);
    f.identify.max_iterations = r.Integer("identify_iterations", 15, 1, 1000);
    f.identify.fd_step = r.Number("identify_fd_step", 1e-5, "positive", Positive);
    f.identify.threads = context.threads;
    TaskPlanOptions plan;
    plan.rho = 3e-9;
    plan.solver.max_iterations = 20;
    plan.solver.cost_tolerance = 1e-9;
    f.lm = TaskPlanOptions::FromReader(&r, plan);
    const std::string differences = r.String("differences", "forward");
    if (differences != "forward" && differences != "central")
      r.Fail("differences", differences, "must be forward or central");
    f.lm.differences = differences == "forward" ? Differences::kForward : Differences::kCentral;
    f.refine_mu = r.Number("refine_mu", 1e-8, "≥ 0", NonNegative);
    f.starts = r.Integer("identify_starts", 4, 1, 100);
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
      window_(c.window),
      gap_(c.gap),
      starts_(c.starts),
      residual_net_(c.residual),
      residual_mu_(c.residual_mu) {
  if (residual_net_) k_r_ = Eigen::MatrixXd::Zero(context.nu, residual_net_->size());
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

void IdentifiedModel::Rebuild() { current_ = context().model->WithParameters(values_); }

// U(p) = argmin ‖Y_θ̂(p, U)‖² + ρ‖U‖² on the identified model, from U = 0.
TaskPlan IdentifiedModel::Plan(const Eigen::Ref<const Eigen::VectorXd>& p, bool jacobian) const {
  const std::unique_ptr<Plant> model = current_->Clone();
  TaskPlanOptions o = lm_;
  o.final_jacobian = jacobian;
  TaskPlan r = PlanTask(model.get(), p, Eigen::VectorXd::Zero(nu()), o);
  if (r.status == LmStatus::kFailed) r.u = Eigen::VectorXd::Zero(nu());  // no plan: U = 0
  return r;
}

void IdentifiedModel::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                                Eigen::Ref<Eigen::VectorXd> u) const {
  u = Plan(p, false).u;
  if (residual_net_) u.noalias() += k_r_ * residual_net_->Regressor(p);
}

void IdentifiedModel::DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                                Eigen::Ref<Eigen::VectorXd> u) {
  const TaskPlan plan = Plan(p, residual_net_.has_value());
  u = plan.u;
  last_g_.resize(0, 0);
  if (!residual_net_) return;
  u.noalias() += k_r_ * residual_net_->Regressor(p);
  if (plan.status != LmStatus::kFailed) last_g_ = plan.jacobian;
}

// The sensitivity update of the residual [S 60, 63] with the plan's Jacobian.
void IdentifiedModel::UpdateResidual(const TaskRecord& task) {
  if (!residual_net_ || last_g_.rows() != ny()) return;
  const Eigen::VectorXd phi = residual_net_->Regressor(task.p);
  DampedStep step(nu());
  Eigen::VectorXd du(nu());
  if (!step.Compute(last_g_, task.result.y, task.u, lm_.rho, residual_mu_, du)) return;
  k_r_.noalias() += du * phi.transpose() / phi.squaredNorm();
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
  if (!task.result.ok()) return;
  if (tasks_ < next_identify_) return;
  Reidentify();
  next_identify_ =
      std::min(tasks_ + gap_, std::max(tasks_ + 1, static_cast<long>(std::ceil(1.5 * tasks_))));
}

// From the last estimate on the runs kept; the model rebuilt with the new values. An
// identification whose cost is not finite (the model diverged on every trial) keeps them.
void IdentifiedModel::Reidentify() {
  Identification id = Identify(*context().model, values_, runs_, identify_);
  identification_runs_ += id.runs;
  double y2 = 0;
  for (const MeasuredRun& r : runs_) y2 += r.y.squaredNorm();
  // A fit that leaves more than kFitted of Σ‖Y‖²: a local minimum, perhaps; the other starts.
  for (int s = 1; s < starts_ && !(id.cost <= kFitted * y2); ++s) {
    Identification other = Identify(*context().model, OtherStart(s), runs_, identify_);
    identification_runs_ += other.runs;
    if (other.cost < id.cost) id = std::move(other);
  }
  ++identifications_;
  last_ = id.ToJson();
  last_["tasks"] = tasks_;
  if (!std::isfinite(id.cost) || id.cost > id.cost_start) return;
  values_ = id.values;
  Rebuild();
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

// Gauss–Newton steps on the plant from the plan, with the identified model's Jacobian there.
void IdentifiedModel::DoRefine(const TaskRecord& first, Refinement* refinement) const {
  const std::unique_ptr<Plant> model = current_->Clone();
  Eigen::MatrixXd g;
  try {
    g = CentralDifferenceJacobian(model.get(), first.p, first.u, lm_.fd_step);
  } catch (const std::runtime_error&) {
    return;  // the model diverges near the plan: no slope to step with
  }
  GaussNewtonRefinement(std::move(g), lm_.rho, refine_mu_, first.u, first.result, refinement);
}

Json IdentifiedModel::DoReport() const {
  Json report{{"identifications", identifications_},
              {"identification_runs", identification_runs_},
              {"runs_kept", runs_.size()},
              {"values", values_}};
  if (!last_.is_null()) report["last"] = last_;
  return report;
}

Json IdentifiedModel::DoSaveState() const {
  return Json{{"values", values_},
              {"p", MatrixToJson(Columns(runs_, &MeasuredRun::p, np()), "p")},
              {"u", MatrixToJson(Columns(runs_, &MeasuredRun::u, nu()), "u")},
              {"y", MatrixToJson(Columns(runs_, &MeasuredRun::y, ny()), "y")},
              {"tasks", tasks_},
              {"next_identify", next_identify_},
              {"identifications", identifications_},
              {"identification_runs", identification_runs_},
              {"last", last_},
              {"residual", residual_net_ ? MatrixToJson(k_r_, "K_r") : Json()}};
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
  runs_ = std::move(runs);
  tasks_ = tasks;
  next_identify_ = next;
  identifications_ = identifications;
  identification_runs_ = identification_runs;
  last_ = state.at("last");
  values_ = values;
  current_ = std::move(current);
}

}  // namespace taskff
