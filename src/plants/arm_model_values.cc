#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "src/plants/arm_parameters.h"
#include "src/plants/arm_structure.h"
#include "src/plants/mujoco_util.h"

// Where each row of the table lives in a MuJoCo model: its reading, its writing and its
// element's name for messages (the rows themselves: arm_parameters.cc).

namespace taskff {
namespace {

Eigen::Vector3d Vec(const mjtNum* x) { return Eigen::Vector3d(x[0], x[1], x[2]); }

Eigen::Quaterniond Quat(const mjtNum* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

// The distance across q<i>'s axis, at the model's reference pose (`pose`: mj_kinematics of
// m), from the axis to `joint`'s anchor, or (joint < 0) to body `body`'s origin; nan for
// neither.
double DistanceFromAxis(const mjData& pose, const ArmStructure& arm, int i, int joint, int body) {
  if (joint < 0 && body < 0) return std::nan("");
  const int q = arm.qjoint[static_cast<std::size_t>(i)];
  const Eigen::Vector3d axis = Vec(pose.xaxis + 3 * q), anchor = Vec(pose.xanchor + 3 * q);
  const Eigen::Vector3d to =
      (joint >= 0 ? Vec(pose.xanchor + 3 * joint) : Vec(pose.xpos + 3 * body)) - anchor;
  return (to - to.dot(axis) * axis).norm();
}

// The hinge of q<i>: its axis and a point of it, in its body's frame.
struct Hinge {
  Eigen::Vector3d axis, point;
};
Hinge HingeOf(const mjModel& m, const ArmStructure& arm, int i) {
  const int j = arm.qjoint[static_cast<std::size_t>(i)];
  return {Vec(m.jnt_axis + 3 * j).normalized(), Vec(m.jnt_pos + 3 * j)};
}

// The part of x − point across the axis.
Eigen::Vector3d Across(const Hinge& h, const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = x - h.point;
  return d - d.dot(h.axis) * h.axis;
}

// The link's inertia about the axis through its centre: aᵀ R diag(I) Rᵀ a.
double AxisInertia(const mjModel& m, int body, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d a = Quat(m.body_iquat + 4 * body).normalized().conjugate() * axis;
  const Eigen::Vector3d inertia = Vec(m.body_inertia + 3 * body);
  return (a.array().square() * inertia.array()).sum();
}

// The drive's limit: the narrower of its control and force ranges (symmetric), +∞ for none.
double TorqueLimit(const mjModel& m, int a) {
  double limit = kInf;
  if (m.actuator_ctrllimited[a]) limit = std::min(limit, m.actuator_ctrlrange[2 * a + 1]);
  if (m.actuator_forcelimited[a]) limit = std::min(limit, m.actuator_forcerange[2 * a + 1]);
  return limit;
}

// The rows that are one number of a joint's or a spring's: the model's field and whose
// index it takes (per joint k).
enum class Index { kTendon, kLinkDof, kRotorDof, kFlexJoint, kFlexDof, kGearDof, kGearTendon };
const struct {
  ArmValue value;
  mjtNum* mjModel::*field;
  Index index;
} kFields[] = {{V::kStiffness, &mjModel::tendon_stiffness, Index::kTendon},
               {V::kRotorInertia, &mjModel::dof_armature, Index::kRotorDof},
               {V::kDriveDamping, &mjModel::dof_damping, Index::kRotorDof},
               {V::kLinkDamping, &mjModel::dof_damping, Index::kLinkDof},
               {V::kLinkFriction, &mjModel::dof_frictionloss, Index::kLinkDof},
               {V::kRotorFriction, &mjModel::dof_frictionloss, Index::kRotorDof},
               {V::kLinkArmature, &mjModel::dof_armature, Index::kLinkDof},
               {V::kFlexStiffness, &mjModel::jnt_stiffness, Index::kFlexJoint},
               {V::kFlexDamping, &mjModel::dof_damping, Index::kFlexDof},
               {V::kGearInertia, &mjModel::dof_armature, Index::kGearDof},
               {V::kGearDamping, &mjModel::dof_damping, Index::kGearDof},
               {V::kGearStiffness, &mjModel::tendon_stiffness, Index::kGearTendon}};

const std::vector<int>& Indices(const ArmStructure& arm, Index index) {
  switch (index) {
    case Index::kTendon:
      return arm.tendon;
    case Index::kLinkDof:
      return arm.qdof;
    case Index::kRotorDof:
      return arm.gdof;
    case Index::kFlexJoint:
      return arm.fjoint;
    case Index::kFlexDof:
      return arm.fdof;
    case Index::kGearDof:
      return arm.geardof;
    case Index::kGearTendon:
      break;
  }
  return arm.gear_tendon;
}

// The field of such a row at joint k, or null for the others (and for a passive joint the
// link does not have).
mjtNum* Field(mjModel* m, const ArmStructure& arm, ArmValue v, std::size_t k) {
  for (const auto& f : kFields) {
    if (f.value != v) continue;
    const int at = Indices(arm, f.index)[k];
    return at >= 0 ? m->*f.field + at : nullptr;
  }
  return nullptr;
}

}  // namespace

bool HasElement(const ArmStructure& arm, const ArmValueRow& r, int i) {
  const std::size_t k = static_cast<std::size_t>(i);
  switch (r.element) {
    case E::kFlexJoint:
    case E::kFlexBody:
      return arm.fjoint[k] >= 0;
    case E::kGearJoint:
    case E::kGearSpring:
      return arm.gearjoint[k] >= 0;
    case E::kPayloadBody:
      return arm.payload_body >= 0;
    default:
      return true;
  }
}

MjDataPtr ReferencePose(const mjModel& m) {
  MjDataPtr d(mj_makeData(&m));
  if (!d) throw std::runtime_error("mj_makeData failed");
  mj_kinematics(&m, d.get());
  return d;
}

double ReadModelValue(const mjModel& m, const ArmStructure& arm, const ArmValueRow& r, int i,
                      const mjData* pose) {
  const std::size_t k = static_cast<std::size_t>(i);
  MjDataPtr own;  // the reference pose, made here if the caller gave none
  const auto reference = [&]() -> const mjData& {
    if (pose) return *pose;
    own = ReferencePose(m);
    return *own;
  };
  if (!HasElement(arm, r, i)) return 0.0;  // a passive joint the link does not have
  if (const mjtNum* field = Field(const_cast<mjModel*>(&m), arm, r.id, k)) return *field;
  switch (r.id) {
    case V::kTorqueLimit:
      return TorqueLimit(m, arm.actuator[k]);
    case V::kPayload:
      return arm.payload_body >= 0 ? m.body_mass[arm.payload_body] : 0.0;
    case V::kLinkMass:
      return m.body_mass[arm.link_body[k]];
    case V::kLinkCom: {
      const int b = arm.link_body[k];
      return Across(HingeOf(m, arm, i), Vec(m.body_ipos + 3 * b)).norm();
    }
    case V::kLinkInertia:
      return AxisInertia(m, arm.link_body[k], HingeOf(m, arm, i).axis);
    case V::kFlexAt:
      return DistanceFromAxis(reference(), arm, i, arm.fjoint[k], -1);
    case V::kFlexMass:
      return m.body_mass[arm.flex_body[k]];
    case V::kLinkLength:  // to the next joint, or the last link's to the payload
      return i + 1 < arm.links ? DistanceFromAxis(reference(), arm, i, arm.qjoint[k + 1], -1)
                               : DistanceFromAxis(reference(), arm, i, -1, arm.payload_body);
    default:
      break;
  }
  throw std::logic_error(std::string("ReadModelValue: '") + r.name + "' is not in the model");
}

namespace {

// The values of the bodies: the payload's mass, a link's mass, centre and inertia.
void WriteBodyValue(mjModel* m, const ArmStructure& arm, const ArmValueRow& r, int i, double x) {
  const std::size_t k = static_cast<std::size_t>(i);
  switch (r.id) {
    case V::kPayload:
      m->body_mass[arm.payload_body] = x;
      return;
    case V::kLinkMass:
      m->body_mass[arm.link_body[k]] = x;
      return;
    case V::kLinkCom: {  // along the centre's direction from the axis (the link's x without one)
      const int b = arm.link_body[k];
      const Hinge h = HingeOf(*m, arm, i);
      const Eigen::Vector3d c = Vec(m->body_ipos + 3 * b), across = Across(h, c);
      const Eigen::Vector3d dir =
          across.norm() > 0 ? across.normalized() : Eigen::Vector3d::UnitX();
      const Eigen::Vector3d moved = c - across + x * dir;
      for (int d = 0; d < 3; ++d) m->body_ipos[3 * b + d] = moved[d];
      return;
    }
    case V::kLinkInertia: {  // every principal moment scaled: the frame stays
      const int b = arm.link_body[k];
      const double now = AxisInertia(*m, b, HingeOf(*m, arm, i).axis);
      if (!(now > 0))
        throw std::invalid_argument("link_inertia: the model's link " + std::to_string(i + 1) +
                                    " has no inertia about its axis to scale");
      for (int d = 0; d < 3; ++d) m->body_inertia[3 * b + d] *= x / now;
      return;
    }
    default:
      break;
  }
  throw std::logic_error(std::string("WriteModelValue: '") + r.name + "' is not set in the model");
}

}  // namespace

void WriteModelValue(mjModel* m, const ArmStructure& arm, const ArmValueRow& r, int i, double x) {
  const std::size_t k = static_cast<std::size_t>(i);
  if (!HasElement(arm, r, i)) {  // a passive joint the link does not have: only "none"
    if (x == 0) return;
    throw std::invalid_argument(
        std::string(r.name) + ": the model has no " +
        (r.element == E::kPayloadBody
             ? std::string("body 'payload'")
             : (r.element == E::kFlexJoint ? "joint 'flex" : "joint 'gear") +
                   std::to_string(i + 1) + "'"));
  }
  if (!InRange(r.range, x))
    throw std::invalid_argument(std::string(r.name) + " = " + FormatShortest(x) + " at joint " +
                                std::to_string(i + 1) + ": must be " + RangeRule(r.range));
  if (r.element == E::kLinkBody || r.element == E::kPayloadBody) {
    WriteBodyValue(m, arm, r, i, x);
  } else if (mjtNum* field = Field(m, arm, r.id, k)) {
    *field = x;
  } else if (r.id == V::kTorqueLimit) {  // the control range is the limit; the force range none
    const int a = arm.actuator[k];
    const bool limited = std::isfinite(x);
    m->actuator_ctrllimited[a] = limited ? 1 : 0;
    m->actuator_forcelimited[a] = 0;
    m->actuator_ctrlrange[2 * a] = limited ? -x : 0;
    m->actuator_ctrlrange[2 * a + 1] = limited ? x : 0;
  } else {
    throw std::logic_error(std::string("WriteModelValue: '") + r.name +
                           "' is not set in the model");
  }
}

std::string ElementName(const ArmValueRow& r, const mjModel& m, const ArmStructure& arm, int i) {
  const std::size_t k = static_cast<std::size_t>(i);
  const auto named = [&](const char* kind, mjtObj type, int id) {
    const char* name = mj_id2name(&m, type, id);
    return std::string(kind) + " '" + (name != nullptr ? name : "?") + "'";
  };
  switch (r.element) {
    case E::kSpring:
      return named("tendon", mjOBJ_TENDON, arm.tendon[k]);
    case E::kRotorJoint:
      return named("joint", mjOBJ_JOINT, arm.gjoint[k]);
    case E::kLinkJoint:
      return named("joint", mjOBJ_JOINT, arm.qjoint[k]);
    case E::kDrive:
      return named("actuator", mjOBJ_ACTUATOR, arm.actuator[k]);
    case E::kLinkBody:
      return named("body", mjOBJ_BODY, arm.link_body[k]);
    case E::kPayloadBody:
      return named("body", mjOBJ_BODY, arm.payload_body);
    case E::kFlexJoint:
      return named("joint", mjOBJ_JOINT, arm.fjoint[k]);
    case E::kFlexBody:
      return named("body", mjOBJ_BODY, arm.flex_body[k]);
    case E::kGearJoint:
      return named("joint", mjOBJ_JOINT, arm.gearjoint[k]);
    case E::kGearSpring:
      return named("tendon", mjOBJ_TENDON, arm.gear_tendon[k]);
    case E::kPlant:
      break;
  }
  return "the plant's options";
}

}  // namespace taskff
