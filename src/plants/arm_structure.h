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
// and, optionally, a body `payload` (the tip's point mass). Passive joints (SPEC §11), each
// optional per link:
//   - a hinge joint  flex<i>   inside link i (on a body below link i's and above link i+1's,
//                              its axis parallel to q<i>'s): the link bends there against the
//                              joint's own spring (`stiffness`, springref 0) and `damping`;
//   - a hinge joint  gear<i>   a gear between rotor and link (on the parent of q<i>, like
//                              gamma<i>): its inertia is its `armature`; then spring<i> is
//                              q<i> − gear<i> (the arm-side spring) and a fixed tendon
//                              gearspring<i> = gear<i> − gamma<i> the motor-side spring.
// N is the number of joints q1, q2, … the model has; it may hold nothing else that moves
// (2N hinge joints and the passive ones, N actuators). A model that does not follow the
// convention is refused, naming what is missing or wrong.
//
// Every physical value comes from the model file, as arm_parameters.h's table lists them
// (a scene may override those it marks settable); what the file holds that the plant does
// not model is refused (RefuseUnmodelled): a spring on a joint's own angle, damping on a
// spring, joint limits, a mass on a body that is not a link, a rotor's body beyond a token
// mass, fluid forces, contacts, equality constraints, a value that is not finite.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "src/plants/arm_options.h"

namespace taskff {

struct ArmStructure {
  int links = 0;                      // N
  std::vector<int> qjoint, gjoint;    // the joints q_i and γ_i
  std::vector<int> qadr, gadr;        // their qpos addresses
  std::vector<int> qdof, gdof;        // their dof addresses
  std::vector<int> rotor_body;        // the body γ_i moves (rotor i)
  std::vector<int> link_body;         // the body q_i moves (link i)
  std::vector<int> actuator, tendon;  // drive<i>, spring<i>
  // Passive joints per link (−1: none): flex<i> and the body it moves; gear<i>, its body and
  // the tendon gearspring<i>.
  std::vector<int> fjoint, fadr, fdof, flex_body;
  std::vector<int> gearjoint, gearadr, geardof, gear_body, gear_tendon;
  int payload_body = -1;  // the body "payload", or −1
  /// Gravity acts in the plane of motion (a vertical arm): found by the gravity torques
  /// of the model at a few configurations, not by the gravity vector alone (gravity along
  /// the hinge axes moves nothing: a horizontal arm).
  bool gravity = false;

  /// The arm of m, named `file` in messages. Throws std::invalid_argument naming the file
  /// and the first element missing or wrong.
  static ArmStructure Find(const mjModel& m, const std::string& file);

  /// Links with a flex joint, with a gear (counts).
  int flexes() const;
  int gears() const;
  bool passive() const { return flexes() + gears() > 0; }

  /// Refuses (std::invalid_argument naming the file, the element, the attribute and its
  /// value) what m holds that the plant does not model (the header), and a physical value
  /// out of its range (CheckModelValues).
  void RefuseUnmodelled(const mjModel& m, const std::string& file) const;

  /// The most mass (kg) and inertia (kg m²) of a rotor's body: a token, as MuJoCo needs of
  /// a moving body; the rotor's inertia is its joint's armature (Spong's assumption).
  static constexpr double kTokenMass = 1e-6;
};

}  // namespace taskff
