#include "src/plants/arm_plant.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "src/io/files.h"
#include "src/io/text.h"
#include "src/plants/arm_servo.h"

namespace taskff {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

std::unique_ptr<Plant> ArmPlant::FromOptions(OptionReader* reader, const Json& object) {
  const ArmOptions options = ReadArmOptions(reader);
  try {
    return std::make_unique<ArmPlant>(options);
  } catch (const ArmOptionError& e) {  // an option that does not fit the model, as written
    reader->Fail(e.option, object.is_object() ? object.value(e.option, e.value) : e.value, e.why);
  } catch (const std::exception& e) {  // the options are valid: the model file is not
    reader->Fail("model_path", options.model_path, e.what());
  }
}

std::unique_ptr<Plant> ArmPlant::WithParameters(const Json& values) const {
  OptionReader r(values, "arm parameters", "parameter");
  ArmOptions o = options_;
  ReadArmValues(&r, &o.physical);
  r.Finish();
  try {
    return std::make_unique<ArmPlant>(o);
  } catch (const ArmOptionError& e) {
    throw std::invalid_argument("arm parameters: parameter '" + e.option + "' = " + e.value.dump() +
                                ": " + e.why);
  }
}

Json ArmPlant::NominalOptions(const Json& plant) { return NominalArmOptions(plant); }

std::vector<std::string> ArmPlant::y_channels() const {
  std::vector<std::string> names;
  for (const char* kind : {"theta", "spring"})
    for (int i = 0; i < links(); ++i) names.push_back(kind + std::to_string(i + 1));
  for (int i = 0; i < links(); ++i)
    if (arm_.gearadr[i] >= 0) names.push_back("gearspring" + std::to_string(i + 1));
  for (int i = 0; i < links(); ++i)
    if (arm_.fadr[i] >= 0) names.push_back("flex" + std::to_string(i + 1));
  return names;
}

std::vector<IdentifiableValue> ArmPlant::identifiable() const {
  std::vector<IdentifiableValue> values;
  for (const ArmValueRow& r : kArmValueTable) {
    if (!r.identifiable || (r.element == ArmElement::kPayloadBody && arm_.payload_body < 0))
      continue;
    values.push_back({r.name, r.range != ArmRange::kPositive, r.scale,
                      r.range == ArmRange::kDelay ? ArmOptions::kMaxDelay : kInfinity});
  }
  return values;
}

namespace {
const ArmOptions& Validated(const ArmOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("arm options: " + why);
  return options;
}

// The task box of SPEC §10 (arm_plant.h): relative joints, the shoulder's increment or its
// absolute angle, the payload.
TaskBox MakeArmTaskBox(const ArmOptions& options, const ArmStructure& arm) {
  const int n = arm.links;
  std::vector<double> lower, upper;
  std::vector<std::string> names;
  auto add = [&](double lo, double hi, const std::string& name) {
    lower.push_back(lo);
    upper.push_back(hi);
    names.push_back("p" + std::to_string(names.size() + 1) + " (" + name + ")");
  };
  if (!arm.gravity && n == 2) {  // the papers' names
    add(M_PI / 4, 3 * M_PI / 4, "elbow start");
    add(M_PI / 4, 3 * M_PI / 4, "elbow goal");
    add(-M_PI / 2, M_PI / 2, "shoulder increment");
  } else {
    for (const char* when : {"start", "goal"}) {
      if (arm.gravity) add(-M_PI / 4, M_PI / 4, std::string("q1 ") + when);
      for (int i = 1; i < n; ++i)
        add(M_PI / 4, 3 * M_PI / 4, "q" + std::to_string(i + 1) + " " + when);
    }
    if (!arm.gravity) add(-M_PI / 2, M_PI / 2, "shoulder increment");
  }
  if (options.payload_is_task_parameter) add(0.0, options.payload_max, "payload");
  TaskBox box(
      Eigen::Map<const Eigen::VectorXd>(lower.data(), static_cast<Eigen::Index>(lower.size())),
      Eigen::Map<const Eigen::VectorXd>(upper.data(), static_cast<Eigen::Index>(upper.size())),
      names);
  // A chained sequence: every joint starts where the previous task left it (the
  // horizontal shoulder is cyclic: its increment is drawn afresh).
  const int starts = arm.gravity ? n : n - 1;
  std::vector<std::pair<int, int>> chain;
  for (int i = 0; i < starts; ++i) chain.emplace_back(i, starts + i);
  box.set_chain(chain);
  return box;
}

}  // namespace

ArmPlant::ArmPlant(const ArmOptions& options)
    : ArmPlant(options, BuildArmModel(Validated(options))) {}

ArmPlant::ArmPlant(const ArmOptions& options, ArmModel built)
    : options_(options),
      arm_(std::move(built.arm)),
      params_(std::move(built.parameters)),
      kp_(std::move(built.kp)),
      kd_(std::move(built.kd)),
      basis_(options_.spline_degree, options_.spline_intervals, options_.motion_time, arm_.links),
      box_(MakeArmTaskBox(options_, arm_)),
      nominal_stiffness_(std::move(built.nominal_stiffness)),
      extra_forces_(built.extra_forces),
      model_(built.model.release(), MjModelDeleter()),
      nominal_model_(built.nominal
                         ? std::shared_ptr<const mjModel>(built.nominal.release(), MjModelDeleter())
                         : nullptr),
      timestep_(built.grid.h),
      steps_(built.grid.steps),
      motion_steps_(built.grid.motion_steps),
      sample_steps_(std::move(built.grid.sample_steps)) {
  InstallMujocoHandlers();
  mjcb_control = &Servo::Callback;
  if (options_.payload_is_task_parameter) payload_model_ = CopyMujocoModel(*model_);
  data_.reset(mj_makeData(Model()));
  if (!data_) throw std::runtime_error("mj_makeData failed for '" + options_.model_path + "'");
  if (nominal_model_) gravity_data_.reset(mj_makeData(nominal_model_.get()));
}

ArmPlant::ArmPlant(const ArmPlant& other)
    : Plant(other),
      options_(other.options_),
      arm_(other.arm_),
      params_(other.params_),
      kp_(other.kp_),
      kd_(other.kd_),
      basis_(other.basis_),
      box_(other.box_),
      nominal_stiffness_(other.nominal_stiffness_),
      extra_forces_(other.extra_forces_),
      model_(other.model_),
      nominal_model_(other.nominal_model_),
      payload_model_(other.payload_model_ ? CopyMujocoModel(*other.payload_model_) : nullptr),
      data_(mj_makeData(Model())),
      gravity_data_(other.nominal_model_ ? mj_makeData(other.nominal_model_.get()) : nullptr),
      timestep_(other.timestep_),
      steps_(other.steps_),
      motion_steps_(other.motion_steps_),
      sample_steps_(other.sample_steps_) {}

std::unique_ptr<Plant> ArmPlant::Clone() const { return std::make_unique<ArmPlant>(*this); }

Json ArmPlant::parameters() const { return ArmParametersJson(options_, params_, kp_, kd_); }

Eigen::VectorXd ArmPlant::Start(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const int n = links();
  Eigen::VectorXd q(n);
  if (arm_.gravity) {
    q = p.head(n);
  } else {
    q[0] = 0.0;
    q.tail(n - 1) = p.head(n - 1);
  }
  return q;
}

Eigen::VectorXd ArmPlant::Goal(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const int n = links();
  Eigen::VectorXd q(n);
  if (arm_.gravity) {
    q = p.segment(n, n);
  } else {
    q[0] = p[2 * n - 2];
    q.tail(n - 1) = p.segment(n - 1, n - 1);
  }
  return q;
}

Eigen::VectorXd ArmPlant::TestMotion() const {
  const int n = links();
  Eigen::VectorXd lambda(n), nu(n);
  lambda.setConstant(60 * kDeg);
  nu.setConstant(105 * kDeg);
  lambda[0] = arm_.gravity ? -20 * kDeg : 0.0;
  nu[0] = arm_.gravity ? 25 * kDeg : 70 * kDeg;
  Eigen::VectorXd p(np());
  if (arm_.gravity) {
    p.head(n) = lambda;
    p.segment(n, n) = nu;
  } else {
    p.head(n - 1) = lambda.tail(n - 1);
    p.segment(n - 1, n - 1) = nu.tail(n - 1);
    p[2 * n - 2] = nu[0];
  }
  if (options_.payload_is_task_parameter) p[np() - 1] = params_.at(ArmValue::kPayload);
  return p;
}

// At rest at λ: the rotors at γ, a gear where its rotor is, a flexible link straight.
void ArmPlant::SetInitialState(const double* lambda, const double* gamma) {
  mj_resetData(Model(), data_.get());
  for (int i = 0; i < links(); ++i) {
    data_->qpos[arm_.qadr[i]] = lambda[i];
    data_->qpos[arm_.gadr[i]] = gamma[i];
    if (arm_.gearadr[i] >= 0) data_->qpos[arm_.gearadr[i]] = gamma[i];
    if (arm_.fadr[i] >= 0) data_->qpos[arm_.fadr[i]] = 0;
  }
}

std::string ArmPlant::CheckDiverged() const {
  static const struct {
    int id;
    const char* name;
    const char* field;  // what MuJoCo's text of the warning names
  } kWarnings[] = {{mjWARN_BADQPOS, "BADQPOS", "QPOS"},
                   {mjWARN_BADQVEL, "BADQVEL", "QVEL"},
                   {mjWARN_BADQACC, "BADQACC", "QACC"},
                   {mjWARN_BADCTRL, "BADCTRL", "CTRL"},
                   {mjWARN_INERTIA, "INERTIA", "inertia"}};
  // The text is MuJoCo's last message; the name given is the raised warning it is about
  // (several may be raised in one step), so that the two agree.
  const char* name = nullptr;
  std::string text;
  for (const auto& w : kWarnings) {
    if (data_->warning[w.id].number == 0) continue;
    if (name == nullptr) text = TakeMujocoWarning();  // only when one is raised: every step
    const bool named = text.find(w.field) != std::string::npos;
    if (name == nullptr || named) name = w.name;
    if (named) break;
  }
  if (name != nullptr)
    return std::string("MuJoCo warning ") + name + (text.empty() ? "" : ": " + text);
  for (int i = 0; i < model_->nq; ++i) {
    if (!std::isfinite(data_->qpos[i])) return "non-finite joint position";
  }
  for (int i = 0; i < model_->nv; ++i) {
    if (!std::isfinite(data_->qvel[i])) return "non-finite joint velocity";
  }
  return {};
}

void ArmPlant::Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                        const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record,
                        TaskResult* result) {
  Servo servo;
  double deflection[kMaxArmLinks] = {};
  Prepare(p, u.data(), &servo, deflection);
  ActiveServoScope<Servo> scope(&servo);
  span_states_.valid = false;
  Integrate(&servo, 0, deflection, record, result, &span_states_.states);
  result->saturated = servo.saturated;
  if (!result->ok()) return;
  span_states_.p = p;
  span_states_.u = u;
  span_states_.commanded = std::move(servo.commanded);  // with a delay, part of the state
  span_states_.valid = true;
}

// The state a step reads (with the servo's stages computed from it): positions,
// velocities, activations and the solver's warm start.
void ArmPlant::SaveState(std::vector<double>* out) const {
  const mjModel* m = Model();
  out->insert(out->end(), data_->qpos, data_->qpos + m->nq);
  out->insert(out->end(), data_->qvel, data_->qvel + m->nv);
  out->insert(out->end(), data_->act, data_->act + m->na);
  out->insert(out->end(), data_->qacc_warmstart, data_->qacc_warmstart + m->nv);
}

void ArmPlant::RestoreState(const double* in) {
  const mjModel* m = Model();
  mj_resetData(m, data_.get());
  std::copy(in, in + m->nq, data_->qpos);
  in += m->nq;
  std::copy(in, in + m->nv, data_->qvel);
  in += m->nv;
  std::copy(in, in + m->na, data_->act);
  in += m->na;
  std::copy(in, in + m->nv, data_->qacc_warmstart);
}

int ArmPlant::StateSize() const {
  const mjModel* m = Model();
  return m->nq + 2 * m->nv + m->na;
}

// With a delay: the torque commanded at step k, just reached, for later stages.
void ArmPlant::Command(Servo* servo, int k) const {
  if (!delayed()) return;
  double tau[kMaxArmLinks], uff[kMaxArmLinks], qd[kMaxArmLinks];
  servo->t_mid = (k + 0.5) * timestep_;
  servo->Compute(data_.get(), k * timestep_, tau, uff, qd);
  servo->commanded.insert(servo->commanded.end(), tau, tau + links());
}

void ArmPlant::Integrate(Servo* servo, int first_step, const double* deflection, Trajectory* record,
                         TaskResult* result, std::vector<double>* span_states,
                         const std::function<void(int)>& at_step) {
  if (delayed()) servo->commanded.reserve(static_cast<std::size_t>(steps_ + 1) * links());
  Command(servo, first_step);
  if (record != nullptr) StartRecord(servo, record);
  if (span_states != nullptr) span_states->clear();
  const int span_steps = motion_steps_ / basis_.intervals();
  TakeMujocoWarning();  // forget warnings of earlier runs on this thread
  std::size_t next_sample = static_cast<std::size_t>(
      std::upper_bound(sample_steps_.begin(), sample_steps_.end(), first_step) -
      sample_steps_.begin());
  if (at_step) at_step(first_step);
  for (int k = first_step; k < steps_; ++k) {
    if (span_states != nullptr && k % span_steps == 0 && k / span_steps < basis_.intervals())
      SaveState(span_states);
    data_->time = k * timestep_;
    servo->t_mid = (k + 0.5) * timestep_;
    mj_step(Model(), data_.get());
    Command(servo, k + 1);
    const std::string diverged = CheckDiverged();
    if (!diverged.empty()) {
      std::ostringstream os;
      os << diverged << " in the step from t = " << k * timestep_;
      result->status = TaskStatus::kDiverged;
      result->message = os.str();
      return;
    }
    if (at_step) at_step(k + 1);
    for (; next_sample < sample_steps_.size() && sample_steps_[next_sample] == k + 1; ++next_sample)
      Sample(*servo, deflection, result->y.data() + (ny() / options_.samples) * next_sample);
    if (record != nullptr) AppendRow(*servo, (k + 1) * timestep_, record);
  }
  if (next_sample != sample_steps_.size()) {
    throw std::logic_error("arm: not every output sample was taken");
  }
}

// A weight acts from the first span of its coefficient on: before it, the perturbed run is
// the run at U step for step (the same state, the same servo, the same torques commanded for
// a delay), so it begins there, from the state the run at U saved, and takes only the steps
// after. Bit for bit the full run's Y.
double ArmPlant::DoJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                            const Eigen::Ref<const Eigen::VectorXd>& u,
                            const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                            Differences differences, Eigen::MatrixXd* jacobian) {
  if (differences == Differences::kTangent && HasTangent()) return TangentJacobian(p, u, jacobian);
  double runs = 0;
  if (!span_states_.valid || span_states_.p != p || span_states_.u != u) {
    const TaskResult at_u = RunWithoutNoise(p, u);
    runs += 1;
    if (!at_u.ok())
      throw std::runtime_error(
          name() + ": finite-difference Jacobian: the task at U diverged: " + at_u.message);
  }
  const std::vector<double> states = span_states_.states;  // the perturbed runs overwrite it
  const std::vector<double> commanded = span_states_.commanded;
  span_states_.valid = false;
  const bool central = differences == Differences::kCentral;
  const int span_steps = motion_steps_ / basis_.intervals();
  Eigen::VectorXd perturbed = u;
  TaskResult plus, minus;
  plus.y.resize(ny());
  minus.y.resize(ny());
  Servo servo;
  double deflection[kMaxArmLinks] = {};
  Prepare(p, perturbed.data(), &servo, deflection);  // once: every run reads perturbed's weights
  ActiveServoScope<Servo> scope(&servo);
  const auto run_from = [&](int span, double value, TaskResult* r, int j) {
    perturbed[j] = value;
    RestoreState(&states[static_cast<std::size_t>(span) * StateSize()]);
    if (delayed())  // the torques commanded before the knot: the run at U's
      servo.commanded.assign(
          commanded.begin(),
          commanded.begin() + static_cast<std::ptrdiff_t>(span) * span_steps * links());
    r->status = TaskStatus::kOk;
    Integrate(&servo, span * span_steps, deflection, nullptr, r, nullptr);
    for (Eigen::Index i = 0; r->ok() && i < r->y.size(); ++i)
      if (!std::isfinite(r->y[i])) r->status = TaskStatus::kDiverged;
    if (!r->ok()) {
      throw std::runtime_error(name() + ": finite-difference Jacobian: the task perturbed in U[" +
                               std::to_string(j + 1) + "] diverged: " +
                               (r->message.empty() ? "non-finite output Y" : r->message));
    }
    perturbed[j] = u[j];
    runs += static_cast<double>(steps_ - span * span_steps) / steps_;
  };
  for (int j = 0; j < nu(); ++j) {
    const int span = basis_.FirstSpan(j / links());
    run_from(span, u[j] + step, &plus, j);
    if (central) run_from(span, u[j] - step, &minus, j);
    jacobian->col(j) = central ? Eigen::VectorXd((plus.y - minus.y) / (2 * step))
                               : Eigen::VectorXd((plus.y - y) / step);
  }
  return runs;
}

double ArmPlant::TimeBareStepping() const {
  const mjModel* model = Model();
  MjDataPtr data(mj_makeData(model));
  mj_resetData(model, data.get());
  const Eigen::VectorXd start = Start(TestMotion());
  for (int i = 0; i < links(); ++i) {
    data->qpos[arm_.qadr[i]] = data->qpos[arm_.gadr[i]] = start[i];
    data->ctrl[arm_.actuator[i]] = 5.0;
  }
  // taskff's control callback stays installed (it is global, and other threads may be
  // simulating); with no servo active on this thread it returns at once.
  const auto begin = std::chrono::steady_clock::now();
  for (int k = 0; k < steps_; ++k) mj_step(model, data.get());
  const auto end = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(end - begin).count();
}

}  // namespace taskff
