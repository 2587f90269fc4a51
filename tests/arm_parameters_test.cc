// The arm's table of physical values (src/plants/arm_parameters.h): every place that names
// a value reads it from the table — the scene's keys, Plant::WithParameters, the nominal
// arm, plant_parameters and the identifiable values — so a row out of step with any of
// them fails here; and a model file's value out of its row's range, or one the plant does
// not model, is refused naming the element and the attribute.
#include "src/plants/arm_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <string>

#include "src/io/files.h"
#include "src/plants/arm_model.h"
#include "src/plants/arm_plant.h"
#include "tests/arm_family.h"
#include "tests/test_util.h"

namespace taskff {
namespace arm_parameters_test {
namespace {

using testing_util::ErrorOf;

const std::string kArm = std::string(TASKFF_SOURCE_DIR) + "/models/flexible_arm.xml";

// A value in the row's range, unlike the stock arm's (so that setting it shows).
double SomeValue(const ArmValueRow& r) {
  switch (r.id) {
    case ArmValue::kDelay:
      return 0.01;
    case ArmValue::kTorqueLimit:
      return 30;
    case ArmValue::kLinkCom:
      return 0.4;
    case ArmValue::kLinkInertia:
      return 0.09;
    default:
      return 1.3 * r.scale;
  }
}

ArmOptions ReadOptions(const Json& object) {
  OptionReader reader(object, "plant", "field");
  ArmOptions o = ReadArmOptions(&reader);
  reader.Finish();
  return o;
}

TEST(ArmValueTable, IsInTheOrderOfItsEnumAndNamesEveryValueOnce) {
  std::set<std::string> names;
  for (int i = 0; i < kArmValueCount; ++i) {
    const ArmValueRow& r = RowOf(static_cast<ArmValue>(i));
    EXPECT_EQ(static_cast<int>(r.id), i);
    EXPECT_TRUE(names.insert(r.name).second) << r.name;
    EXPECT_EQ(FindArmValue(r.name), &r);
    EXPECT_GT(r.scale, 0) << r.name;
    EXPECT_TRUE(r.element != ArmElement::kPlant || r.settable) << r.name << ": settable or read";
  }
  EXPECT_EQ(FindArmValue("mass"), nullptr);
}

// Each settable row is a key of the scene's plant object and of WithParameters, and the
// value set is the value the plant runs with; the others are refused as unknown keys.
// (An arm with every passive joint, so that their rows have elements to set.)
TEST(ArmValueTable, EverySettableRowIsAKeyTheReaderAndWithParametersTake) {
  arm_family::ArmSpec spec;
  spec.flex_at = {0.5, 0.5};
  spec.flex_stiffness = {30, 30};
  spec.flex_damping = {0.03, 0.03};
  spec.gear_inertia = {0.5, 0.5};
  spec.gear_stiffness = {400, 400};
  spec.gear_damping = {0.1, 0.1};
  ArmOptions passive;
  passive.model_path =
      arm_family::WriteArm(::testing::TempDir() + "taskff_table_passive.xml", spec);
  const ArmPlant stock{passive};
  for (const ArmValueRow& r : kArmValueTable) {
    const double x = SomeValue(r);
    const Json value{{r.name, x}}, set{{"model_path", passive.model_path}, {r.name, x}};
    if (!r.settable) {
      EXPECT_NE(ErrorOf([&] { ReadOptions(set); }).find("unknown field"), std::string::npos)
          << r.name;
      EXPECT_NE(ErrorOf([&] { stock.WithParameters(value); }).find("unknown parameter"),
                std::string::npos)
          << r.name;
      continue;
    }
    const ArmOptions o = ReadOptions(set);
    EXPECT_EQ(o.physical[r.id], std::vector<double>{x}) << r.name;
    const ArmPlant plant(o);
    const std::vector<double> expected(r.per_joint ? 2 : 1, x);
    for (std::size_t i = 0; i < expected.size(); ++i)
      EXPECT_NEAR(plant.physical()[r.id][i], x, 1e-12 * x) << r.name;
    const std::unique_ptr<Plant> variant = stock.WithParameters(value);
    const Json reported = variant->parameters();
    ASSERT_TRUE(reported.contains(r.name)) << r.name;
    EXPECT_EQ(reported["overridden"], Json::array({r.name})) << r.name;
  }
}

// plant_parameters holds every row, and the nominal arm drops what the table says it drops.
TEST(ArmValueTable, PlantParametersListEveryRowAndTheNominalArmDropsTheRealArmsOwn) {
  const Json reported = ArmPlant(ArmOptions()).parameters();
  for (const ArmValueRow& r : kArmValueTable) EXPECT_TRUE(reported.contains(r.name)) << r.name;
  Json plant{{"type", "arm"}, {"noise", 0.01}};
  for (const ArmValueRow& r : kArmValueTable)
    if (r.settable) plant[r.name] = SomeValue(r);
  const Json nominal = NominalArmOptions(plant);
  EXPECT_FALSE(nominal.contains("noise"));
  for (const ArmValueRow& r : kArmValueTable) {
    if (!r.settable) continue;
    EXPECT_EQ(nominal.contains(r.name), r.nominal == ArmNominal::kLoad) << r.name;
  }
  EXPECT_EQ(nominal["nominal"], true);
}

// The identifiable values are the rows so marked, each with its range and scale.
TEST(ArmValueTable, TheIdentifiableValuesAreTheRowsSoMarked) {
  std::set<std::string> marked;
  for (const ArmValueRow& r : kArmValueTable)
    if (r.identifiable) marked.insert(r.name);
  std::set<std::string> listed;
  for (const IdentifiableValue& v : ArmPlant(ArmOptions()).identifiable()) {
    listed.insert(v.name);
    const ArmValueRow& r = *FindArmValue(v.name);
    EXPECT_EQ(v.may_be_zero, r.range != ArmRange::kPositive) << v.name;
    EXPECT_EQ(v.scale, r.scale) << v.name;
    EXPECT_TRUE(r.settable) << v.name << ": identified through WithParameters";
  }
  EXPECT_EQ(listed, marked);
}

// The model file with `from` replaced by `to` (once), written beside the test's others.
std::string EditedArm(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = ReadTextFile(kArm);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path = ::testing::TempDir() + "taskff_values_" + name + ".xml";
  std::ofstream(path) << text;
  return path;
}

std::string RefusalOf(const std::string& path) {
  ArmOptions o;
  o.model_path = path;
  return ErrorOf([&] { ArmPlant plant(o); });
}

TEST(ArmModelFile, AValueOutOfItsRangeIsRefusedNamingTheElementAndAttribute) {
  const std::string gamma1 =
      "name=\"gamma1\" type=\"hinge\" axis=\"0 0 1\" armature=\"2\" damping=\"0\"";
  const std::string armature = RefusalOf(EditedArm(
      "armature", gamma1, "name=\"gamma1\" type=\"hinge\" axis=\"0 0 1\" armature=\"-1\""));
  EXPECT_NE(armature.find("joint 'gamma1' armature = -1: must be positive (rotor_inertia)"),
            std::string::npos)
      << armature;
  EXPECT_NE(RefusalOf(EditedArm("damping", gamma1,
                                "name=\"gamma1\" type=\"hinge\" axis=\"0 0 1\" armature=\"2\" "
                                "damping=\"-0.5\""))
                .find("joint 'gamma1' damping = -0.5: must be ≥ 0 (drive_damping)"),
            std::string::npos);
  EXPECT_NE(RefusalOf(EditedArm("friction", "<joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\"/>",
                                "<joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\" "
                                "frictionloss=\"-0.2\"/>"))
                .find("joint 'q1' frictionloss = -0.2: must be ≥ 0 (link_friction)"),
            std::string::npos);
  const std::string nan = RefusalOf(EditedArm("nan", "<fixed name=\"spring1\" stiffness=\"200\"",
                                              "<fixed name=\"spring1\" stiffness=\"nan\""));
  EXPECT_NE(nan.find("tendon 'spring1' stiffness = nan: must be positive (stiffness)"),
            std::string::npos)
      << nan;
  // MuJoCo refuses a moving body without mass itself, naming it; and a NaN it would read as 0.
  const std::string massless = RefusalOf(EditedArm("mass", "<inertial pos=\"0.5 0 0\" mass=\"1\"",
                                                   "<inertial pos=\"0.5 0 0\" mass=\"-1\""));
  EXPECT_NE(massless.find("mass and inertia of moving bodies"), std::string::npos) << massless;
  EXPECT_NE(massless.find("link1"), std::string::npos) << massless;
  const std::string read_as_zero = RefusalOf(EditedArm(
      "nan_pos", "<inertial pos=\"0.5 0 0\" mass=\"1\"", "<inertial pos=\"nan 0 0\" mass=\"1\""));
  EXPECT_NE(read_as_zero.find("loads with MuJoCo's warning: "), std::string::npos) << read_as_zero;
  EXPECT_NE(read_as_zero.find("NaN"), std::string::npos) << read_as_zero;
}

TEST(ArmModelFile, WhatThePlantDoesNotModelIsRefusedWithTheReason) {
  const std::string q1 = "<joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\"/>";
  const struct {
    std::string name, from, to, says;
  } cases[] = {
      {"link_spring", q1, "<joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\" stiffness=\"5\"/>",
       "joint 'q1' stiffness = 5: a spring on a joint's own angle is not part"},
      {"limited", q1, "<joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\" range=\"-1 1\"/>",
       "joint 'q1' limited = true: limits are not modelled"},
      {"spring_damping", "<fixed name=\"spring1\" stiffness=\"200\" damping=\"0\"",
       "<fixed name=\"spring1\" stiffness=\"200\" damping=\"3\"",
       "tendon 'spring1' damping = 3: damping on a spring is not modelled"},
      {"rotor_mass", "<inertial pos=\"0 0 0\" mass=\"1e-9\" diaginertia=\"1e-12 1e-12 1e-12\"/>",
       "<inertial pos=\"0 0 0\" mass=\"0.5\" diaginertia=\"1e-12 1e-12 1e-12\"/>",
       "body 'rotor1' mass = 0.5: a rotor's body carries a token mass"},
      {"payload_inertia", "mass=\"0\" diaginertia=\"0 0 0\"",
       "mass=\"0\" diaginertia=\"0.1 0.1 0.1\"",
       "body 'payload' inertia = 0.1: the payload is a point mass"},
      {"fluid", "gravity=\"0 0 0\">", "gravity=\"0 0 0\" density=\"1.2\">",
       "option density, viscosity, wind = 1.2, 0: fluid forces are not modelled"},
      {"contacts", "<flag contact=\"disable\"/>", "", "contacts are not modelled"},
      {"asymmetric", "<motor name=\"drive1\" joint=\"gamma1\" gear=\"1\"/>",
       "<motor name=\"drive1\" joint=\"gamma1\" gear=\"1\" ctrlrange=\"-10 12\"/>",
       "actuator 'drive1' ctrlrange = -10 12: a drive's limit is symmetric"},
      {"welded_mass", "<site name=\"tip\" pos=\"0 0 0\" size=\"0.01\"/>",
       "<site name=\"tip\" pos=\"0 0 0\" size=\"0.01\"/><body name=\"tool\"><inertial pos=\"0 0 "
       "0\" mass=\"0.3\" diaginertia=\"0 0 0\"/></body>",
       "body 'tool' mass = 0.3: only the links' bodies"},
  };
  for (const auto& c : cases) {
    const std::string msg = RefusalOf(EditedArm(c.name, c.from, c.to));
    EXPECT_NE(msg.find(c.says), std::string::npos) << c.name << ": " << msg;
    EXPECT_EQ(msg.rfind("model '", 0), 0u) << c.name << ": names the file: " << msg;
  }
}

// A link-side armature of the file is a value of the table: listed, and acting on Y.
TEST(ArmModelFile, ALinkSideArmatureIsListedAndActs) {
  const std::string path =
      EditedArm("link_armature", "<joint name=\"q2\" type=\"hinge\" axis=\"0 0 1\"/>",
                "<joint name=\"q2\" type=\"hinge\" axis=\"0 0 1\" armature=\"0.2\"/>");
  ArmOptions o;
  o.model_path = path;
  ArmPlant with(o), without{ArmOptions()};
  EXPECT_EQ(with.parameters()["link_armature"], (Json{0.0, 0.2}));
  const Eigen::VectorXd p = with.TestMotion(), u = Eigen::VectorXd::Zero(with.nu());
  const TaskResult a = with.Run(p, u), b = without.Run(p, u);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_GT((a.y - b.y).norm(), 1e-3 * b.y.norm());
}

}  // namespace
}  // namespace arm_parameters_test
}  // namespace taskff
