// The elastic-joint arm a MuJoCo model holds (SPEC §10), found by the names of its elements,
// and the physical values the plant runs with. Part of the plants layer (src/plants/).
//
// The convention (docs/plant.md, "Bring your own arm"): for each link i = 1 … N, N in
// [1, kMaxArmLinks],
//   - a hinge joint  q<i>      the link's angle (relative to link i − 1; q1 to the world),
//   - a hinge joint  gamma<i>  its rotor's angle (relative to the same parent as q<i>),
//   - a fixed tendon spring<i> = q<i> − gamma<i> (coefficients 1 and −1, springlength 0):
//                              the joint's elasticity K_i (its stiffness),
//   - a motor        drive<i>  on gamma<i>, gear 1: the drive torque τ_i;
// and, optionally, a body `payload` (the tip's point mass). N is the number of joints
// q1, q2, … the model has; it may hold nothing else that moves (2N hinge joints, N
// actuators). A model that does not follow the convention is refused, naming what is
// missing or wrong.
//
// Every physical value comes from the model file: masses and inertias of the links, K
// (tendon stiffness), the rotor inertias J (the rotor joints' armature), the drive
// damping B (their damping), the links' joint damping and friction loss, gravity. A
// scene may override K, J, B and the payload (ArmOptions); what the plant runs with is
// ArmParameters, which every run's summary lists.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "src/io/json_util.h"
#include "src/plants/arm_options.h"

namespace taskff {

struct ArmStructure {
  int links = 0;                      // N
  std::vector<int> qadr, gadr;        // qpos addresses of q_i and γ_i
  std::vector<int> qdof, gdof;        // their dof addresses
  std::vector<int> link_body;         // the body q_i moves (link i)
  std::vector<int> actuator, tendon;  // drive<i>, spring<i>
  int payload_body = -1;              // the body "payload", or −1
  /// Gravity acts in the plane of motion (a vertical arm): found by the gravity torques
  /// of the model at a few configurations, not by the gravity vector alone (gravity along
  /// the hinge axes moves nothing: a horizontal arm).
  bool gravity = false;

  /// The arm of m, named `file` in messages. Throws std::invalid_argument naming the file
  /// and the first element missing or wrong.
  static ArmStructure Find(const mjModel& m, const std::string& file);
};

/// The physical values of the arm as it runs (SPEC §10), per joint i = 1 … N.
struct ArmParameters {
  int links = 0;
  std::vector<double> stiffness;             // K_i: spring<i>'s stiffness
  std::vector<double> rotor_inertia;         // J_i: gamma<i>'s armature
  std::vector<double> drive_damping;         // B_i: gamma<i>'s damping
  std::vector<double> link_damping;          // q<i>'s damping (viscous friction b)
  std::vector<double> link_friction;         // q<i>'s frictionloss (Coulomb friction)
  std::vector<double> rotor_friction;        // gamma<i>'s frictionloss
  std::vector<double> link_mass;             // the body q<i> moves
  std::vector<double> drive_min, drive_max;  // drive<i>'s ctrlrange ∩ forcerange, ±∞ unlimited
  std::vector<double> stiffening;            // K3: the springs' K e + K3 e³ (the plant's option)
  double payload = 0;                        // the payload body's mass (0 without one)
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  bool gravity_in_plane = false;

  static ArmParameters Of(const mjModel& m, const ArmStructure& arm);
  Json ToJson() const;
};

}  // namespace taskff
