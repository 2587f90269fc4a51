// The arm's servo (arm_plant.h): the per-run context the control callback reads through a
// thread-local pointer. The PD law on the rotor angles about the reference, SPEC §2 [S 10,
// S 12]: τ = K*(q_d − γ) + B*(q̇_d − γ̇) + u(t), q_d = λ(1 − s) + ν s, s = 3x² − 2x³ (x = t/T,
// s ≡ 1 after T), u the B-spline feedforward of U; and what real arms have (SPEC §10): the
// nominal model's ĝ(q_d) held by the spring's deflection, the transport delay δ, the drives'
// saturation, Coulomb friction and the springs' stiffening, which MuJoCo does not apply
// itself. Private to the plants layer (arm_plant.cc and arm_servo.cc).
#pragma once

#include <vector>

#include "src/plants/arm_plant.h"

namespace taskff {

// The servo of one Run(): the control callback reads it through a thread-local
// pointer, so each thread's plant has its own.
struct ArmPlant::Servo {
  const ArmPlant* plant = nullptr;
  const double* weights = nullptr;  // U, NU
  double lambda[kMaxArmLinks] = {};
  double nu[kMaxArmLinks] = {};
  // With gravity: ĝ(q_d) at the stage times j·h/2 of [0, T] (links() per time), and at ν.
  std::vector<double> gravity;
  double gravity_goal[kMaxArmLinks] = {};
  // With a delay: the torques commanded at the steps taken so far (links() per step).
  std::vector<double> commanded;
  double t_mid = 0;  // midpoint of the current step: selects the polynomial pieces
  // Added to the torque applied (after the delay, before the drives' limits): 0 in a run;
  // the tangent Jacobian's perturbation of it (arm_tangent.cc).
  double extra[kMaxArmLinks] = {};
  mutable bool saturated = false;  // a drive's limit clipped the torque during the run

  // The commanded τ, u and q_d at time t for the state of d.
  void Compute(const mjData* d, double t, double* tau, double* u, double* qd) const;

  // The torque applied at time t: commanded (then) δ before, saturated by the drives.
  void Applied(const mjData* d, double t, double* tau, double* u, double* qd) const;

  static thread_local const Servo* active;

  // At every stage: the drives' torques, and the forces MuJoCo does not apply itself:
  // Coulomb friction F tanh(v / v_s) on every joint, the springs' stiffening K3 e³.
  static void Callback(const mjModel* m, mjData* d);
};

// Makes a servo the active one for this thread for a scope (S: ArmPlant::Servo, named
// where the plant's members may name it).
template <typename S>
class ActiveServoScope {
 public:
  explicit ActiveServoScope(const S* servo) { S::active = servo; }
  ~ActiveServoScope() { S::active = nullptr; }
  ActiveServoScope(const ActiveServoScope&) = delete;
  ActiveServoScope& operator=(const ActiveServoScope&) = delete;
};

}  // namespace taskff
