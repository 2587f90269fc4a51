#include "src/plants/arm_plant.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace taskff {

namespace {

constexpr double kDeg = M_PI / 180.0;

constexpr EnumName<mjtIntegrator> kIntegratorNames[] = {
    {mjINT_RK4, "RK4"}, {mjINT_EULER, "Euler"}, {mjINT_IMPLICIT, "implicit"}};

mjtIntegrator ParseIntegrator(const std::string& name) {
  if (const auto i = ValueOf(name, kIntegratorNames)) return *i;
  throw std::invalid_argument("integrator must be " + NamesOf(kIntegratorNames) + ", got '" + name +
                              "'");
}

// The fixed step: the largest h ≤ max_timestep such that the knot spacing T/n and the
// sample spacing (Tf − T)/(L − 1) are both whole numbers of steps.
struct TimeGrid {
  double h = 0;
  int steps = 0;
  std::vector<int> sample_steps;
};

TimeGrid MakeTimeGrid(const ArmOptions& o) {
  const double knot = o.KnotSpacing(), sample = o.SampleSpacing();
  double base = 0;
  for (int m = 1; m <= 100000 && base == 0; ++m) {
    const double ratio = sample * m / knot;
    if (std::abs(ratio - std::round(ratio)) < 1e-9 * std::max(1.0, ratio)) base = knot / m;
  }
  if (base == 0) {
    std::ostringstream os;
    os << "no time step lands on both the knot spacing " << knot << " and the sample spacing "
       << sample;
    throw std::invalid_argument(os.str());
  }
  TimeGrid grid;
  const int substeps = static_cast<int>(std::ceil(base / o.max_timestep - 1e-9));
  grid.h = base / std::max(1, substeps);
  const double tf = o.motion_time + o.observe_time;
  grid.steps = static_cast<int>(std::lround(tf / grid.h));
  for (int i = 0; i < o.samples; ++i) {
    grid.sample_steps.push_back(
        static_cast<int>(std::lround((o.motion_time + i * sample) / grid.h)));
  }
  return grid;
}

}  // namespace

std::unique_ptr<Plant> ArmPlant::FromOptions(OptionReader* reader, const Json& /*object*/) {
  const ArmOptions options = ReadArmOptions(reader);
  try {
    return std::make_unique<ArmPlant>(options);
  } catch (const std::exception& e) {  // the options are valid: the model file is not
    reader->Fail("model_path", options.model_path, e.what());
  }
}

// The servo of one Run(): the control callback reads it through a thread-local
// pointer, so each thread's plant has its own.
struct ArmPlant::Servo {
  const ArmPlant* plant = nullptr;
  const double* weights = nullptr;  // U, NU
  double lambda[2] = {0, 0};
  double nu[2] = {0, 0};
  double t_mid = 0;  // midpoint of the current step: selects the polynomial pieces

  // τ, u and q_d at time t for the state of d.
  void Compute(const mjData* d, double t, double* tau, double* u, double* qd) const {
    const ArmOptions& o = plant->options_;
    double s = 1.0;
    double s_dot = 0.0;
    if (t_mid < o.motion_time) {
      const double x = t / o.motion_time;
      s = x * x * (3.0 - 2.0 * x);
      s_dot = 6.0 * x * (1.0 - x) / o.motion_time;
    }
    plant->basis_.Evaluate(t, plant->basis_.Span(t_mid), weights, u);
    for (int i = 0; i < 2; ++i) {
      qd[i] = lambda[i] + (nu[i] - lambda[i]) * s;
      const double qd_dot = (nu[i] - lambda[i]) * s_dot;
      const double gamma = d->qpos[plant->gadr_[i]];
      const double gamma_dot = d->qvel[plant->gdof_[i]];
      tau[i] = o.kp[i] * (qd[i] - gamma) + o.kd[i] * (qd_dot - gamma_dot) + u[i];
    }
  }

  static thread_local const Servo* active;

  static void Callback(const mjModel* /*m*/, mjData* d) {
    if (active == nullptr) return;
    double tau[2], u[2], qd[2];
    active->Compute(d, d->time, tau, u, qd);
    d->ctrl[active->plant->actuator_[0]] = tau[0];
    d->ctrl[active->plant->actuator_[1]] = tau[1];
  }
};

thread_local const ArmPlant::Servo* ArmPlant::Servo::active = nullptr;

namespace {
// Makes a servo the active one for this thread for a scope.
template <typename S>
class ActiveServoScope {
 public:
  explicit ActiveServoScope(const S* servo) { S::active = servo; }
  ~ActiveServoScope() { S::active = nullptr; }
  ActiveServoScope(const ActiveServoScope&) = delete;
  ActiveServoScope& operator=(const ActiveServoScope&) = delete;
};
}  // namespace

namespace {

const ArmOptions& Validated(const ArmOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("arm options: " + why);
  return options;
}

TaskBox MakeArmTaskBox(const ArmOptions& options) {
  const bool payload = options.payload_is_task_parameter;
  Eigen::VectorXd lower(payload ? 4 : 3);
  Eigen::VectorXd upper(lower.size());
  std::vector<std::string> names = {"p1 (elbow start)", "p2 (elbow goal)",
                                    "p3 (shoulder increment)"};
  lower.head<3>() << M_PI / 4, M_PI / 4, -M_PI / 2;
  upper.head<3>() << 3 * M_PI / 4, 3 * M_PI / 4, M_PI / 2;
  if (payload) {
    lower[3] = 0.0;
    upper[3] = options.payload_max;
    names.push_back("p4 (payload)");
  }
  return TaskBox(lower, upper, names);
}

}  // namespace

ArmPlant::ArmPlant(const ArmOptions& options)
    : options_(Validated(options)),
      basis_(options_.spline_degree, options_.spline_intervals, options_.motion_time, 2),
      box_(MakeArmTaskBox(options_)) {
  MjModelPtr model = LoadMujocoModel(options_.model_path);
  BindModel(model.get());
  ApplyParameters(model.get());
  model_ = std::shared_ptr<const mjModel>(model.release(), MjModelDeleter());
  if (options_.payload_is_task_parameter) payload_model_ = CopyMujocoModel(*model_);
  data_.reset(mj_makeData(Model()));
  if (!data_) throw std::runtime_error("mj_makeData failed for '" + options_.model_path + "'");
}

ArmPlant::ArmPlant(const ArmPlant& other)
    : Plant(other),
      options_(other.options_),
      basis_(other.basis_),
      box_(other.box_),
      model_(other.model_),
      payload_model_(other.payload_model_ ? CopyMujocoModel(*other.payload_model_) : nullptr),
      data_(mj_makeData(Model())),
      timestep_(other.timestep_),
      steps_(other.steps_),
      sample_steps_(other.sample_steps_),
      payload_body_(other.payload_body_) {
  std::copy(other.qadr_, other.qadr_ + 2, qadr_);
  std::copy(other.gadr_, other.gadr_ + 2, gadr_);
  std::copy(other.qdof_, other.qdof_ + 2, qdof_);
  std::copy(other.gdof_, other.gdof_ + 2, gdof_);
  std::copy(other.actuator_, other.actuator_ + 2, actuator_);
  std::copy(other.tendon_, other.tendon_ + 2, tendon_);
}

std::unique_ptr<Plant> ArmPlant::Clone() const { return std::make_unique<ArmPlant>(*this); }

void ArmPlant::BindModel(const mjModel* m) {
  const std::string file = "model '" + options_.model_path + "': ";
  auto id = [&](mjtObj type, const char* name, const char* kind) {
    const int i = mj_name2id(m, type, name);
    if (i < 0) throw std::runtime_error(file + "no " + kind + " named '" + name + "'");
    return i;
  };
  const char* qnames[2] = {"q1", "q2"};
  const char* gnames[2] = {"gamma1", "gamma2"};
  const char* anames[2] = {"drive1", "drive2"};
  const char* tnames[2] = {"spring1", "spring2"};
  for (int i = 0; i < 2; ++i) {
    const int qj = id(mjOBJ_JOINT, qnames[i], "joint");
    const int gj = id(mjOBJ_JOINT, gnames[i], "joint");
    for (int j : {qj, gj}) {
      if (m->jnt_type[j] != mjJNT_HINGE) {
        throw std::runtime_error(file + "joint '" + mj_id2name(m, mjOBJ_JOINT, j) +
                                 "' must be a hinge");
      }
    }
    qadr_[i] = m->jnt_qposadr[qj];
    qdof_[i] = m->jnt_dofadr[qj];
    gadr_[i] = m->jnt_qposadr[gj];
    gdof_[i] = m->jnt_dofadr[gj];
    actuator_[i] = id(mjOBJ_ACTUATOR, anames[i], "actuator");
    if (m->actuator_trntype[actuator_[i]] != mjTRN_JOINT ||
        m->actuator_trnid[2 * actuator_[i]] != gj) {
      throw std::runtime_error(file + "actuator '" + anames[i] + "' must drive joint '" +
                               gnames[i] + "'");
    }
    tendon_[i] = id(mjOBJ_TENDON, tnames[i], "tendon");
  }
  payload_body_ = id(mjOBJ_BODY, "payload", "body");
  if (m->nq != 4 || m->nv != 4 || m->nu != 2) {
    std::ostringstream os;
    os << file << "expected 4 joints and 2 actuators, got nq = " << m->nq << ", nu = " << m->nu;
    throw std::runtime_error(os.str());
  }
}

void ArmPlant::ApplyParameters(mjModel* m) {
  for (int i = 0; i < 2; ++i) {
    m->tendon_stiffness[tendon_[i]] = options_.stiffness[i];
    m->tendon_damping[tendon_[i]] = 0.0;
    m->tendon_lengthspring[tendon_[i]] = 0.0;
    m->dof_armature[gdof_[i]] = options_.rotor_inertia[i];
    m->dof_damping[gdof_[i]] = options_.drive_damping[i];
  }
  m->body_mass[payload_body_] = options_.payload;
  const TimeGrid grid = MakeTimeGrid(options_);
  timestep_ = grid.h;
  steps_ = grid.steps;
  sample_steps_ = grid.sample_steps;
  m->opt.timestep = timestep_;
  m->opt.integrator = ParseIntegrator(options_.integrator);
  // Constants that MuJoCo derives at compile time from these fields (the rotor
  // armature among them) must be recomputed, or the overrides act only in part.
  MjDataPtr scratch(mj_makeData(m));
  mj_setConst(m, scratch.get());
  InstallMujocoHandlers();
  mjcb_control = &Servo::Callback;
}

Eigen::VectorXd ArmPlant::TestMotion() const {
  Eigen::VectorXd p(np());
  p.head<3>() << 60 * kDeg, 105 * kDeg, 70 * kDeg;
  if (np() == 4) p[3] = options_.payload;
  return p;
}

void ArmPlant::SetInitialState(double q1, double q2) {
  mj_resetData(Model(), data_.get());
  data_->qpos[qadr_[0]] = q1;
  data_->qpos[qadr_[1]] = q2;
  data_->qpos[gadr_[0]] = q1;
  data_->qpos[gadr_[1]] = q2;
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
  if (payload_model_) {  // the payload of this run: a task parameter
    if (!(p[3] >= 0)) throw std::invalid_argument("arm: payload must be ≥ 0");
    payload_model_->body_mass[payload_body_] = p[3];
  }
  Servo servo;
  servo.plant = this;
  servo.weights = u.data();
  servo.lambda[0] = 0.0;
  servo.lambda[1] = p[0];
  servo.nu[0] = p[2];
  servo.nu[1] = p[1];
  SetInitialState(servo.lambda[0], servo.lambda[1]);
  ActiveServoScope<Servo> scope(&servo);

  double tau[2], uff[2], qd[2];
  auto append_row = [&](double t) {
    servo.Compute(data_.get(), t, tau, uff, qd);
    const double row[] = {t,
                          data_->qpos[qadr_[0]],
                          data_->qpos[qadr_[1]],
                          data_->qpos[gadr_[0]],
                          data_->qpos[gadr_[1]],
                          qd[0],
                          qd[1],
                          uff[0],
                          uff[1],
                          tau[0],
                          tau[1]};
    record->values.insert(record->values.end(), std::begin(row), std::end(row));
  };
  if (record != nullptr) {
    record->columns = {"t",   "q1", "q2", "gamma1", "gamma2", "qd1",
                       "qd2", "u1", "u2", "tau1",   "tau2"};
    record->values.clear();
    record->values.reserve(static_cast<std::size_t>(steps_ + 1) * record->columns.size());
    servo.t_mid = 0.5 * timestep_;
    append_row(0.0);
  }
  TakeMujocoWarning();  // forget warnings of earlier runs on this thread
  std::size_t next_sample = 0;
  for (int k = 0; k < steps_; ++k) {
    data_->time = k * timestep_;
    servo.t_mid = (k + 0.5) * timestep_;
    mj_step(Model(), data_.get());
    const std::string diverged = CheckDiverged();
    if (!diverged.empty()) {
      std::ostringstream os;
      os << diverged << " in the step from t = " << k * timestep_;
      result->status = TaskStatus::kDiverged;
      result->message = os.str();
      return;
    }
    while (next_sample < sample_steps_.size() && sample_steps_[next_sample] == k + 1) {
      double* y = result->y.data() + 4 * next_sample;
      y[0] = data_->qpos[qadr_[0]] - servo.nu[0];
      y[1] = data_->qpos[qadr_[1]] - servo.nu[1];
      y[2] = data_->qpos[qadr_[0]] - data_->qpos[gadr_[0]];
      y[3] = data_->qpos[qadr_[1]] - data_->qpos[gadr_[1]];
      ++next_sample;
    }
    if (record != nullptr) append_row((k + 1) * timestep_);
  }
  if (next_sample != sample_steps_.size()) {
    throw std::logic_error("arm: not every output sample was taken");
  }
}

double ArmPlant::TimeBareStepping() const {
  const mjModel* model = Model();
  MjDataPtr data(mj_makeData(model));
  mj_resetData(model, data.get());
  const Eigen::VectorXd p = TestMotion();
  data->qpos[qadr_[1]] = data->qpos[gadr_[1]] = p[0];
  data->ctrl[actuator_[0]] = data->ctrl[actuator_[1]] = 5.0;
  // taskff's control callback stays installed (it is global, and other threads may be
  // simulating); with no servo active on this thread it returns at once.
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps_; ++k) mj_step(model, data.get());
  const auto end = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(end - start).count();
}

std::vector<double> ArmPlant::ModalPeriods(double elbow) const {
  const mjModel* m = Model();
  MjDataPtr d(mj_makeData(m));
  const int nv = m->nv;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m->nq);
  q0[qadr_[1]] = elbow;
  q0[gadr_[1]] = elbow;
  // Generalized force at rest for configuration q: springs (passive) and the servo
  // holding the drives at their reference (ctrl = K* (γ0 − γ)).
  auto force = [&](const Eigen::VectorXd& q) {
    mj_resetData(m, d.get());
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = q[i];
    for (int i = 0; i < 2; ++i) {
      d->ctrl[actuator_[i]] = options_.kp[i] * (q0[gadr_[i]] - q[gadr_[i]]);
    }
    mj_forward(m, d.get());
    Eigen::VectorXd f(nv);
    for (int i = 0; i < nv; ++i) f[i] = d->qfrc_passive[i] + d->qfrc_actuator[i];
    return f;
  };
  mj_resetData(m, d.get());
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = q0[i];
  mj_forward(m, d.get());
  Eigen::MatrixXd mass(nv, nv);
  mj_fullM(m, mass.data(), d->qM);  // symmetric, so row/column order does not matter
  Eigen::MatrixXd stiffness(nv, nv);
  const double eps = 1e-6;
  for (int j = 0; j < nv; ++j) {  // hinge joints: qpos and dof indices coincide
    Eigen::VectorXd qp = q0, qm = q0;
    qp[j] += eps;
    qm[j] -= eps;
    stiffness.col(j) = -(force(qp) - force(qm)) / (2 * eps);
  }
  const Eigen::MatrixXd k_sym = 0.5 * (stiffness + stiffness.transpose());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k_sym, mass);
  std::vector<double> periods;
  for (int i = 0; i < nv; ++i) {
    const double w2 = solver.eigenvalues()[i];
    periods.push_back(w2 > 0 ? 2 * M_PI / std::sqrt(w2) : INFINITY);
  }
  std::sort(periods.rbegin(), periods.rend());
  return periods;
}

}  // namespace taskff
