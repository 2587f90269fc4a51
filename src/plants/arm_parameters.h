// The arm's physical values (SPEC §1, §10): one table, one row per value — its name, the
// MJCF element and attribute it comes from, per joint or one value, its unit and range,
// what the nominal arm has of it, whether a scene may set it and an identification fit
// it, and its line of documentation. Everything that names a physical value is made from
// this table: the scene's plant keys and their checks (arm_options.cc), the check of the
// model file's values, the overrides and the nominal arm (arm_model.cc),
// Plant::WithParameters and the identifiable names with their bounds, summary.json's
// plant_parameters, `taskff simulate`'s listing and the table of docs/plant.md (a test
// checks it against kArmValueTable). Adding a value is one row here and one entry of
// ArmValue, plus its physics: where it lives in the model (ReadModelValue and
// WriteModelValue, arm_model_values.cc) or what the plant does with it (arm_servo.cc).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "src/io/json_util.h"
#include "src/plants/mujoco_util.h"

namespace taskff {

struct ArmStructure;

/// The rows of kArmValueTable, in its order.
enum class ArmValue : int {
  kStiffness,
  kRotorInertia,
  kDriveDamping,
  kLinkDamping,
  kLinkFriction,
  kRotorFriction,
  kLinkArmature,
  kTorqueLimit,
  kStiffening,
  kDelay,
  kFrictionVelocity,
  kPayload,
  kLinkMass,
  kLinkCom,
  kLinkInertia,
  kLinkLength,
  kFlexStiffness,
  kFlexDamping,
  kFlexAt,
  kFlexMass,
  kGearInertia,
  kGearDamping,
  kGearStiffness,
  kCount
};
inline constexpr int kArmValueCount = static_cast<int>(ArmValue::kCount);

/// Where a value lives: an element of the convention (arm_structure.h) per joint i, the
/// payload body, or the plant's own options (not in MJCF). The passive joints' elements
/// (flex<i>, gear<i>, gearspring<i>) may be absent on a link: their value there is 0.
enum class ArmElement {
  kSpring,
  kRotorJoint,
  kLinkJoint,
  kDrive,
  kLinkBody,
  kPayloadBody,
  kPlant,
  kFlexJoint,
  kFlexBody,
  kGearJoint,
  kGearSpring
};

/// The values a row may take.
enum class ArmRange {
  kPositive,     // > 0 and finite
  kNonNegative,  // ≥ 0 and finite
  kLimit,        // > 0, +∞ for none (a drive's torque limit)
  kDelay,        // in [0, ArmOptions::kMaxDelay]
};

/// What the nominal arm (a learner's offline model by default) has of a value.
enum class ArmNominal {
  kFile,     // the model file's; a scene's override is the real arm's alone
  kDropped,  // none (0, or no limit): the real arm alone has it
  kLoad,     // the scene's value stays: it is the load, not the arm
};

struct ArmValueRow {
  ArmValue id;
  const char* name;       // the scene's plant key and plant_parameters' key
  const char* symbol;     // in the equations of SPEC §10 and docs/plant.md
  ArmElement element;     //
  const char* attribute;  // the MJCF attribute(s) it is read from ("" for the plant's own)
  bool per_joint;         // one value per joint (a scene gives one for all or one each)
  const char* unit;       //
  ArmRange range;         //
  ArmNominal nominal;     //
  bool settable;          // a scene's plant object and Plant::WithParameters may set it
  bool identifiable;      // an identification may fit it (identification.h)
  double scale;           // a typical size: an identification's scale for a value that starts at 0
  double fallback;        // the value when neither the file nor the scene gives one (kPlant)
  const char* doc;        // the line of docs/plant.md
};

/// The table, in ArmValue's order (a static_assert checks it).
extern const std::array<ArmValueRow, kArmValueCount> kArmValueTable;
const ArmValueRow& RowOf(ArmValue value);
/// The row named `name`, or null.
const ArmValueRow* FindArmValue(const std::string& name);

/// The rule of a range for messages ("positive", "≥ 0", …) and its check of one entry.
const char* RangeRule(ArmRange range);
bool InRange(ArmRange range, double x);
/// The MJCF element of row r at joint i, for messages: "tendon 'spring1'", "body 'payload'".
std::string ElementName(const ArmValueRow& r, const mjModel& m, const ArmStructure& arm, int i);

/// One list of numbers per row. Options: empty keeps the model file's value (or the row's
/// fallback); one entry is every joint's; N entries one per joint. Parameters (what the
/// plant runs with): N entries for a per-joint row, one for the others.
class ArmValues {
 public:
  std::vector<double>& operator[](ArmValue v) { return values_[static_cast<std::size_t>(v)]; }
  const std::vector<double>& operator[](ArmValue v) const {
    return values_[static_cast<std::size_t>(v)];
  }
  bool operator==(const ArmValues& other) const { return values_ == other.values_; }

 private:
  std::array<std::vector<double>, kArmValueCount> values_;
};

/// The value of row r at joint i in model m (kPlant rows have none: not called for them).
/// The distances (link_length, flex_at) are read at the model's reference pose: `pose`, the
/// caller's ReferencePose(m) when it reads many, or one made for this call.
double ReadModelValue(const mjModel& m, const ArmStructure& arm, const ArmValueRow& r, int i,
                      const mjData* pose = nullptr);
/// m's kinematics at its reference pose (qpos0), for ReadModelValue.
MjDataPtr ReferencePose(const mjModel& m);
/// Whether joint i has the element of row r (a passive joint's may be absent).
bool HasElement(const ArmStructure& arm, const ArmValueRow& r, int i);
/// Sets it (a settable row). The caller recomputes MuJoCo's derived constants after
/// (mj_setConst). Throws std::invalid_argument where the model cannot take it (a link
/// inertia to scale from zero, a nonzero value for a passive joint the link does not have).
void WriteModelValue(mjModel* m, const ArmStructure& arm, const ArmValueRow& r, int i, double x);

/// The physical values of the arm as it runs (SPEC §10), every row filled: N entries a
/// per-joint row, one the others.
struct ArmParameters {
  int links = 0;
  ArmValues values;
  double gravity[3] = {0, 0, 0};
  bool gravity_in_plane = false;

  const std::vector<double>& operator[](ArmValue v) const { return values[v]; }
  double at(ArmValue v, int i = 0) const { return values[v][static_cast<std::size_t>(i)]; }

  /// The model's values, and the plant's own rows from `own` (empty: the row's fallback).
  static ArmParameters Of(const mjModel& m, const ArmStructure& arm, const ArmValues& own);
  /// Every row by its name (a limit of none as "inf"), the links and gravity.
  Json ToJson() const;
};

/// Refuses a model file value out of its row's range (exit 2 through the caller), naming
/// the file, the element, the attribute, the value and the rule:
/// "model 'a.xml': joint 'gamma1' armature = -1: must be positive (rotor_inertia)".
void CheckModelValues(const mjModel& m, const ArmStructure& arm, const std::string& file);

/// The table as Markdown, one row per value (what `taskff list parameters` prints and
/// docs/plant.md holds).
std::string ArmValueTableMarkdown();

/// The values of p as text, a line per row: its name and symbol, its value(s) and unit, and
/// where it came from ("file", "set": an option set it, "plant": the plant's own).
std::string ArmValuesText(const ArmParameters& p, const ArmValues& options);

/// "name = [v1, v2]: must be RULE" when a value of an option is out of its row's range,
/// else "".
std::string CheckOptionValues(const ArmValueRow& r, const std::vector<double>& values);

}  // namespace taskff
