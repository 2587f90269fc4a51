#include "src/plants/arm_structure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "src/plants/mujoco_util.h"

namespace taskff {

namespace {

std::string Name(const char* prefix, int i) { return prefix + std::to_string(i + 1); }

// The id of the element named `name` (a `kind`, what the convention has it for: `role`),
// or a refusal naming what is missing.
int Element(const mjModel& m, mjtObj type, const std::string& name, const std::string& kind,
            const std::string& role, const std::string& file) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) {
    throw std::invalid_argument("model '" + file + "': no " + kind + " named '" + name + "'" +
                                (role.empty() ? "" : " (" + role + ")") +
                                ": an arm's elements are named q<i>, gamma<i>, spring<i> and "
                                "drive<i> (docs/plant.md, Bring your own arm)");
  }
  return id;
}

void Refuse(const std::string& file, const std::string& why) {
  throw std::invalid_argument("model '" + file + "': " + why);
}

// spring<i> must be the fixed tendon q<i> − gamma<i> at rest at q = γ.
void CheckSpring(const mjModel& m, int tendon, int q_joint, int gamma_joint,
                 const std::string& name, const std::string& file) {
  const int adr = m.tendon_adr[tendon], num = m.tendon_num[tendon];
  bool ok = num == 2;
  double coef_q = 0, coef_g = 0;
  for (int w = adr; ok && w < adr + num; ++w) {
    ok = m.wrap_type[w] == mjWRAP_JOINT;
    if (m.wrap_objid[w] == q_joint) coef_q = m.wrap_prm[w];
    if (m.wrap_objid[w] == gamma_joint) coef_g = m.wrap_prm[w];
  }
  if (!ok || coef_q != 1.0 || coef_g != -1.0) {
    Refuse(file, "tendon '" + name +
                     "' must be the fixed tendon of its joint and rotor with "
                     "coefficients 1 and -1 (q - gamma)");
  }
  if (std::abs(m.tendon_lengthspring[tendon]) > 1e-12) {
    Refuse(file, "tendon '" + name + "' has springlength " +
                     std::to_string(m.tendon_lengthspring[tendon]) +
                     ": the spring of an elastic joint is at rest at q = gamma (springlength 0)");
  }
}

// drive<i> must be a motor of gear 1 on gamma<i> (its control is the drive torque).
void CheckDrive(const mjModel& m, int actuator, int gamma_joint, const std::string& name,
                const std::string& file) {
  const bool motor = m.actuator_trntype[actuator] == mjTRN_JOINT &&
                     m.actuator_trnid[2 * actuator] == gamma_joint &&
                     m.actuator_gaintype[actuator] == mjGAIN_FIXED &&
                     m.actuator_gainprm[actuator * mjNGAIN] == 1.0 &&
                     m.actuator_biastype[actuator] == mjBIAS_NONE &&
                     m.actuator_gear[6 * actuator] == 1.0 &&
                     m.actuator_dyntype[actuator] == mjDYN_NONE;
  if (!motor) {
    Refuse(file, "actuator '" + name + "' must be a motor of gear 1 on joint '" +
                     mj_id2name(&m, mjOBJ_JOINT, gamma_joint) + "'");
  }
}

// Whether gravity moves the links: their gravity torques at a few configurations.
bool GravityActs(const mjModel& m, const ArmStructure& arm) {
  const double g =
      std::sqrt(m.opt.gravity[0] * m.opt.gravity[0] + m.opt.gravity[1] * m.opt.gravity[1] +
                m.opt.gravity[2] * m.opt.gravity[2]);
  if (g == 0) return false;
  double mass = 0;
  for (int b = 0; b < m.nbody; ++b) mass += m.body_mass[b];
  MjDataPtr d(mj_makeData(&m));
  for (const double angle : {0.0, 0.7, 1.9}) {
    mj_resetData(&m, d.get());
    for (int i = 0; i < arm.links; ++i) d->qpos[arm.qadr[i]] = d->qpos[arm.gadr[i]] = angle;
    mj_forward(&m, d.get());
    for (int i = 0; i < arm.links; ++i)
      if (std::abs(d->qfrc_bias[arm.qdof[i]]) > 1e-9 * g * std::max(mass, 1.0)) return true;
  }
  return false;
}

}  // namespace

ArmStructure ArmStructure::Find(const mjModel& m, const std::string& file) {
  ArmStructure arm;
  while (arm.links < kMaxArmLinks && mj_name2id(&m, mjOBJ_JOINT, Name("q", arm.links).c_str()) >= 0)
    ++arm.links;
  if (arm.links == 0) Element(m, mjOBJ_JOINT, "q1", "joint", "the first link's", file);  // refused
  if (mj_name2id(&m, mjOBJ_JOINT, Name("q", arm.links).c_str()) >= 0)
    Refuse(file, "more than " + std::to_string(kMaxArmLinks) + " links");
  for (int i = 0; i < arm.links; ++i) {
    const std::string link = std::to_string(i + 1);
    const int q = Element(m, mjOBJ_JOINT, Name("q", i), "joint", "", file);
    const int g = Element(m, mjOBJ_JOINT, Name("gamma", i), "joint", "the rotor of q" + link, file);
    for (const int j : {q, g}) {
      if (m.jnt_type[j] != mjJNT_HINGE)
        Refuse(file, std::string("joint '") + mj_id2name(&m, mjOBJ_JOINT, j) + "' must be a hinge");
    }
    arm.qadr.push_back(m.jnt_qposadr[q]);
    arm.gadr.push_back(m.jnt_qposadr[g]);
    arm.qdof.push_back(m.jnt_dofadr[q]);
    arm.gdof.push_back(m.jnt_dofadr[g]);
    arm.link_body.push_back(m.jnt_bodyid[q]);
    const std::string spring = Name("spring", i), drive = Name("drive", i);
    arm.tendon.push_back(
        Element(m, mjOBJ_TENDON, spring, "tendon", "the spring of q" + link, file));
    CheckSpring(m, arm.tendon.back(), q, g, spring, file);
    arm.actuator.push_back(
        Element(m, mjOBJ_ACTUATOR, drive, "actuator", "the drive of gamma" + link, file));
    CheckDrive(m, arm.actuator.back(), g, drive, file);
  }
  if (m.nq != 2 * arm.links || m.nv != 2 * arm.links || m.nu != arm.links) {
    Refuse(file, "an arm of " + std::to_string(arm.links) + " links has " +
                     std::to_string(2 * arm.links) + " hinge joints and " +
                     std::to_string(arm.links) +
                     " actuators; this model has nq = " + std::to_string(m.nq) +
                     ", nv = " + std::to_string(m.nv) + ", nu = " + std::to_string(m.nu) +
                     " (an element not named by the convention?)");
  }
  arm.payload_body = mj_name2id(&m, mjOBJ_BODY, "payload");
  arm.gravity = GravityActs(m, arm);
  return arm;
}

ArmParameters ArmParameters::Of(const mjModel& m, const ArmStructure& arm) {
  ArmParameters p;
  p.links = arm.links;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < arm.links; ++i) {
    p.stiffness.push_back(m.tendon_stiffness[arm.tendon[i]]);
    p.rotor_inertia.push_back(m.dof_armature[arm.gdof[i]]);
    p.drive_damping.push_back(m.dof_damping[arm.gdof[i]]);
    p.link_damping.push_back(m.dof_damping[arm.qdof[i]]);
    p.link_friction.push_back(m.dof_frictionloss[arm.qdof[i]]);
    p.rotor_friction.push_back(m.dof_frictionloss[arm.gdof[i]]);
    p.link_mass.push_back(m.body_mass[arm.link_body[i]]);
    const int a = arm.actuator[i];
    // The drive's torque: its control range and its force range, where limited (gear 1).
    const bool ctrl = m.actuator_ctrllimited[a] != 0, force = m.actuator_forcelimited[a] != 0;
    p.drive_min.push_back(std::max(ctrl ? m.actuator_ctrlrange[2 * a] : -kInf,
                                   force ? m.actuator_forcerange[2 * a] : -kInf));
    p.drive_max.push_back(std::min(ctrl ? m.actuator_ctrlrange[2 * a + 1] : kInf,
                                   force ? m.actuator_forcerange[2 * a + 1] : kInf));
  }
  p.payload = arm.payload_body >= 0 ? m.body_mass[arm.payload_body] : 0.0;
  p.gravity = Eigen::Vector3d(m.opt.gravity[0], m.opt.gravity[1], m.opt.gravity[2]);
  p.gravity_in_plane = arm.gravity;
  return p;
}

Json ArmParameters::ToJson() const {
  return Json{{"links", links},
              {"stiffness", stiffness},
              {"rotor_inertia", rotor_inertia},
              {"drive_damping", drive_damping},
              {"link_damping", link_damping},
              {"link_friction", link_friction},
              {"rotor_friction", rotor_friction},
              {"link_mass", link_mass},
              {"drive_min", NumbersToJson(drive_min)},
              {"drive_max", NumbersToJson(drive_max)},
              {"payload", payload},
              {"gravity", {gravity[0], gravity[1], gravity[2]}},
              {"gravity_in_plane", gravity_in_plane}};
}

}  // namespace taskff
