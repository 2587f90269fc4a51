#include "src/plants/arm_servo.h"

#include <algorithm>
#include <cmath>

namespace taskff {

thread_local const ArmPlant::Servo* ArmPlant::Servo::active = nullptr;

void ArmPlant::Servo::Compute(const mjData* d, double t, double* tau, double* u, double* qd) const {
  const ArmOptions& o = plant->options_;
  const int n = plant->links();
  double s = 1.0;
  double s_dot = 0.0;
  const bool moving = t_mid < o.motion_time;
  if (moving) {
    const double x = t / o.motion_time;
    s = x * x * (3.0 - 2.0 * x);
    s_dot = 6.0 * x * (1.0 - x) / o.motion_time;
  }
  plant->basis_.Evaluate(t, plant->basis_.Span(t_mid), weights, u);
  const double* g = nullptr;  // ĝ(q_d(t)), or none
  if (!gravity.empty()) {
    const long j = std::lround(2.0 * t / plant->timestep_);
    g = moving && j < static_cast<long>(gravity.size()) / n ? &gravity[j * n] : gravity_goal;
  }
  for (int i = 0; i < n; ++i) {
    qd[i] = lambda[i] + (nu[i] - lambda[i]) * s;
    const double qd_dot = (nu[i] - lambda[i]) * s_dot;
    const double gamma = d->qpos[plant->arm_.gadr[i]];
    const double gamma_dot = d->qvel[plant->arm_.gdof[i]];
    const double hold = g != nullptr ? g[i] : 0.0;  // ĝ: held by the spring's deflection
    const double gamma_d = qd[i] + hold / plant->nominal_stiffness_[i];
    tau[i] = plant->kp_[i] * (gamma_d - gamma) + plant->kd_[i] * (qd_dot - gamma_dot) + hold + u[i];
  }
}

void ArmPlant::Servo::Applied(const mjData* d, double t, double* tau, double* u, double* qd) const {
  Compute(d, t, tau, u, qd);
  const int n = plant->links();
  if (!commanded.empty()) {  // τ(t − δ), linear between the steps taken
    const double h = plant->timestep_, delay = plant->params_.at(ArmValue::kDelay);
    const std::size_t last = commanded.size() / n - 1;  // the step just reached, at t_k
    const double x = std::max(0.0, (t - delay) / h);
    if (x > static_cast<double>(last)) {  // δ < h: between τ(t_k) and the command now
      const double t_last = static_cast<double>(last) * h;
      const double w = (t - delay - t_last) / (t - t_last);
      for (int i = 0; i < n; ++i) tau[i] = (1 - w) * commanded[last * n + i] + w * tau[i];
    } else {
      const std::size_t j = std::min(static_cast<std::size_t>(x), last);
      const std::size_t next = std::min(j + 1, last);
      const double w = std::min(1.0, x - static_cast<double>(j));
      for (int i = 0; i < n; ++i)
        tau[i] = (1 - w) * commanded[j * n + i] + w * commanded[next * n + i];
    }
  }
  const std::vector<double>& limit = plant->params_[ArmValue::kTorqueLimit];
  for (int i = 0; i < n; ++i) {
    tau[i] += extra[i];
    const double clipped = std::min(std::max(tau[i], -limit[i]), limit[i]);
    if (clipped != tau[i]) saturated = true;
    tau[i] = clipped;
  }
}

void ArmPlant::Servo::Callback(const mjModel* /*m*/, mjData* d) {
  if (active == nullptr) return;
  const ArmPlant& plant = *active->plant;
  double tau[kMaxArmLinks], u[kMaxArmLinks], qd[kMaxArmLinks];
  active->Applied(d, d->time, tau, u, qd);
  for (int i = 0; i < plant.links(); ++i) d->ctrl[plant.arm_.actuator[i]] = tau[i];
  if (!plant.extra_forces_) return;
  const ArmParameters& p = plant.params_;
  const double vs = p.at(ArmValue::kFrictionVelocity);
  const std::vector<double>&k3 = p[ArmValue::kStiffening], &fq = p[ArmValue::kLinkFriction],
        &fg = p[ArmValue::kRotorFriction];
  for (int i = 0; i < plant.links(); ++i) {
    const int q = plant.arm_.qdof[i], g = plant.arm_.gdof[i];
    const double e = d->qpos[plant.arm_.qadr[i]] - d->qpos[plant.arm_.gadr[i]];
    const double stiffening = k3[i] * e * e * e;
    d->qfrc_applied[q] = -fq[i] * std::tanh(d->qvel[q] / vs) - stiffening;
    d->qfrc_applied[g] = -fg[i] * std::tanh(d->qvel[g] / vs) + stiffening;
  }
}

Eigen::VectorXd ArmPlant::GravityTorque(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(links());
  if (!arm_.gravity) return g;
  const mjModel* m = nominal_model_.get();
  MjDataPtr d(mj_makeData(m));
  mj_resetData(m, d.get());
  for (int i = 0; i < links(); ++i) d->qpos[arm_.qadr[i]] = d->qpos[arm_.gadr[i]] = q[i];
  mj_kinematics(m, d.get());
  mj_comPos(m, d.get());
  std::vector<mjtNum> bias(m->nv);
  mj_rne(m, d.get(), 0, bias.data());  // zero velocity: the gravity forces alone
  for (int i = 0; i < links(); ++i) g[i] = bias[arm_.qdof[i]];
  return g;
}

// ĝ(q_d(t)) at every stage time t = j·h/2 of [0, T] and at the goal, on the nominal model.
void ArmPlant::GravityTable(Servo* servo) const {
  const int n = links();
  const mjModel* m = nominal_model_.get();
  mjData* d = gravity_data_.get();
  std::vector<mjtNum> bias(m->nv);
  auto torques = [&](const double* q, double* out) {
    for (int i = 0; i < n; ++i) d->qpos[arm_.qadr[i]] = d->qpos[arm_.gadr[i]] = q[i];
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_rne(m, d, 0, bias.data());
    for (int i = 0; i < n; ++i) out[i] = bias[arm_.qdof[i]];
  };
  mj_resetData(m, d);
  const int points = 2 * motion_steps_ + 1;
  servo->gravity.resize(static_cast<std::size_t>(points) * n);
  double qd[kMaxArmLinks];
  for (int j = 0; j < points; ++j) {
    const double x = std::min(1.0, j * 0.5 * timestep_ / options_.motion_time);
    const double s = x * x * (3.0 - 2.0 * x);
    for (int i = 0; i < n; ++i) qd[i] = servo->lambda[i] + (servo->nu[i] - servo->lambda[i]) * s;
    torques(qd, &servo->gravity[static_cast<std::size_t>(j) * n]);
  }
  torques(servo->nu, servo->gravity_goal);
}

// The servo of task p with the weights u, the arm at its nominal rest at λ (the rotors where
// the nominal springs hold the links against the nominal gravity), and Y's deflection
// from the nominal one at rest at the goal.
void ArmPlant::Prepare(const Eigen::Ref<const Eigen::VectorXd>& p, const double* u, Servo* servo,
                       double* deflection) {
  const int n = links();
  if (payload_model_) {  // the payload of this run: a task parameter
    if (!(p[np() - 1] >= 0)) throw std::invalid_argument("arm: payload must be ≥ 0");
    payload_model_->body_mass[arm_.payload_body] = p[np() - 1];
  }
  servo->plant = this;
  servo->weights = u;
  const Eigen::VectorXd lambda = Start(p), nu = Goal(p);
  for (int i = 0; i < n; ++i) {
    servo->lambda[i] = lambda[i];
    servo->nu[i] = nu[i];
  }
  double gamma0[kMaxArmLinks];
  if (arm_.gravity) GravityTable(servo);
  for (int i = 0; i < n; ++i) {
    const double g0 = arm_.gravity ? servo->gravity[i] : 0.0;
    gamma0[i] = lambda[i] + g0 / nominal_stiffness_[i];
    deflection[i] = arm_.gravity ? -servo->gravity_goal[i] / nominal_stiffness_[i] : 0.0;
  }
  SetInitialState(servo->lambda, gamma0);
}

}  // namespace taskff
