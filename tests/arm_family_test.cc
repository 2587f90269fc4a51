// The arm family (src/plants/arm_structure.h, arm_plant.h, SPEC §10): arms of N links from
// MJCF files the test writes, against an independent integration of their equations
// (tests/arm_family.h), horizontal and vertical; every physical value from the file, the
// scene's overrides visible; files that do not follow the convention refused by name.
#include "tests/arm_family.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "src/io/files.h"
#include "src/plants/arm_plant.h"
#include "src/plants/channel_map_plant.h"
#include "src/plants/mujoco_util.h"
#include "tests/test_util.h"

namespace taskff {
namespace arm_family_test {
namespace {

using arm_family::ArmSpec;
using arm_family::ReferenceChain;
using arm_family::WriteArm;
using testing_util::ErrorOf;

constexpr double kPlantTolerance = 1e-4;  // SPEC §7

std::string Path(const std::string& name) { return ::testing::TempDir() + "taskff_arm_" + name; }

ArmPlant PlantOf(const std::string& file) {
  ArmOptions o;
  o.model_path = file;
  return ArmPlant(o);
}

// A feedforward of a few N m on every drive.
Eigen::VectorXd SomeU(int nu) {
  Eigen::VectorXd u(nu);
  for (int i = 0; i < nu; ++i) u[i] = 4.0 * std::sin(1.7 * i + 0.3);
  return u;
}

double RelativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / b.norm();
}

// The plant's Y of task p against the reference's, for zero and a nonzero U.
void ExpectMatchesReference(const ArmSpec& spec, const std::string& name) {
  const ArmPlant plant = PlantOf(WriteArm(Path(name + ".xml"), spec));
  ReferenceChain ref;
  ref.arm = spec;
  const Eigen::VectorXd p = plant.TestMotion();
  for (const Eigen::VectorXd& u :
       {Eigen::VectorXd(Eigen::VectorXd::Zero(plant.nu())), SomeU(plant.nu())}) {
    ArmPlant run = plant;
    const TaskResult r = run.Run(p, u);
    ASSERT_TRUE(r.ok()) << r.message;
    const Eigen::VectorXd y = ref.Run(plant.Start(p), plant.Goal(p), u, 8);
    const double err = RelativeError(r.y, y);
    std::printf("%s, |U| = %.3g: |Y| = %.6f, |dY|/|Y| = %.3g\n", name.c_str(), u.norm(), y.norm(),
                err);
    EXPECT_LT(err, kPlantTolerance) << name;
  }
}

TEST(ArmFamily, AThreeLinkArmMatchesTheReference) {
  ArmSpec a;
  a.mass = {1.2, 0.8, 0.5};
  a.length = {1.0, 0.8, 0.5};
  a.stiffness = {220, 180, 90};
  a.rotor_inertia = {2.0, 1.5, 0.8};
  a.drive_damping = {0.2, 0.1, 0.0};
  a.link_damping = {0.05, 0.0, 0.1};
  a.payload = 0.3;
  ExpectMatchesReference(a, "three");
  const ArmPlant plant = PlantOf(Path("three.xml"));
  EXPECT_EQ(plant.links(), 3);
  EXPECT_FALSE(plant.gravity());
  EXPECT_EQ(plant.np(), 5);  // q2, q3 at 0 and at T, the shoulder's increment
  EXPECT_EQ(plant.nu(), 18);
  EXPECT_EQ(plant.ny(), 84);
}

TEST(ArmFamily, VerticalArmsOfTwoAndFourLinksMatchTheReference) {
  ArmSpec two;
  two.vertical = true;
  ExpectMatchesReference(two, "vertical2");
  const ArmPlant plant = PlantOf(Path("vertical2.xml"));
  EXPECT_TRUE(plant.gravity());
  EXPECT_EQ(plant.np(), 4);  // q1, q2 at 0 and at T
  ArmSpec four;
  four.vertical = true;
  four.mass = {1.0, 0.8, 0.6, 0.4};
  four.length = {0.8, 0.7, 0.6, 0.5};
  four.stiffness = {300, 250, 200, 150};
  four.rotor_inertia = {2, 1.5, 1.2, 1};
  four.drive_damping = {0, 0, 0, 0};
  four.link_damping = {0, 0, 0, 0};
  ExpectMatchesReference(four, "vertical4");
}

// The non-idealities (SPEC §10), each alone and all together, against the reference:
// Coulomb and viscous friction from the file, the rest from the scene's options.
struct RealArm {
  ArmSpec spec;
  ReferenceChain ref;
  ArmOptions options;
};

void ExpectRealArmMatches(RealArm a, const std::string& name) {
  a.options.model_path = WriteArm(Path(name + ".xml"), a.spec);
  const ArmPlant plant(a.options);
  a.ref.arm = a.spec;
  if (!a.options.physical[ArmValue::kStiffness]
           .empty()) {  // the servo's K̂ is the file's, the arm's the scene's
    a.ref.servo_stiffness = a.spec.stiffness;
    a.ref.arm.stiffness = a.options.physical[ArmValue::kStiffness];
  }
  const Eigen::VectorXd p = plant.TestMotion();
  ArmPlant run = plant;
  const Eigen::VectorXd u = SomeU(plant.nu());
  const TaskResult r = run.Run(p, u);
  ASSERT_TRUE(r.ok()) << r.message;
  const Eigen::VectorXd y = a.ref.Run(plant.Start(p), plant.Goal(p), u, 8);
  ReferenceChain ideal;
  ideal.arm = ArmSpec();  // the same joints, none of the real arm's effects
  ideal.arm.vertical = a.spec.vertical;
  ideal.arm.flex_at = a.spec.flex_at;
  ideal.arm.flex_stiffness = a.spec.flex_stiffness;
  ideal.arm.flex_damping = a.spec.flex_damping;
  ideal.arm.gear_inertia = a.spec.gear_inertia;
  ideal.arm.gear_stiffness = a.spec.gear_stiffness;
  ideal.arm.gear_damping = a.spec.gear_damping;
  const Eigen::VectorXd y_ideal = ideal.Run(plant.Start(p), plant.Goal(p), u, 8);
  const double err = RelativeError(r.y, y), effect = RelativeError(y, y_ideal);
  std::printf("%s: |Y| = %.6f, |dY|/|Y| = %.3g (the effect on Y: %.3g)\n", name.c_str(), y.norm(),
              err, effect);
  EXPECT_LT(err, kPlantTolerance) << name;
  EXPECT_GT(effect, 100 * kPlantTolerance) << name << ": the non-ideality must show in Y";
}

TEST(ArmFamily, FrictionMatchesTheReference) {
  RealArm a;
  a.spec.link_friction = {0.3, 0.3};
  a.spec.rotor_friction = {1.0, 0.8};
  a.spec.drive_damping = {0.5, 0.5};
  a.spec.link_damping = {0.1, 0.05};
  ExpectRealArmMatches(a, "friction");
  a.options.model_path = Path("friction.xml");
  const ArmPlant plant(a.options);
  EXPECT_EQ(plant.physical()[ArmValue::kLinkFriction], (std::vector<double>{0.3, 0.3}));
}

TEST(ArmFamily, TorqueLimitsMatchTheReferenceAndAreReached) {
  RealArm a;
  a.options.physical[ArmValue::kTorqueLimit] = {12, 6};
  a.ref.torque_limit = {12, 6};
  ExpectRealArmMatches(a, "limits");
  a.options.model_path = Path("limits.xml");
  ArmPlant plant(a.options);
  Trajectory record;
  ASSERT_TRUE(plant.Run(plant.TestMotion(), SomeU(plant.nu()), &record).ok());
  double peak = 0;
  for (double tau : record.Column("tau1")) peak = std::max(peak, std::abs(tau));
  EXPECT_DOUBLE_EQ(peak, 12.0);  // the drive saturates, and the record shows it
  // The same limits from the model file (the drives' forcerange): the same Y.
  RealArm from_file;
  from_file.spec.force_limit = {12, 6};
  from_file.options.model_path = WriteArm(Path("forcerange.xml"), from_file.spec);
  ArmPlant limited(from_file.options);
  EXPECT_EQ(limited.physical()[ArmValue::kTorqueLimit], (std::vector<double>{12, 6}));
  ArmPlant run = plant;
  EXPECT_EQ(limited.Run(plant.TestMotion(), SomeU(plant.nu())).y,
            run.Run(plant.TestMotion(), SomeU(plant.nu())).y);
}

TEST(ArmFamily, ADelayMatchesTheReference) {
  RealArm a;
  a.options.physical[ArmValue::kDelay] = {0.0075};
  a.ref.delay = 0.0075;
  ExpectRealArmMatches(a, "delay");
}

// A delay under the time step h: the applied torque between the last step's command and the
// command now, so that Y is continuous in δ from 0 (a delay an identification may fit from
// none) through h.
TEST(ArmFamily, ADelayUnderTheTimeStepMatchesTheReferenceAndYIsContinuousInIt) {
  RealArm a;
  a.options.physical[ArmValue::kDelay] = {0.0015};
  a.ref.delay = 0.0015;
  a.options.model_path = WriteArm(Path("short_delay.xml"), a.spec);
  ArmPlant plant(a.options);
  a.ref.arm = a.spec;
  const Eigen::VectorXd p = plant.TestMotion(), u = SomeU(plant.nu());
  const TaskResult r = plant.Run(p, u);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RelativeError(r.y, a.ref.Run(plant.Start(p), plant.Goal(p), u, 8)), kPlantTolerance);
  const auto y_at = [&](double delay) {
    ArmOptions o = a.options;
    o.physical[ArmValue::kDelay] = {delay};
    ArmPlant at(o);
    return at.Run(p, u).y;
  };
  const double h = plant.timestep();
  const Eigen::VectorXd y0 = y_at(0), yh = y_at(h);
  EXPECT_LT((y_at(1e-9) - y0).norm(), 1e-6 * y0.norm());
  EXPECT_LT((y_at(h * (1 - 1e-9)) - yh).norm(), 1e-6 * yh.norm());
  EXPECT_GT((y_at(0.5 * h) - y0).norm(), 1e-6 * y0.norm());  // and it acts
}

TEST(ArmFamily, AStiffeningSpringMatchesTheReference) {
  RealArm a;
  a.options.physical[ArmValue::kStiffening] = {2e4, 1e4};
  a.ref.stiffening = {2e4, 1e4};
  ExpectRealArmMatches(a, "stiffening");
}

TEST(ArmFamily, AVerticalRealArmWithEverythingMatchesTheReference) {
  RealArm a;
  a.spec.vertical = true;
  a.spec.link_friction = {0.3, 0.3};
  a.spec.rotor_friction = {1.0, 1.0};
  a.spec.drive_damping = {0.5, 0.5};
  a.options.physical[ArmValue::kStiffness] = {
      180, 220};  // the real springs, 10 % off the file's (the servo's)
  a.options.physical[ArmValue::kTorqueLimit] = {25, 12};
  a.ref.torque_limit = {25, 12};
  a.options.physical[ArmValue::kDelay] = {0.005};
  a.ref.delay = 0.005;
  a.options.physical[ArmValue::kStiffening] = {5e3, 5e3};
  a.ref.stiffening = {5e3, 5e3};
  ExpectRealArmMatches(a, "real");
}

TEST(ArmFamily, AVerticalArmHeldAtItsStartStaysThere) {
  // The servo compensates gravity from the nominal model and the rotors start where the
  // springs hold the links: a task from λ to λ with U = 0 is at rest throughout.
  ArmSpec a;
  a.vertical = true;
  ArmPlant plant = PlantOf(WriteArm(Path("hold.xml"), a));
  Eigen::VectorXd p(4);
  p << 0.4, 1.2, 0.4, 1.2;
  const TaskResult r = plant.Run(p, Eigen::VectorXd::Zero(plant.nu()));
  ASSERT_TRUE(r.ok());
  EXPECT_LT(r.y.norm(), 1e-10);
  // Gravity does act: the same arm without its compensation would sag (the spring's
  // static deflection, ĝ/K, is about 0.1 rad at the shoulder).
  const Eigen::VectorXd g = plant.GravityTorque(plant.Start(p));
  EXPECT_GT(std::abs(g[0] / 200), 0.05);
}

TEST(ArmFamily, TheModelFilesValuesAreThePlantsAndAnOverrideIsVisible) {
  // The papers' arm with stiffness 150 and rotor armature 3 in the file: the plant's Y is
  // that of the stock arm with those two values set by the scene (it used to be the stock
  // arm's: the plant wrote its defaults over the file's).
  std::string xml = ReadTextFile(TASKFF_SOURCE_DIR "/models/flexible_arm.xml");
  for (const char* from : {"stiffness=\"200\"", "armature=\"2\""}) {
    const std::string to =
        std::string(from) == "stiffness=\"200\"" ? "stiffness=\"150\"" : "armature=\"3\"";
    for (std::size_t at = xml.find(from); at != std::string::npos; at = xml.find(from))
      xml.replace(at, std::string(from).size(), to);
  }
  const std::string edited = Path("edited.xml");
  std::ofstream(edited) << xml;
  ArmPlant from_file = PlantOf(edited);
  EXPECT_EQ(from_file.physical()[ArmValue::kStiffness], (std::vector<double>{150, 150}));
  EXPECT_EQ(from_file.physical()[ArmValue::kRotorInertia], (std::vector<double>{3, 3}));
  EXPECT_EQ(from_file.parameters()["overridden"], Json::array());
  ArmOptions o;
  o.physical[ArmValue::kStiffness] = {150};
  o.physical[ArmValue::kRotorInertia] = {3};
  ArmPlant overridden(o);
  EXPECT_EQ(overridden.parameters()["overridden"], (Json{"stiffness", "rotor_inertia"}));
  ArmPlant stock;
  const Eigen::VectorXd p = stock.TestMotion(), u = Eigen::VectorXd::Zero(stock.nu());
  const Eigen::VectorXd y = from_file.Run(p, u).y;
  EXPECT_EQ(y, overridden.Run(p, u).y);
  EXPECT_GT((y - stock.Run(p, u).y).norm(), 1e-3 * y.norm());
}

TEST(ArmFamily, AFileThatDoesNotFollowTheConventionIsRefusedNamingWhatIsWrong) {
  ArmSpec a;
  a.mass = {1, 1, 1};
  a.length = a.stiffness = a.rotor_inertia = {1, 1, 1};
  a.drive_damping = a.link_damping = {0, 0, 0};
  std::string good = arm_family::ArmXml(a);
  const auto refusal = [&](const std::string& from, const std::string& to, bool all = true) {
    std::string xml = good;
    EXPECT_NE(xml.find(from), std::string::npos) << from;
    for (std::size_t at = xml.find(from); at != std::string::npos;
         at = all ? xml.find(from, at + to.size()) : std::string::npos)
      xml.replace(at, from.size(), to);
    const std::string file = Path("bad.xml");
    std::ofstream(file) << xml;
    return ErrorOf([&] { PlantOf(file); });
  };
  EXPECT_NE(refusal("name=\"spring3\"", "name=\"springy\"")
                .find("no tendon named 'spring3' (the spring of q3)"),
            std::string::npos);
  EXPECT_NE(refusal("\"gamma2\"", "\"rotor_two\"")  // the joint, its tendon and drive
                .find("no joint named 'gamma2' (the rotor of q2)"),
            std::string::npos);
  EXPECT_NE(refusal("<joint joint=\"gamma1\" coef=\"-1\"/>", "<joint joint=\"gamma1\" coef=\"1\"/>")
                .find("tendon 'spring1' must be the fixed tendon of 'q1' and 'gamma1' with "
                      "coefficients 1 and -1"),
            std::string::npos);
  EXPECT_NE(refusal("joint=\"gamma3\" gear=\"1\"", "joint=\"gamma3\" gear=\"2\"")
                .find("actuator 'drive3' must be a motor of gear 1 on joint 'gamma3'"),
            std::string::npos);
  EXPECT_NE(refusal("stiffness=\"1\" springlength=\"0\"", "stiffness=\"1\" springlength=\"0.1\"")
                .find("has springlength 0.1"),
            std::string::npos);
  EXPECT_NE(refusal("<geom type=\"capsule\" fromto=\"0 0 0 1 0 0\" size=\"0.04\"/>",
                    "<joint name=\"extra\" type=\"hinge\"/><geom type=\"capsule\" fromto=\"0 0 0 "
                    "1 0 0\" size=\"0.04\"/>",
                    /*all=*/false)
                .find("this model has nq = 7"),
            std::string::npos);
  a.payload_body = false;
  const std::string no_payload = WriteArm(Path("no_payload.xml"), a);
  ArmOptions o;
  o.model_path = no_payload;
  o.physical[ArmValue::kPayload] = {0.2};
  EXPECT_NE(ErrorOf([&] { ArmPlant plant(o); }).find("has no body named 'payload'"),
            std::string::npos);
  EXPECT_EQ(PlantOf(no_payload).links(), 3);  // without a payload option, fine
  o = ArmOptions();
  o.model_path = no_payload;
  o.kp = {100, 100};
  EXPECT_EQ(ErrorOf([&] { ArmPlant plant(o); }),
            "option 'kp' = [100.0,100.0]: needs one value for every joint or one per joint (the "
            "model's arm has 3 links)");
}

// A link-side armature (a gear's reflected inertia on the link: MuJoCo adds it to the
// link joint's diagonal of M) from the file and from the scene, against the reference.
TEST(ArmFamily, ALinkSideArmatureMatchesTheReference) {
  ArmSpec a;
  a.link_armature = {0.3, 0.15};
  ExpectMatchesReference(a, "link_armature");
  EXPECT_EQ(PlantOf(Path("link_armature.xml")).physical()[ArmValue::kLinkArmature],
            (std::vector<double>{0.3, 0.15}));
  ArmOptions set;  // the scene's, over a file without one
  set.model_path = WriteArm(Path("no_link_armature.xml"), ArmSpec());
  set.physical[ArmValue::kLinkArmature] = {0.3, 0.15};
  ArmPlant plant(set);
  ReferenceChain ref;
  ref.arm.link_armature = {0.3, 0.15};
  const Eigen::VectorXd p = plant.TestMotion(), u = SomeU(plant.nu());
  const TaskResult r = plant.Run(p, u);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RelativeError(r.y, ref.Run(plant.Start(p), plant.Goal(p), u, 8)), kPlantTolerance);
}

// The motion and output windows and the grids are the plant's options: T = 1 s, 13 knot
// intervals, 8 output samples (NU = 2 · 12, NY = 2 · 2 · 8), against the reference.
TEST(ArmFamily, OtherWindowsAndGridsMatchTheReference) {
  ArmOptions o;
  o.model_path = WriteArm(Path("windows.xml"), ArmSpec());
  o.motion_time = 1.0;
  o.spline_intervals = 13;
  o.samples = 8;
  const ArmPlant plant(o);
  EXPECT_EQ(plant.nu(), 24);
  EXPECT_EQ(plant.ny(), 32);
  ReferenceChain ref;
  ref.T = 1.0;
  ref.Tf = 1.5;
  ref.intervals = 13;
  ref.samples = 8;
  const Eigen::VectorXd p = plant.TestMotion(), u = SomeU(plant.nu());
  ArmPlant run = plant;
  const TaskResult r = run.Run(p, u);
  ASSERT_TRUE(r.ok()) << r.message;
  const double err = RelativeError(r.y, ref.Run(plant.Start(p), plant.Goal(p), u, 8));
  std::printf("T = 1 s, n = 13, L = 8: |dY|/|Y| = %.3g\n", err);
  EXPECT_LT(err, kPlantTolerance);
}

// Passive joints (SPEC §11) against the reference: a flexible link (a hinge with its own
// spring and damper inside link 2), a three-mass drive (a gear between rotor and link on
// joint 1), and both with friction, limits and a delay. Y holds the far-end angles and every
// spring's deflection: NY = 14 · (2N + gears + hinges).
TEST(ArmFamily, PassiveJointsMatchTheReference) {
  ArmSpec flex;
  flex.flex_at = {0, 0.5};
  flex.flex_stiffness = {0, 30};
  flex.flex_damping = {0, 0.03};
  ExpectMatchesReference(flex, "flexlink");
  const ArmPlant flexible = PlantOf(Path("flexlink.xml"));
  EXPECT_EQ(flexible.ny(), 14 * 5);
  EXPECT_EQ(flexible.nu(), 12);
  EXPECT_EQ(flexible.np(), 3);  // the actuated joints' task
  EXPECT_EQ(flexible.physical()[ArmValue::kFlexStiffness], (std::vector<double>{0, 30}));
  EXPECT_EQ(flexible.physical()[ArmValue::kFlexAt], (std::vector<double>{0, 0.5}));

  ArmSpec gear;
  gear.gear_inertia = {0.5, 0};
  gear.gear_stiffness = {400, 0};
  gear.gear_damping = {0.1, 0};
  ExpectMatchesReference(gear, "threemass");
  EXPECT_EQ(PlantOf(Path("threemass.xml")).ny(), 14 * 5);

  ArmSpec both = flex;
  both.gear_inertia = {0.5, 0.3};
  both.gear_stiffness = {400, 300};
  both.link_friction = {0.3, 0.3};
  both.rotor_friction = {1.0, 0.8};
  RealArm real;
  real.spec = both;
  real.options.physical[ArmValue::kTorqueLimit] = {25, 12};
  real.ref.torque_limit = {25, 12};
  real.options.physical[ArmValue::kDelay] = {0.0055};
  real.ref.delay = 0.0055;
  ExpectRealArmMatches(real, "passive_real");
}

// A flexible link's deflection is in Y: a motion that bends it leaves it vibrating after T,
// and the far-end angle is the link's angle plus the deflection.
TEST(ArmFamily, AFlexibleLinksDeflectionIsMeasured) {
  ArmSpec flex;
  flex.flex_at = {0, 0.5};
  flex.flex_stiffness = {0, 30};
  ArmOptions o;
  o.model_path = WriteArm(Path("flexlink_y.xml"), flex);
  ArmPlant plant(o);
  Trajectory motion;
  const TaskResult r = plant.Run(plant.TestMotion(), Eigen::VectorXd::Zero(plant.nu()), &motion);
  ASSERT_TRUE(r.ok()) << r.message;
  const std::size_t flex2 = motion.column("flex2");
  double most = 0;
  for (std::size_t row = 0; row < motion.rows(); ++row)
    most = std::max(most, std::abs(motion.at(row, flex2)));
  EXPECT_GT(most, 1e-3);  // it bends
  const int per_sample = plant.ny() / 14;
  EXPECT_EQ(per_sample, 5);
  const Eigen::VectorXd nu = plant.Goal(plant.TestMotion());
  const std::size_t last = motion.rows() - 1;  // Tf, the last sample
  EXPECT_NEAR(r.y[13 * per_sample + 1],
              motion.at(last, motion.column("q2")) + motion.at(last, flex2) - nu[1], 1e-12);
  EXPECT_NEAR(r.y[13 * per_sample + 4], motion.at(last, flex2), 1e-12);
}

// What the convention refuses of passive joints, naming it.
TEST(ArmFamily, PassiveJointsOffTheConventionAreRefused) {
  ArmSpec flex;
  flex.flex_at = {0, 0.5};
  flex.flex_stiffness = {0, 30};
  const std::string good = arm_family::ArmXml(flex);
  const auto refusal = [&](const std::string& from, const std::string& to) {
    std::string xml = good;
    const std::size_t at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    xml.replace(at, from.size(), to);
    std::ofstream(Path("bad_passive.xml")) << xml;
    return ErrorOf([&] { PlantOf(Path("bad_passive.xml")); });
  };
  EXPECT_NE(refusal("stiffness=\"30\"", "stiffness=\"0\"")
                .find("joint 'flex2' stiffness = 0: must be positive (flex_stiffness)"),
            std::string::npos);
  EXPECT_NE(refusal("<joint name=\"flex2\" type=\"hinge\" axis=\"0 0 1\"",
                    "<joint name=\"flex2\" type=\"hinge\" axis=\"0 1 0\"")
                .find("joint 'flex2' must turn about an axis parallel to q2's"),
            std::string::npos);
  ArmSpec vertical = flex;
  vertical.vertical = true;
  EXPECT_NE(ErrorOf([&] {
              PlantOf(WriteArm(Path("vertical_flex.xml"), vertical));
            }).find("passive joints (flex<i>, gear<i>) on an arm that gravity loads"),
            std::string::npos);
  ArmOptions rigid;
  rigid.model_path = WriteArm(Path("rigid_for_flex.xml"), ArmSpec());
  rigid.physical[ArmValue::kFlexStiffness] = {0, 40};
  EXPECT_NE(ErrorOf([&] { ArmPlant plant(rigid); }).find("the model has no joint 'flex2'"),
            std::string::npos);
}

// A model without the passive joint, measured as the flexible arm measures: its Y re-laid
// in the plant's channels, the hinge's deflection 0, its Jacobian's rows moved alike.
TEST(ArmFamily, ARigidModelIsMeasuredInTheFlexibleArmsChannels) {
  ArmSpec flex;
  flex.flex_at = {0, 0.5};
  flex.flex_stiffness = {0, 30};
  const ArmPlant plant = PlantOf(WriteArm(Path("flex_for_map.xml"), flex));
  const ArmPlant rigid = PlantOf(WriteArm(Path("rigid_for_map.xml"), ArmSpec()));
  EXPECT_EQ(plant.y_channels(),
            (std::vector<std::string>{"theta1", "theta2", "spring1", "spring2", "flex2"}));
  std::unique_ptr<Plant> model = ChannelMapPlant::MeasuredAs(rigid.Clone(), plant);
  ASSERT_EQ(model->ny(), plant.ny());
  const Eigen::VectorXd p = plant.TestMotion(), u = SomeU(plant.nu());
  ArmPlant own = rigid;
  const TaskResult a = own.Run(p, u), b = model->Run(p, u);
  ASSERT_TRUE(a.ok() && b.ok());
  for (int s = 0; s < 14; ++s) {
    EXPECT_EQ(b.y.segment(5 * s, 4), a.y.segment(4 * s, 4)) << "sample " << s;
    EXPECT_EQ(b.y[5 * s + 4], 0.0);
  }
  Eigen::MatrixXd g_model, g_rigid;
  model->Jacobian(p, u, b.y, 1e-4, Differences::kForward, &g_model);
  own.Jacobian(p, u, a.y, 1e-4, Differences::kForward, &g_rigid);
  EXPECT_EQ(g_model.row(5 * 3 + 1), g_rigid.row(4 * 3 + 1));
  EXPECT_EQ(g_model.row(5 * 3 + 4).norm(), 0.0);
  EXPECT_EQ(ChannelMapPlant::MeasuredAs(rigid.Clone(), rigid)->ny(), rigid.ny());  // as it was
  EXPECT_NE(ErrorOf([&] {
              ChannelMapPlant::MeasuredAs(plant.Clone(), rigid);
            }).find("the model measures 'flex2', which the plant does not"),
            std::string::npos);
}

// A model's files: its includes (below its folder, each read in turn) and its assets (below
// the compiler's meshdir, texturedir or assetdir), whichever quotes and blanks around '='; a
// name that only ends in "file", or a value that says "file", names nothing.
TEST(ArmFamily, AModelsFilesAreItsIncludesAndAssetsHoweverQuoted) {
  const std::string d = testing_util::FreshTempDir("taskff_model_files");
  std::filesystem::create_directories(d + "/parts");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(d + "/" + name) << text;
  };
  write("main.xml",
        "<mujoco>\n  <compiler meshdir = 'meshes' texturedir=\"tex\"/>\n"
        "  <include file=\"parts/a.xml\"/>\n  <asset>\n"
        "    <mesh name=\"file\" file = \"link.stl\"/>\n"
        "    <texture name=\"t\" type=\"2d\"\n             file='wood.png'/>\n"
        "    <hfield name=\"h\" nrow=\"2\" ncol=\"2\" size=\"1 1 1 1\" xfile=\"no.png\"/>\n"
        "  </asset>\n</mujoco>\n");
  write("parts/a.xml", "<mujoco><include file=\"b.xml\"/></mujoco>");
  write("b.xml", "<mujoco/>");
  const std::vector<std::string> want = {d + "/main.xml", d + "/parts/a.xml",
                                         d + "/meshes/link.stl", d + "/tex/wood.png", d + "/b.xml"};
  EXPECT_EQ(ModelFiles(d + "/main.xml"), want);
}

}  // namespace
}  // namespace arm_family_test
}  // namespace taskff
