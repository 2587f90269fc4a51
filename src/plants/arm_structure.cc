#include "src/plants/arm_structure.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>

#include "src/io/text.h"
#include "src/plants/arm_parameters.h"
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

[[noreturn]] void Refuse(const std::string& file, const std::string& why) {
  throw std::invalid_argument("model '" + file + "': " + why);
}

// spring<i> must be the fixed tendon q<i> − gamma<i> (or − gear<i>) at rest at q = γ.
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
    Refuse(file, "tendon '" + name + "' must be the fixed tendon of '" +
                     mj_id2name(&m, mjOBJ_JOINT, q_joint) + "' and '" +
                     mj_id2name(&m, mjOBJ_JOINT, gamma_joint) + "' with coefficients 1 and -1");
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

// Whether body b lies below body `above` in the tree (or is it).
bool Below(const mjModel& m, int b, int above) {
  for (; b > 0; b = m.body_parentid[b])
    if (b == above) return true;
  return above == 0;
}

// A hinge's axis in the world frame at the model's reference pose.
Eigen::Vector3d WorldAxis(const mjData* d, int joint) {
  return Eigen::Vector3d(d->xaxis[3 * joint], d->xaxis[3 * joint + 1], d->xaxis[3 * joint + 2]);
}

// The passive joints of link i (flex<i>, gear<i>), checked where they sit.
void FindPassive(const mjModel& m, int i, const std::string& file, ArmStructure* arm) {
  const std::string link = std::to_string(i + 1);
  const int f = mj_name2id(&m, mjOBJ_JOINT, Name("flex", i).c_str());
  const int gear = mj_name2id(&m, mjOBJ_JOINT, Name("gear", i).c_str());
  for (const int j : {f, gear}) {
    if (j >= 0 && m.jnt_type[j] != mjJNT_HINGE)
      Refuse(file, std::string("joint '") + mj_id2name(&m, mjOBJ_JOINT, j) + "' must be a hinge");
  }
  arm->fjoint.push_back(f);
  arm->fadr.push_back(f >= 0 ? m.jnt_qposadr[f] : -1);
  arm->fdof.push_back(f >= 0 ? m.jnt_dofadr[f] : -1);
  arm->flex_body.push_back(f >= 0 ? m.jnt_bodyid[f] : -1);
  if (f >= 0 &&
      (m.jnt_bodyid[f] == arm->link_body[i] || !Below(m, m.jnt_bodyid[f], arm->link_body[i])))
    Refuse(file, "joint 'flex" + link + "' must be inside link " + link +
                     " (on a body below the body of q" + link + ")");
  arm->gearjoint.push_back(gear);
  arm->gearadr.push_back(gear >= 0 ? m.jnt_qposadr[gear] : -1);
  arm->geardof.push_back(gear >= 0 ? m.jnt_dofadr[gear] : -1);
  arm->gear_body.push_back(gear >= 0 ? m.jnt_bodyid[gear] : -1);
  arm->gear_tendon.push_back(-1);
  if (gear < 0) return;
  if (m.body_parentid[m.jnt_bodyid[gear]] != m.body_parentid[arm->link_body[i]])
    Refuse(file, "joint 'gear" + link + "' must be on the same parent as q" + link + " (as gamma" +
                     link + " is)");
  const std::string spring = Name("gearspring", i);
  arm->gear_tendon.back() =
      Element(m, mjOBJ_TENDON, spring, "tendon", "the motor-side spring of gear" + link, file);
  CheckSpring(m, arm->gear_tendon.back(), gear, arm->gjoint[i], spring, file);
}

// Every passive hinge turns about an axis parallel to its link's joint: the arm stays planar.
void CheckPlanar(const mjModel& m, const ArmStructure& arm, const std::string& file) {
  MjDataPtr d(mj_makeData(&m));
  mj_kinematics(&m, d.get());
  for (int i = 0; i < arm.links; ++i) {
    const Eigen::Vector3d axis = WorldAxis(d.get(), arm.qjoint[i]);
    for (const int j : {arm.fjoint[i], arm.gearjoint[i]}) {
      if (j >= 0 && (WorldAxis(d.get(), j) - axis).norm() > 1e-9)
        Refuse(file, std::string("joint '") + mj_id2name(&m, mjOBJ_JOINT, j) +
                         "' must turn about an axis parallel to q" + std::to_string(i + 1) + "'s");
    }
  }
}

}  // namespace

int ArmStructure::flexes() const {
  return static_cast<int>(
      std::count_if(fjoint.begin(), fjoint.end(), [](int j) { return j >= 0; }));
}

int ArmStructure::gears() const {
  return static_cast<int>(
      std::count_if(gearjoint.begin(), gearjoint.end(), [](int j) { return j >= 0; }));
}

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
    arm.qjoint.push_back(q);
    arm.gjoint.push_back(g);
    arm.rotor_body.push_back(m.jnt_bodyid[g]);
    arm.qadr.push_back(m.jnt_qposadr[q]);
    arm.gadr.push_back(m.jnt_qposadr[g]);
    arm.qdof.push_back(m.jnt_dofadr[q]);
    arm.gdof.push_back(m.jnt_dofadr[g]);
    arm.link_body.push_back(m.jnt_bodyid[q]);
    FindPassive(m, i, file, &arm);
    const std::string spring = Name("spring", i), drive = Name("drive", i);
    arm.tendon.push_back(
        Element(m, mjOBJ_TENDON, spring, "tendon", "the spring of q" + link, file));
    CheckSpring(m, arm.tendon.back(), q, arm.gearjoint[i] >= 0 ? arm.gearjoint[i] : g, spring,
                file);
    arm.actuator.push_back(
        Element(m, mjOBJ_ACTUATOR, drive, "actuator", "the drive of gamma" + link, file));
    CheckDrive(m, arm.actuator.back(), g, drive, file);
  }
  const int joints = 2 * arm.links + arm.flexes() + arm.gears();
  if (m.nq != joints || m.nv != joints || m.nu != arm.links) {
    Refuse(file, "an arm of " + std::to_string(arm.links) + " links with " +
                     std::to_string(arm.flexes() + arm.gears()) + " passive joints has " +
                     std::to_string(joints) + " hinge joints and " + std::to_string(arm.links) +
                     " actuators; this model has nq = " + std::to_string(m.nq) +
                     ", nv = " + std::to_string(m.nv) + ", nu = " + std::to_string(m.nu) +
                     " (an element not named by the convention?)");
  }
  CheckPlanar(m, arm, file);
  arm.payload_body = mj_name2id(&m, mjOBJ_BODY, "payload");
  arm.gravity = GravityActs(m, arm);
  return arm;
}

namespace {

// "model 'F': ELEMENT ATTRIBUTE = VALUE: WHY".
[[noreturn]] void RefuseValue(const std::string& file, const std::string& element,
                              const char* attribute, const std::string& value,
                              const std::string& why) {
  Refuse(file, element + " " + attribute + " = " + value + ": " + why);
}

std::string Named(const mjModel& m, mjtObj type, int id, const char* kind) {
  const char* name = mj_id2name(&m, type, id);
  return std::string(kind) + " '" + (name != nullptr ? name : "#" + std::to_string(id)) + "'";
}

bool AllFinite(const mjtNum* x, int n) {
  return std::all_of(x, x + n, [](mjtNum v) { return std::isfinite(v); });
}

// A body's geometry and mass, every number finite; its mass and inertias ≥ 0.
void CheckBodyNumbers(const mjModel& m, int b, const std::string& file) {
  const std::string body = Named(m, mjOBJ_BODY, b, "body");
  const struct {
    const mjtNum* x;
    int n;
    const char* attribute;
  } fields[] = {{m.body_pos + 3 * b, 3, "pos"},   {m.body_quat + 4 * b, 4, "quat"},
                {m.body_ipos + 3 * b, 3, "ipos"}, {m.body_iquat + 4 * b, 4, "iquat"},
                {m.body_mass + b, 1, "mass"},     {m.body_inertia + 3 * b, 3, "inertia"}};
  for (const auto& f : fields) {
    if (!AllFinite(f.x, f.n)) RefuseValue(file, body, f.attribute, "nan or inf", "must be finite");
  }
  if (m.body_mass[b] < 0)
    RefuseValue(file, body, "mass", FormatShortest(m.body_mass[b]), "must be ≥ 0");
  for (int d = 0; d < 3; ++d) {
    if (m.body_inertia[3 * b + d] < 0)
      RefuseValue(file, body, "inertia", FormatShortest(m.body_inertia[3 * b + d]), "must be ≥ 0");
  }
}

// Masses only where the arm has them: its links, its rotors (a token) and the payload (a
// point mass).
void CheckMasses(const mjModel& m, const ArmStructure& arm, const std::string& file) {
  std::set<int> links(arm.link_body.begin(), arm.link_body.end());
  links.insert(arm.flex_body.begin(), arm.flex_body.end());  // a flexible link's distal part
  std::set<int> rotors(arm.rotor_body.begin(), arm.rotor_body.end());
  rotors.insert(arm.gear_body.begin(), arm.gear_body.end());  // a gear: its inertia its armature
  for (int b = 1; b < m.nbody; ++b) {
    CheckBodyNumbers(m, b, file);
    const std::string body = Named(m, mjOBJ_BODY, b, "body");
    const double mass = m.body_mass[b];
    const double inertia =
        std::max({m.body_inertia[3 * b], m.body_inertia[3 * b + 1], m.body_inertia[3 * b + 2]});
    if (rotors.count(b) != 0) {
      if (mass > ArmStructure::kTokenMass || inertia > ArmStructure::kTokenMass)
        RefuseValue(file, body, mass > ArmStructure::kTokenMass ? "mass" : "inertia",
                    FormatShortest(mass > ArmStructure::kTokenMass ? mass : inertia),
                    "a rotor's body carries a token mass (at most 1e-6): its inertia is its "
                    "joint's armature (rotor_inertia), its mass the link's that carries it");
    } else if (b == arm.payload_body) {
      if (inertia != 0)
        RefuseValue(file, body, "inertia", FormatShortest(inertia),
                    "the payload is a point mass (diaginertia 0 0 0): a tool's inertia belongs "
                    "to the last link's body");
    } else if (links.count(b) == 0 && (mass != 0 || inertia != 0)) {
      RefuseValue(file, body, mass != 0 ? "mass" : "inertia",
                  FormatShortest(mass != 0 ? mass : inertia),
                  "only the links' bodies (of q<i>), the rotors' and the payload carry mass: "
                  "merge it into its link's inertial");
    }
  }
}

// A value the arm must not have (any but 0), refused with the reason.
void RefuseNonzero(const std::string& file, const std::string& element, const char* attribute,
                   double x, const std::string& why) {
  if (x != 0) RefuseValue(file, element, attribute, FormatShortest(x), why);
}

void RefuseLimited(const std::string& file, const std::string& element, int limited) {
  if (limited != 0) RefuseValue(file, element, "limited", "true", "limits are not modelled");
}

// Springs and limits only where the arm has them.
void CheckJointsAndTendons(const mjModel& m, const ArmStructure& arm, const std::string& file) {
  const std::set<int> flexes(arm.fjoint.begin(), arm.fjoint.end());
  for (int j = 0; j < m.njnt; ++j) {
    const std::string joint = Named(m, mjOBJ_JOINT, j, "joint");
    if (flexes.count(j) != 0) {  // its spring is the link's own (a table value, checked there)
      RefuseNonzero(file, joint, "springref", m.qpos_spring[m.jnt_qposadr[j]],
                    "a flexible link is straight at rest (springref 0)");
    } else {
      RefuseNonzero(file, joint, "stiffness", m.jnt_stiffness[j],
                    "a spring on a joint's own angle is not part of an elastic-joint arm (its "
                    "elasticity is the tendon spring<i> on q<i> − gamma<i>)");
    }
    RefuseLimited(file, joint, m.jnt_limited[j]);
    if (!AllFinite(m.jnt_axis + 3 * j, 3) || !AllFinite(m.jnt_pos + 3 * j, 3))
      RefuseValue(file, joint, "axis, pos", "nan or inf", "must be finite");
  }
  std::set<int> springs(arm.tendon.begin(), arm.tendon.end());
  springs.insert(arm.gear_tendon.begin(), arm.gear_tendon.end());
  for (int t = 0; t < m.ntendon; ++t) {
    const std::string tendon = Named(m, mjOBJ_TENDON, t, "tendon");
    RefuseNonzero(file, tendon, "damping", m.tendon_damping[t],
                  "damping on a spring is not modelled (the arm's viscous friction is "
                  "link_damping and drive_damping)");
    RefuseLimited(file, tendon, m.tendon_limited[t]);
    if (springs.count(t) == 0)
      RefuseNonzero(file, tendon, "stiffness", m.tendon_stiffness[t],
                    "the arm's only springs are spring<i> and gearspring<i>");
  }
}

// The drives' limits are symmetric, |τ| ≤ torque_limit.
void CheckDriveRanges(const mjModel& m, const ArmStructure& arm, const std::string& file) {
  for (const int a : arm.actuator) {
    const std::string drive = Named(m, mjOBJ_ACTUATOR, a, "actuator");
    for (const auto& [limited, range, attribute] :
         {std::tuple<int, const mjtNum*, const char*>{m.actuator_ctrllimited[a],
                                                      m.actuator_ctrlrange + 2 * a, "ctrlrange"},
          {m.actuator_forcelimited[a], m.actuator_forcerange + 2 * a, "forcerange"}}) {
      if (limited != 0 && !(range[1] > 0 && range[0] == -range[1]))
        RefuseValue(file, drive, attribute,
                    FormatShortest(range[0]) + " " + FormatShortest(range[1]),
                    "a drive's limit is symmetric and positive, -L L (torque_limit)");
    }
  }
}

// Forces from outside the arm: fluids, contacts, equality constraints.
void CheckWorld(const mjModel& m, const std::string& file) {
  if (!AllFinite(m.opt.gravity, 3))
    RefuseValue(file, "option", "gravity", "nan or inf", "must be finite");
  if (m.opt.density != 0 || m.opt.viscosity != 0 || m.opt.wind[0] != 0 || m.opt.wind[1] != 0 ||
      m.opt.wind[2] != 0)
    RefuseValue(file, "option", "density, viscosity, wind",
                FormatShortest(m.opt.density) + ", " + FormatShortest(m.opt.viscosity),
                "fluid forces are not modelled (0)");
  if (m.neq > 0)
    Refuse(file,
           "equality constraints are not modelled (the model has " + std::to_string(m.neq) + ")");
  if ((m.opt.disableflags & mjDSBL_CONTACT) != 0) return;
  for (int a = 0; a < m.ngeom; ++a) {
    for (int b = a + 1; b < m.ngeom; ++b) {
      if ((m.geom_contype[a] & m.geom_conaffinity[b]) != 0 ||
          (m.geom_contype[b] & m.geom_conaffinity[a]) != 0)
        Refuse(file,
               "contacts are not modelled: disable them (<option><flag contact=\"disable\"/>) "
               "or give every geom contype=\"0\" conaffinity=\"0\" (" +
                   Named(m, mjOBJ_GEOM, a, "geom") + " and " + Named(m, mjOBJ_GEOM, b, "geom") +
                   " may collide)");
    }
  }
}

}  // namespace

void ArmStructure::RefuseUnmodelled(const mjModel& m, const std::string& file) const {
  CheckWorld(m, file);
  CheckJointsAndTendons(m, *this, file);
  CheckDriveRanges(m, *this, file);
  CheckMasses(m, *this, file);
  CheckModelValues(m, *this, file);
}

}  // namespace taskff
