#include "src/plants/arm_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "src/io/enum_names.h"
#include "src/io/files.h"
#include "src/io/text.h"

namespace taskff {

namespace {

constexpr EnumName<mjtIntegrator> kIntegratorNames[] = {
    {mjINT_RK4, "RK4"}, {mjINT_EULER, "Euler"}, {mjINT_IMPLICIT, "implicit"}};

mjtIntegrator ParseIntegrator(const std::string& name) {
  if (const auto i = ValueOf(name, kIntegratorNames)) return *i;
  throw std::invalid_argument("integrator must be " + NamesOf(kIntegratorNames) + ", got '" + name +
                              "'");
}

ArmTimeGrid MakeTimeGrid(const ArmOptions& o) {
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
  ArmTimeGrid grid;
  const int substeps = static_cast<int>(std::ceil(base / o.max_timestep - 1e-9));
  grid.h = base / std::max(1, substeps);
  const double tf = o.motion_time + o.observe_time;
  grid.steps = static_cast<int>(std::lround(tf / grid.h));
  grid.motion_steps = static_cast<int>(std::lround(o.motion_time / grid.h));
  for (int i = 0; i < o.samples; ++i) {
    grid.sample_steps.push_back(
        static_cast<int>(std::lround((o.motion_time + i * sample) / grid.h)));
  }
  return grid;
}

// The model's arm, checked, with the options that must fit it.
ArmStructure FindArm(const mjModel& m, const ArmOptions& o) {
  ArmStructure arm = ArmStructure::Find(m, o.model_path);
  const std::vector<double>& payload = o.physical[ArmValue::kPayload];
  if (arm.payload_body < 0 && (!payload.empty() || o.payload_is_task_parameter)) {
    throw ArmOptionError(!payload.empty() ? "payload" : "payload_is_task_parameter",
                         !payload.empty() ? Json(payload[0]) : Json(true),
                         "the model '" + o.model_path + "' has no body named 'payload'");
  }
  arm.RefuseUnmodelled(m, o.model_path);
  if (arm.gravity && arm.passive())  // the servo's gravity compensation knows one spring a joint
    throw std::invalid_argument("model '" + o.model_path +
                                "': passive joints (flex<i>, gear<i>) on an arm that gravity "
                                "loads are not supported: give its plane no gravity");
  return arm;
}

// The options' physical values over the file's (a nominal arm: without the real arm's own
// first); the plant's own rows expanded into *own.
void ApplyValues(const ArmOptions& o, const ArmStructure& arm, mjModel* m, ArmValues* own) {
  const int n = arm.links;
  for (const ArmValueRow& r : kArmValueTable) {
    const int count = r.per_joint ? n : 1;
    if (o.nominal && r.nominal == ArmNominal::kDropped && r.element != ArmElement::kPlant) {
      for (int i = 0; i < count; ++i) WriteModelValue(m, arm, r, i, r.fallback);
    }
    const std::vector<double>& given = o.physical[r.id];
    if (given.empty()) continue;
    const std::vector<double> v = r.per_joint ? ExpandedOption(given, n, r.name) : given;
    if (r.element == ArmElement::kPlant) {
      (*own)[r.id] = v;
      continue;
    }
    for (int i = 0; i < count; ++i) WriteModelValue(m, arm, r, i, v[static_cast<std::size_t>(i)]);
  }
}

// F tanh(v / v_s) acts near v = 0 as a damping F / v_s, which the fixed step must resolve:
// h F / (v_s I) ≤ 2 (RK4 is stable to 2.78 for a real decay) for every joint, I its own
// inertia (the diagonal of M at rest, the rotor's armature).
void CheckFrictionIntegrable(const mjModel* m, mjData* d, const ArmModel& b, double vs) {
  if (!b.extra_forces) return;  // no Coulomb friction (nor stiffening): nothing to resolve
  mj_forward(m, d);
  std::vector<mjtNum> mass(static_cast<std::size_t>(m->nv) * m->nv);
  mj_fullM(m, mass.data(), d->qM);
  const double h = b.grid.h;
  for (int i = 0; i < b.arm.links; ++i) {
    for (const auto& [dof, force, what] :
         {std::tuple<int, double, const char*>{b.arm.qdof[i],
                                               b.parameters.at(ArmValue::kLinkFriction, i), "link"},
          {b.arm.gdof[i], b.parameters.at(ArmValue::kRotorFriction, i), "rotor"}}) {
      const double inertia = mass[static_cast<std::size_t>(dof) * m->nv + dof];
      if (force > 0 && h * force / (vs * inertia) > 2) {
        throw ArmOptionError(
            "friction_velocity", vs,
            std::string("too small for the time step: the ") + what + " friction " +
                FormatDouble(force) + " of joint " + std::to_string(i + 1) + " needs v_s ≥ " +
                FormatDouble(h * force / (2 * inertia)) + " rad/s at h = " + FormatDouble(h) +
                " s (or a smaller max_timestep)");
      }
    }
  }
}

// The numerical settings, and the forces the plant applies itself: Coulomb friction (the
// file's frictionloss, and the scene's) as F tanh(v / v_s), MuJoCo's own frictionloss
// constraint off (a soft constraint of 20 ms time constant: 0.8 % off the Coulomb law on
// the papers' arm), so that what is integrated is the law of SPEC §10.
void FinishModel(const ArmOptions& o, ArmModel* b) {
  mjModel* m = b->model.get();
  b->grid = MakeTimeGrid(o);
  m->opt.timestep = b->grid.h;
  m->opt.integrator = ParseIntegrator(o.integrator);
  for (int i = 0; i < b->arm.links; ++i) {
    m->dof_frictionloss[b->arm.qdof[i]] = m->dof_frictionloss[b->arm.gdof[i]] = 0;
    b->extra_forces = b->extra_forces || b->parameters.at(ArmValue::kLinkFriction, i) > 0 ||
                      b->parameters.at(ArmValue::kRotorFriction, i) > 0 ||
                      b->parameters.at(ArmValue::kStiffening, i) > 0;
  }
  // Constants that MuJoCo derives at compile time from these fields (the rotor
  // armature among them) must be recomputed, or the overrides act only in part.
  MjDataPtr scratch(mj_makeData(m));
  mj_setConst(m, scratch.get());
  CheckFrictionIntegrable(m, scratch.get(), *b, o.friction_velocity());
}

}  // namespace

std::vector<double> ExpandedOption(const JointValues& v, int n, const char* option) {
  if (v.size() == 1 || static_cast<int>(v.size()) == n) return Expanded(v, n, option);
  throw ArmOptionError(option, v.size() == 1 ? Json(v[0]) : Json(v),
                       "needs one value for every joint or one per joint (the model's arm has " +
                           std::to_string(n) + " links)");
}

ArmModel BuildArmModel(const ArmOptions& o) {
  ArmModel b;
  std::string warning;  // refused after the arm's own checks, which say more
  b.model = LoadMujocoModel(o.model_path, &warning);
  mjModel* m = b.model.get();
  m->nstack = std::min(m->nstack, ArmModel::StackSize(m->nv));
  b.arm = FindArm(*m, o);
  if (!warning.empty())
    throw std::runtime_error("model file '" + o.model_path +
                             "' loads with MuJoCo's warning: " + warning);
  b.kp = ExpandedOption(o.kp, b.arm.links, "kp");
  b.kd = ExpandedOption(o.kd, b.arm.links, "kd");
  // The nominal model the servo compensates gravity with: the file's (K̂, ĝ).
  for (int i = 0; i < b.arm.links; ++i)
    b.nominal_stiffness.push_back(m->tendon_stiffness[b.arm.tendon[i]]);
  if (b.arm.gravity) b.nominal = CopyMujocoModel(*m);
  ArmValues own;
  ApplyValues(o, b.arm, m, &own);
  b.parameters = ArmParameters::Of(*m, b.arm, own);
  FinishModel(o, &b);
  return b;
}

Json ArmParametersJson(const ArmOptions& o, const ArmParameters& parameters,
                       const std::vector<double>& kp, const std::vector<double>& kd) {
  Json j = parameters.ToJson();
  j["kp"] = kp;
  j["kd"] = kd;
  j["model_fnv1a64"] = ModelHash(o.model_path);  // every file it is built from
  Json set = Json::array();                      // what the options set on top of the model file
  for (const ArmValueRow& r : kArmValueTable)
    if (!o.physical[r.id].empty()) set.push_back(r.name);
  j["overridden"] = set;
  j["nominal"] = o.nominal;
  return j;
}

Json NominalArmOptions(const Json& plant) {
  Json nominal = plant;
  nominal.erase("noise");
  for (const ArmValueRow& r : kArmValueTable)
    if (r.settable && r.nominal != ArmNominal::kLoad) nominal.erase(r.name);
  nominal["nominal"] = true;
  return nominal;
}

}  // namespace taskff
