// ∂Y/∂U of the arm by its tangent equations (Differences::kTangent): the run at U once more,
// and along it the sensitivities S = ∂x/∂U of the state x = (q, q̇) (all joints hinges),
//   Ṡ_q = S_v,   Ṡ_v = A_q S_q + A_v S_v + b Σ_τ(t),
// A_q = ∂q̈/∂q and A_v = ∂q̈/∂q̇ of the closed loop at the torque's history (the servo's PD
// law where it acts at once, its friction and stiffening forces, MuJoCo's dynamics),
// b = ∂q̈/∂τ_i of a torque added to drive i's applied torque before its limit, and Σ_τ(t) the
// applied torque's sensitivity: without a delay W(t) = ∂u(t)/∂U, the B-spline basis at t
// (column c·N + i: B_c(t) on drive i; the PD law is in A); with a delay δ ≥ h the commands'
// sensitivities Σ_c,k = −K* S_γ,k − B* S_γ̇,k + W(t_k) at the steps, interpolated at t − δ as
// the servo interpolates the commands (arm_servo.cc). A and b by forward differences of
// mj_forward at every step's state (the velocity and torque columns skip the position stage,
// the torque columns the velocity stage); S by the classical Runge–Kutta step of the run, with
// A and b at the step's ends and their mean at its middle, Σ_τ at the stage times (on the
// step's polynomial pieces, as the servo reads them). Y is linear in q (a sample is
// [q + flex − ν; q − γ − δ_ν; …]), so ∂Y/∂U = C S_q at the samples.
// A solution of the linearized equations, not differences of runs: it differs from the
// difference Jacobian by the linearization's error (tests/arm_plant_test.cc measures it).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/plants/arm_plant.h"
#include "src/plants/arm_servo.h"

namespace taskff {

namespace {

constexpr double kStateStep = 1e-6;   // rad, rad/s: the differences of A
constexpr double kTorqueStep = 1e-6;  // N m: the differences of b

}  // namespace

bool ArmPlant::HasTangent() const {
  const mjModel* m = Model();
  if (m->na > 0 || m->nq != m->nv) return false;
  // A delay shorter than a step blends in the command made now: not solved here.
  if (delayed() && params_.at(ArmValue::kDelay) < timestep_) return false;
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_type[j] != mjJNT_HINGE) return false;
  return true;
}

// The tangent pass over one run: the nominal run on the plant's data, the linearizations on
// data of its own.
class ArmPlant::Tangent {
 public:
  // The closed loop's linearization at one step's state.
  struct StepLinearization {
    Eigen::MatrixXd aq, av, b;  // nv × nv, nv × nv, nv × N
  };

  Tangent(ArmPlant* arm, Servo* servo, const double* deflection)
      : arm_(*arm),
        m_(arm->Model()),
        servo_(*servo),
        nv_(m_->nv),
        n_(arm->links()),
        weights_(arm->nu()),
        h_(arm->timestep_),
        lin_(mj_makeData(m_)),
        unit_(static_cast<std::size_t>(weights_), 0.0),
        bc_(static_cast<std::size_t>(arm->basis_.weights_per_channel())),
        out_(static_cast<std::size_t>(n_)),
        now_{Eigen::MatrixXd(nv_, nv_), Eigen::MatrixXd(nv_, nv_), Eigen::MatrixXd(nv_, n_)},
        next_(now_),
        mid_(now_),
        sq_(Eigen::MatrixXd::Zero(nv_, weights_)),
        sv_(sq_),
        force_(Eigen::MatrixXd::Zero(n_, weights_)),
        deflection_(deflection) {
    OutputMap(deflection);
    if (arm_.delayed()) commands_.reserve(static_cast<std::size_t>(arm_.steps_ + 1));
  }

  // Runs the task from its start (ArmPlant::Integrate), filling ∂Y/∂U at its samples.
  void Run(Eigen::MatrixXd* jacobian);

 private:
  void OutputMap(const double* deflection);
  Eigen::Map<const Eigen::VectorXd> Acceleration(int skip);
  void Linearize(int k, StepLinearization* out);
  void Spline(double t, double t_mid);
  void Forcing(int k, double t, double t_mid);
  void Derivative(const Eigen::MatrixXd& sq, const Eigen::MatrixXd& sv, const StepLinearization& a,
                  int k, double t, double t_mid);
  void Propagate(int k);
  void Sensitivity(int k);
  void AtStep(int k, Eigen::MatrixXd* jacobian);

  ArmPlant& arm_;
  const mjModel* m_;
  Servo& servo_;
  const int nv_, n_, weights_;
  const double h_;
  MjDataPtr lin_;
  Eigen::MatrixXd c_;  // ∂(a sample)/∂q
  Eigen::VectorXd a0_;
  std::vector<double> unit_, bc_, out_;
  StepLinearization now_, next_, mid_;
  Eigen::MatrixXd sq_, sv_, tq_, tv_, accq_, accv_, dq_, dv_, force_;
  std::vector<Eigen::MatrixXd> commands_;  // Σ_c,k, N × NU (with a delay)
  const double* deflection_;
  std::size_t sample_ = 0;  // the next of Y's samples
};

// C = ∂(a sample)/∂q: Sample is linear in q, so unit differences are exact.
void ArmPlant::Tangent::OutputMap(const double* deflection) {
  const int per = arm_.ny() / arm_.options_.samples;
  c_.resize(per, nv_);
  Eigen::VectorXd y0(per), y1(per);
  mjData* d = arm_.data_.get();
  arm_.Sample(servo_, deflection, y0.data());
  for (int k = 0; k < nv_; ++k) {
    const double saved = d->qpos[k];
    d->qpos[k] = saved + 1.0;
    arm_.Sample(servo_, deflection, y1.data());
    d->qpos[k] = saved;
    c_.col(k) = y1 - y0;
  }
}

Eigen::Map<const Eigen::VectorXd> ArmPlant::Tangent::Acceleration(int skip) {
  mj_forwardSkip(m_, lin_.get(), skip, 1);
  return Eigen::Map<const Eigen::VectorXd>(lin_->qacc, nv_);
}

// A and b at the state of step k (the plant's data), the commands' history as it stands.
void ArmPlant::Tangent::Linearize(int k, StepLinearization* out) {
  const mjData* d = arm_.data_.get();
  std::copy(d->qpos, d->qpos + nv_, lin_->qpos);
  std::copy(d->qvel, d->qvel + nv_, lin_->qvel);
  lin_->time = k * h_;
  servo_.t_mid = (k + 0.5) * h_;
  a0_ = Acceleration(mjSTAGE_NONE);
  for (int i = 0; i < n_; ++i) {  // the position and velocity stages stay the state's
    servo_.extra[i] = kTorqueStep;
    out->b.col(i) = (Acceleration(mjSTAGE_VEL) - a0_) / kTorqueStep;
    servo_.extra[i] = 0;
  }
  for (int j = 0; j < nv_; ++j) {
    const double v = lin_->qvel[j];
    lin_->qvel[j] = v + kStateStep;
    out->av.col(j) = (Acceleration(mjSTAGE_POS) - a0_) / kStateStep;
    lin_->qvel[j] = v;
  }
  for (int j = 0; j < nv_; ++j) {
    const double q = lin_->qpos[j];
    lin_->qpos[j] = q + kStateStep;
    out->aq.col(j) = (Acceleration(mjSTAGE_NONE) - a0_) / kStateStep;
    lin_->qpos[j] = q;
  }
}

// B_c(t) of every coefficient c, on the pieces of t_mid.
void ArmPlant::Tangent::Spline(double t, double t_mid) {
  const int span = arm_.basis_.Span(t_mid);
  for (std::size_t c = 0; c < bc_.size(); ++c) {
    unit_[c * n_] = 1.0;
    arm_.basis_.Evaluate(t, span, unit_.data(), out_.data());
    unit_[c * n_] = 0.0;
    bc_[c] = out_[0];
  }
}

// Σ_τ at time t of step k's stages into force_.
void ArmPlant::Tangent::Forcing(int k, double t, double t_mid) {
  if (!arm_.delayed()) {
    Spline(t, t_mid);
    for (int j = 0; j < weights_; ++j) force_(j % n_, j) = bc_[j / n_];
    return;
  }
  const double x = std::max(0.0, (t - arm_.params_.at(ArmValue::kDelay)) / h_);
  const std::size_t last = static_cast<std::size_t>(k);
  const std::size_t j = std::min(static_cast<std::size_t>(x), last);
  const std::size_t next = std::min(j + 1, last);
  const double w = std::min(1.0, x - static_cast<double>(j));
  force_ = (1 - w) * commands_[j] + w * commands_[next];
}

void ArmPlant::Tangent::Derivative(const Eigen::MatrixXd& sq, const Eigen::MatrixXd& sv,
                                   const StepLinearization& a, int k, double t, double t_mid) {
  Forcing(k, t, t_mid);
  dq_ = sv;
  dv_.noalias() = a.aq * sq;
  dv_.noalias() += a.av * sv;
  dv_.noalias() += a.b * force_;
}

// S over step k: the classical Runge–Kutta step with now_ at its start, next_ at its end.
void ArmPlant::Tangent::Propagate(int k) {
  mid_.aq = 0.5 * (now_.aq + next_.aq);
  mid_.av = 0.5 * (now_.av + next_.av);
  mid_.b = 0.5 * (now_.b + next_.b);
  const double t = k * h_, t_mid = t + 0.5 * h_;
  Derivative(sq_, sv_, now_, k, t, t_mid);
  accq_ = dq_;
  accv_ = dv_;
  for (const double c : {0.5, 0.5, 1.0}) {
    tq_ = sq_ + c * h_ * dq_;
    tv_ = sv_ + c * h_ * dv_;
    Derivative(tq_, tv_, c < 1 ? mid_ : next_, k, t + c * h_, t_mid);
    const double weight = c < 1 ? 2.0 : 1.0;
    accq_ += weight * dq_;
    accv_ += weight * dv_;
  }
  sq_ += (h_ / 6) * accq_;
  sv_ += (h_ / 6) * accv_;
}

// Σ_c,k of the command made at step k (with a delay): its PD law on the rotors' S, W(t_k).
void ArmPlant::Tangent::Sensitivity(int k) {
  if (!arm_.delayed()) return;
  Spline(k * h_, (k + 0.5) * h_);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n_, weights_);
  for (int j = 0; j < weights_; ++j) c(j % n_, j) = bc_[j / n_];
  for (int i = 0; i < n_; ++i) {
    const int g = arm_.arm_.gadr[i], gv = arm_.arm_.gdof[i];
    c.row(i) -= arm_.kp_[i] * sq_.row(g) + arm_.kd_[i] * sv_.row(gv);
  }
  commands_.push_back(std::move(c));
}

// At step k's state, its command made: the linearization there, S over the step before,
// Σ_c,k from S at k, and ∂Y/∂U's rows of a sample taken there.
void ArmPlant::Tangent::AtStep(int k, Eigen::MatrixXd* jacobian) {
  Linearize(k, k == 0 ? &now_ : &next_);
  if (k > 0) {
    Propagate(k - 1);
    std::swap(now_, next_);
  }
  Sensitivity(k);
  const int per = arm_.ny() / arm_.options_.samples;
  for (; sample_ < arm_.sample_steps_.size() && arm_.sample_steps_[sample_] == k; ++sample_)
    jacobian->middleRows(static_cast<Eigen::Index>(sample_) * per, per).noalias() = c_ * sq_;
}

void ArmPlant::Tangent::Run(Eigen::MatrixXd* jacobian) {
  TaskResult at_u;
  at_u.y.resize(arm_.ny());
  at_u.status = TaskStatus::kOk;
  arm_.Integrate(&servo_, 0, deflection_, nullptr, &at_u, &arm_.span_states_.states,
                 [&](int k) { AtStep(k, jacobian); });
  if (!at_u.ok())
    throw std::runtime_error(arm_.name() +
                             ": tangent Jacobian: the task at U diverged: " + at_u.message);
  if (sample_ != arm_.sample_steps_.size())
    throw std::logic_error("arm: not every sample was taken");
  if (!jacobian->allFinite())  // a linearization's difference that MuJoCo did not flag
    throw std::runtime_error(arm_.name() + ": tangent Jacobian: not finite");
}

double ArmPlant::TangentJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                                 const Eigen::Ref<const Eigen::VectorXd>& u,
                                 Eigen::MatrixXd* jacobian) {
  Servo servo;
  double deflection[kMaxArmLinks] = {};
  Prepare(p, u.data(), &servo, deflection);
  ActiveServoScope<Servo> scope(&servo);
  span_states_.valid = false;  // data_ runs again; the knots' states are saved again
  Tangent(this, &servo, deflection).Run(jacobian);
  span_states_.p = p;
  span_states_.u = u;
  span_states_.commanded = std::move(servo.commanded);
  span_states_.valid = true;
  // Its cost in runs: the run once more, and 1 + N + 2·nv evaluations of the dynamics a step
  // where a run makes four.
  const int nv = Model()->nv;
  return 1.0 + static_cast<double>(steps_ + 1) * (1 + links() + 2 * nv) / (4.0 * steps_);
}

}  // namespace taskff
