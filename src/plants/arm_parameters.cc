#include "src/plants/arm_parameters.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "src/io/enum_names.h"
#include "src/io/text.h"
#include "src/plants/arm_options.h"
#include "src/plants/arm_structure.h"
#include "src/plants/mujoco_util.h"

namespace taskff {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using V = ArmValue;
using E = ArmElement;
using R = ArmRange;
using N = ArmNominal;

}  // namespace

// name, symbol, element, attribute, per joint, unit, range, nominal, settable,
// identifiable, scale, fallback, doc.
constexpr std::array<ArmValueRow, kArmValueCount> kArmValueTable = {{
    {V::kStiffness, "stiffness", "K", E::kSpring, "stiffness", true, "N m/rad", R::kPositive,
     N::kFile, true, true, 100, 0, "the joint's spring on e = q − γ: torque K e"},
    {V::kRotorInertia, "rotor_inertia", "J", E::kRotorJoint, "armature", true, "kg m²",
     R::kPositive, N::kFile, true, true, 1, 0, "the rotor's inertia (its kinetic energy J γ̇²/2)"},
    {V::kDriveDamping, "drive_damping", "B", E::kRotorJoint, "damping", true, "N m s/rad",
     R::kNonNegative, N::kFile, true, true, 0.1, 0, "viscous friction B γ̇ on the rotor"},
    {V::kLinkDamping, "link_damping", "b_q", E::kLinkJoint, "damping", true, "N m s/rad",
     R::kNonNegative, N::kDropped, true, true, 0.1, 0, "viscous friction b_q q̇ on the link"},
    {V::kLinkFriction, "link_friction", "F_q", E::kLinkJoint, "frictionloss", true, "N m",
     R::kNonNegative, N::kDropped, true, true, 0.1, 0,
     "Coulomb friction F_q tanh(q̇ / v_s) on the link"},
    {V::kRotorFriction, "rotor_friction", "F_γ", E::kRotorJoint, "frictionloss", true, "N m",
     R::kNonNegative, N::kDropped, true, true, 0.1, 0,
     "Coulomb friction F_γ tanh(γ̇ / v_s) on the rotor"},
    {V::kLinkArmature, "link_armature", "J_q", E::kLinkJoint, "armature", true, "kg m²",
     R::kNonNegative, N::kFile, true, true, 0.01, 0,
     "inertia on the link's own angle (a gear's reflected inertia on the link side)"},
    {V::kTorqueLimit, "torque_limit", "τ_max", E::kDrive, "ctrlrange, forcerange", true, "N m",
     R::kLimit, N::kDropped, true, false, 10, kInf,
     "the drive saturates: τ within ±τ_max (the narrower of the two ranges; inf: none)"},
    {V::kStiffening, "stiffening", "K3", E::kPlant, "", true, "N m/rad³", R::kNonNegative,
     N::kDropped, true, true, 1000, 0, "the spring stiffens: torque K e + K3 e³"},
    {V::kDelay, "delay", "δ", E::kPlant, "", false, "s", R::kDelay, N::kDropped, true, true, 0.005,
     0, "the torque applied is the one commanded δ before (linear between the steps taken)"},
    {V::kFrictionVelocity, "friction_velocity", "v_s", E::kPlant, "", false, "rad/s", R::kPositive,
     N::kDropped, true, false, 0.01, 0.01,
     "the smoothing of sign(v) in Coulomb friction F tanh(v / v_s)"},
    {V::kPayload, "payload", "μ", E::kPayloadBody, "mass", false, "kg", R::kNonNegative, N::kLoad,
     true, true, 0.1, 0, "the tip's point mass (body payload)"},
    {V::kLinkMass, "link_mass", "m", E::kLinkBody, "mass", true, "kg", R::kPositive, N::kFile, true,
     true, 1, 0, "the link's mass (body of q<i>)"},
    {V::kLinkCom, "link_com", "c", E::kLinkBody, "ipos", true, "m", R::kNonNegative, N::kFile, true,
     true, 0.5, 0, "the distance of the link's centre of mass from its joint's axis"},
    {V::kLinkInertia, "link_inertia", "I", E::kLinkBody, "inertia, iquat", true, "kg m²",
     R::kPositive, N::kFile, true, true, 0.1, 0,
     "the link's inertia about its centre of mass, on the joint's axis"},
    {V::kLinkLength, "link_length", "l", E::kLinkBody, "pos", true, "m", R::kNonNegative, N::kFile,
     false, false, 1, 0,
     "the distance from the joint's axis to the next joint's (the last link: to the payload; "
     "nan without one)"},
    {V::kFlexStiffness, "flex_stiffness", "K_f", E::kFlexJoint, "stiffness", true, "N m/rad",
     R::kPositive, N::kFile, true, false, 100, 0,
     "a flexible link's spring at its passive hinge flex<i> (0: a rigid link)"},
    {V::kFlexDamping, "flex_damping", "d_f", E::kFlexJoint, "damping", true, "N m s/rad",
     R::kNonNegative, N::kFile, true, false, 0.1, 0, "viscous damping of the hinge flex<i>"},
    {V::kFlexAt, "flex_at", "a_f", E::kFlexBody, "pos", true, "m", R::kNonNegative, N::kFile, false,
     false, 0.5, 0, "the distance of the hinge flex<i> from the link's joint axis"},
    {V::kFlexMass, "flex_mass", "m_f", E::kFlexBody, "mass", true, "kg", R::kPositive, N::kFile,
     false, false, 1, 0,
     "the mass of a flexible link beyond its hinge (link_mass is the part before it)"},
    {V::kGearInertia, "gear_inertia", "J_g", E::kGearJoint, "armature", true, "kg m²", R::kPositive,
     N::kFile, true, false, 1, 0, "a three-mass drive's gear inertia (joint gear<i>; 0: no gear)"},
    {V::kGearDamping, "gear_damping", "B_g", E::kGearJoint, "damping", true, "N m s/rad",
     R::kNonNegative, N::kFile, true, false, 0.1, 0, "viscous friction on the gear"},
    {V::kGearStiffness, "gear_stiffness", "K_m", E::kGearSpring, "stiffness", true, "N m/rad",
     R::kPositive, N::kFile, true, false, 100, 0,
     "the motor-side spring gear<i> − gamma<i> (spring<i> is then q<i> − gear<i>)"},
}};

namespace {

constexpr bool InTableOrder() {
  for (int i = 0; i < kArmValueCount; ++i) {
    const ArmValueRow& r = kArmValueTable[static_cast<std::size_t>(i)];
    if (static_cast<int>(r.id) != i || r.name == nullptr || r.attribute == nullptr) return false;
  }
  return true;
}

}  // namespace

static_assert(InTableOrder(), "kArmValueTable must hold every ArmValue once, in its order");

const ArmValueRow& RowOf(ArmValue value) { return kArmValueTable[static_cast<std::size_t>(value)]; }

const ArmValueRow* FindArmValue(const std::string& name) {
  for (const ArmValueRow& r : kArmValueTable)
    if (name == r.name) return &r;
  return nullptr;
}

namespace {

constexpr EnumName<ArmRange> kRangeRules[] = {{R::kPositive, "positive"},
                                              {R::kNonNegative, "≥ 0"},
                                              {R::kLimit, "positive"},
                                              {R::kDelay, "in [0, 0.1] s"}};
// docs/plant.md's words for where a value is and what the nominal arm has of it.
constexpr EnumName<ArmElement> kElementTexts[] = {{E::kSpring, "tendon `spring<i>`"},
                                                  {E::kRotorJoint, "joint `gamma<i>`"},
                                                  {E::kLinkJoint, "joint `q<i>`"},
                                                  {E::kDrive, "motor `drive<i>`"},
                                                  {E::kLinkBody, "body of `q<i>`"},
                                                  {E::kPayloadBody, "body `payload`"},
                                                  {E::kPlant, "— (the plant's)"},
                                                  {E::kFlexJoint, "joint `flex<i>`"},
                                                  {E::kFlexBody, "body of `flex<i>`"},
                                                  {E::kGearJoint, "joint `gear<i>`"},
                                                  {E::kGearSpring, "tendon `gearspring<i>`"}};
constexpr EnumName<ArmNominal> kNominalTexts[] = {
    {N::kFile, "the file's"}, {N::kDropped, "none"}, {N::kLoad, "the scene's"}};

}  // namespace

const char* RangeRule(ArmRange range) { return NameOf(range, kRangeRules); }

bool InRange(ArmRange range, double x) {
  switch (range) {
    case R::kPositive:
      return Positive(x);
    case R::kNonNegative:
      return NonNegative(x);
    case R::kLimit:
      return x > 0;  // +∞: no limit
    case R::kDelay:
      return NonNegative(x) && x <= ArmOptions::kMaxDelay;
  }
  return false;
}

ArmParameters ArmParameters::Of(const mjModel& m, const ArmStructure& arm, const ArmValues& own) {
  ArmParameters p;
  p.links = arm.links;
  const MjDataPtr pose = ReferencePose(m);  // one for every distance read
  for (const ArmValueRow& r : kArmValueTable) {
    const int n = r.per_joint ? arm.links : 1;
    std::vector<double>& v = p.values[r.id];
    if (r.element == E::kPlant) {
      const std::vector<double>& given = own[r.id];
      v = given.empty() ? std::vector<double>(static_cast<std::size_t>(n), r.fallback)
                        : Expanded(given, n, r.name);
      continue;
    }
    for (int i = 0; i < n; ++i) v.push_back(ReadModelValue(m, arm, r, i, pose.get()));
  }
  for (int d = 0; d < 3; ++d) p.gravity[d] = m.opt.gravity[d];
  p.gravity_in_plane = arm.gravity;
  return p;
}

Json ArmParameters::ToJson() const {
  Json j = Json::object();
  for (const ArmValueRow& r : kArmValueTable) {
    const std::vector<double>& v = values[r.id];
    j[r.name] = r.per_joint ? NumbersToJson(v) : JsonNumber(v.at(0));
  }
  j["links"] = links;
  j["gravity"] = {gravity[0], gravity[1], gravity[2]};
  j["gravity_in_plane"] = gravity_in_plane;
  return j;
}

std::string CheckOptionValues(const ArmValueRow& r, const std::vector<double>& values) {
  // A passive joint's value may be 0 for a link without that joint (WriteModelValue refuses
  // 0 where the link has it).
  const bool passive =
      r.element == E::kFlexJoint || r.element == E::kGearJoint || r.element == E::kGearSpring;
  if (std::all_of(values.begin(), values.end(),
                  [&](double x) { return InRange(r.range, x) || (passive && x == 0); }))
    return "";
  std::ostringstream os;
  os << r.name << " must be " << RangeRule(r.range) << ", got ";
  if (!r.per_joint && values.size() == 1) {
    os << values[0];
    return os.str();
  }
  os << "[";
  for (std::size_t i = 0; i < values.size(); ++i) os << (i ? ", " : "") << values[i];
  os << "]";
  return os.str();
}

void CheckModelValues(const mjModel& m, const ArmStructure& arm, const std::string& file) {
  for (const ArmValueRow& r : kArmValueTable) {
    if (r.element == E::kPlant || r.id == V::kLinkLength || r.id == V::kFlexAt) continue;
    for (int i = 0; i < (r.per_joint ? arm.links : 1); ++i) {
      if (!HasElement(arm, r, i)) continue;
      const double x = ReadModelValue(m, arm, r, i);
      if (InRange(r.range, x)) continue;
      throw std::invalid_argument("model '" + file + "': " + ElementName(r, m, arm, i) + " " +
                                  r.attribute + " = " + FormatShortest(x) + ": must be " +
                                  RangeRule(r.range) + " (" + r.name + ")");
    }
  }
}

namespace {

// s followed by spaces to `width` characters (UTF-8 code points), at least one.
std::string Padded(const std::string& s, std::size_t width) {
  const std::size_t chars = static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
  return s + std::string(chars < width ? width - chars : 1, ' ');
}

}  // namespace

std::string ArmValueTableMarkdown() {
  std::ostringstream os;
  os << "| value | symbol | from the model file | unit | range | nominal arm | a scene sets it | "
        "identified | what |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const ArmValueRow& r : kArmValueTable) {
    std::string where = NameOf(r.element, kElementTexts);
    if (*r.attribute != '\0') where += " `" + std::string(r.attribute) + "`";
    os << "| `" << r.name << "` | " << r.symbol << " | " << where << " | " << r.unit << " | "
       << RangeRule(r.range) << (r.per_joint ? ", per joint" : "") << " | "
       << NameOf(r.nominal, kNominalTexts) << " | " << (r.settable ? "yes" : "no") << " | "
       << (r.identifiable ? "yes" : "no") << " | " << r.doc << " |\n";
  }
  return os.str();
}

std::string ArmValuesText(const ArmParameters& p, const ArmValues& options) {
  std::ostringstream os;
  for (const ArmValueRow& r : kArmValueTable) {
    std::string values;
    for (const double x : p[r.id]) values += (values.empty() ? "" : ", ") + FormatSignificant(x, 6);
    const char* from = !options[r.id].empty() ? "set" : r.element == E::kPlant ? "plant" : "file";
    os << "  " << Padded(r.name, 19) << Padded(r.symbol, 7) << values << " " << r.unit << "  ["
       << from << "]\n";
  }
  return os.str();
}

}  // namespace taskff
