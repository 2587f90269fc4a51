// Tests of the MuJoCo arm plant (src/plants/arm_plant.h) against an independent integration of
// the equations of SPEC §1, written here without MuJoCo.
#include "src/plants/arm_plant.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include "src/numerics/svd.h"
#include "src/plants/arm_modes.h"
#include "tests/arm_reference.h"
#include "tests/test_util.h"

namespace taskff {
namespace arm_plant_test {
namespace {

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// A feedforward of realistic size (torques of a few N m).
Eigen::VectorXd SomeU() {
  return Vec({3.0, -1.5, 5.0, 2.0, -2.5, 4.0, -6.0, 1.0, 2.0, -3.0, 1.5, 0.5});
}

constexpr double kDeg = M_PI / 180;

double RelativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / b.norm();
}

// Tolerance of SPEC §7: no learner result may depend on the difference.
constexpr double kPlantTolerance = 1e-4;

TEST(ArmPlant, ReferenceIntegrationIsConverged) {
  // The reference itself: halving its step changes Y by far less than the tolerance.
  ReferenceArm ref;
  const Eigen::VectorXd p = Vec({60 * kDeg, 105 * kDeg, 70 * kDeg});
  const Eigen::VectorXd y8 = ref.Run(p, SomeU(), 8);
  const Eigen::VectorXd y16 = ref.Run(p, SomeU(), 16);
  EXPECT_LT(RelativeError(y8, y16), 1e-9);
}

TEST(ArmPlant, TestMotionMatchesReferenceWithZeroAndNonzeroU) {
  ArmPlant plant;
  ReferenceArm ref;
  const Eigen::VectorXd p = plant.TestMotion();
  EXPECT_NEAR(p[0], 60 * kDeg, 1e-15);
  for (const Eigen::VectorXd& u : {Eigen::VectorXd(Eigen::VectorXd::Zero(12)), SomeU()}) {
    const TaskResult r = plant.Run(p, u);
    ASSERT_TRUE(r.ok()) << r.message;
    const Eigen::VectorXd y_ref = ref.Run(p, u, 16);
    const double err = RelativeError(r.y, y_ref);
    std::printf("test motion, |U| = %g: |Y| = %.6f, |dY|/|Y| = %.3g\n", u.norm(), y_ref.norm(),
                err);
    EXPECT_LT(err, kPlantTolerance);
  }
}

TEST(ArmPlant, OtherTasksMatchReference) {
  ArmPlant plant;
  ReferenceArm ref;
  const Eigen::VectorXd tasks[] = {Vec({M_PI / 4, 3 * M_PI / 4, -M_PI / 2}), Vec({2.2, 0.9, 1.3})};
  for (const Eigen::VectorXd& p : tasks) {
    const TaskResult r = plant.Run(p, SomeU());
    ASSERT_TRUE(r.ok()) << r.message;
    const double err = RelativeError(r.y, ref.Run(p, SomeU(), 16));
    std::printf("task [%g %g %g]: |dY|/|Y| = %.3g\n", p[0], p[1], p[2], err);
    EXPECT_LT(err, kPlantTolerance);
  }
}

TEST(ArmPlant, OverriddenParametersAndPayloadMatchReference) {
  ArmOptions options;
  options.physical[ArmValue::kStiffness] = {150, 250};
  options.physical[ArmValue::kRotorInertia] = {1.5, 2.5};
  options.physical[ArmValue::kDriveDamping] = {0.5, 1.0};
  options.kp = {80, 120};
  options.kd = {30, 50};
  options.physical[ArmValue::kPayload] = {0.4};
  ArmPlant plant(options);
  ReferenceArm ref;
  ref.K[0] = 150, ref.K[1] = 250;
  ref.J[0] = 1.5, ref.J[1] = 2.5;
  ref.B[0] = 0.5, ref.B[1] = 1.0;
  ref.kp[0] = 80, ref.kp[1] = 120;
  ref.kd[0] = 30, ref.kd[1] = 50;
  ref.mu = 0.4;
  const Eigen::VectorXd p = plant.TestMotion();
  const TaskResult r = plant.Run(p, SomeU());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RelativeError(r.y, ref.Run(p, SomeU(), 16)), kPlantTolerance);
  // And the parameters matter: the default reference is far from this plant.
  EXPECT_GT(RelativeError(r.y, ReferenceArm().Run(p, SomeU(), 4)), 1e-2);
}

TEST(ArmPlant, PayloadAsTaskParameter) {
  ArmOptions options;
  options.payload_is_task_parameter = true;
  options.payload_max = 0.5;
  ArmPlant plant(options);
  ASSERT_EQ(plant.np(), 4);
  ReferenceArm ref;
  ref.mu = 0.3;
  const Eigen::VectorXd p = Vec({1.0, 2.0, -0.5, 0.3});
  const TaskResult r = plant.Run(p, SomeU());
  ASSERT_TRUE(r.ok());
  EXPECT_LT(RelativeError(r.y, ref.Run(p, SomeU(), 16)), kPlantTolerance);
  EXPECT_THROW(plant.Run(Vec({1.0, 2.0, -0.5, 0.6}), SomeU()), std::invalid_argument);
}

TEST(ArmPlant, IntegratorAccuracyTable) {
  // Why the default is RK4 at h = 1/364: the error against the reference at each
  // integrator and step (printed for the README), for the test motion with U ≠ 0.
  ReferenceArm ref;
  const Eigen::VectorXd p = ArmPlant().TestMotion();
  const Eigen::VectorXd y_ref = ref.Run(p, SomeU(), 16);
  struct Case {
    const char* integrator;
    double max_timestep;
    double error = 0;
  } cases[] = {{"RK4", 1.0 / 182},   {"RK4", 1.0 / 364},    {"RK4", 1.0 / 728},
               {"Euler", 1.0 / 364}, {"Euler", 1.0 / 2912}, {"implicit", 1.0 / 364}};
  for (Case& c : cases) {
    ArmOptions options;
    options.integrator = c.integrator;
    options.max_timestep = c.max_timestep;
    ArmPlant plant(options);
    c.error = RelativeError(plant.Run(p, SomeU()).y, y_ref);
    std::printf("%-8s h = 1/%-5.0f |dY|/|Y| = %.2e\n", c.integrator, 1 / plant.timestep(), c.error);
  }
  EXPECT_LT(cases[1].error, 1e-6);                  // the default: two orders below SPEC §7
  EXPECT_LT(cases[2].error, cases[1].error / 8);    // fourth order: halving h gains ~16×
  EXPECT_GT(cases[3].error, 100 * cases[1].error);  // Euler at the same step: far worse
}

TEST(ArmPlant, StepLandsOnKnotsAndSamples) {
  ArmPlant plant;
  EXPECT_NEAR(plant.timestep(), 1.0 / 364, 1e-15);
  EXPECT_EQ(plant.steps(), 728);
  ASSERT_EQ(plant.sample_steps().size(), 14u);
  EXPECT_EQ(plant.sample_steps().front(), 546);  // t = T
  EXPECT_EQ(plant.sample_steps().back(), 728);   // t = Tf
  ArmOptions coarse;
  coarse.max_timestep = 0.01;
  EXPECT_NEAR(ArmPlant(coarse).timestep(), 1.0 / 182, 1e-15);
}

TEST(ArmPlant, LowestModePeriods) {
  ArmPlant plant;
  // SPEC §1: about 1.11 at elbow 3π/4 ("about 1" in [S 6.4]), about 1.46 at π/4.
  const std::vector<double> at_135 = ModalPeriods(plant, 3 * M_PI / 4);
  const std::vector<double> at_45 = ModalPeriods(plant, M_PI / 4);
  std::printf("lowest-mode period: %.4f at 3pi/4, %.4f at pi/4\n", at_135[0], at_45[0]);
  EXPECT_NEAR(at_135[0], 1.11, 0.01);
  EXPECT_NEAR(at_45[0], 1.46, 0.01);
  EXPECT_EQ(at_135.size(), 4u);
}

TEST(ArmPlant, JacobianWithRespectToUHasRankEight) {
  ArmPlant plant;
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd u0 = SomeU() * 0.1;
  const double h = 1e-3;
  Eigen::MatrixXd G(plant.ny(), plant.nu());
  for (int j = 0; j < plant.nu(); ++j) {
    Eigen::VectorXd up = u0, um = u0;
    up[j] += h;
    um[j] -= h;
    G.col(j) = (plant.Run(p, up).y - plant.Run(p, um).y) / (2 * h);
  }
  const Eigen::VectorXd sv = SingularValues(G);
  std::printf("singular values of dY/dU:");
  for (int i = 0; i < sv.size(); ++i) std::printf(" %.3g", sv[i]);
  std::printf("\n");
  // Y depends on the 8-dimensional state at T only: 8 singular values from about 1e-2
  // down to 1e-5, then a gap to finite-difference noise.
  EXPECT_GT(sv[0], 1e-3);
  EXPECT_LT(sv[0], 1e-1);
  EXPECT_GT(sv[7], 1e-6);
  EXPECT_LT(sv[8], 1e-3 * sv[7]);
}

// The Jacobian by differences, made of full runs of Run(): the reference.
Eigen::MatrixXd JacobianOfRuns(ArmPlant* plant, const Eigen::VectorXd& p, const Eigen::VectorXd& u,
                               double h, bool central) {
  const Eigen::VectorXd y = plant->Run(p, u).y;
  Eigen::MatrixXd g(plant->ny(), plant->nu());
  for (int j = 0; j < plant->nu(); ++j) {
    Eigen::VectorXd up = u, um = u;
    up[j] += h;
    um[j] -= h;
    g.col(j) = central ? Eigen::VectorXd((plant->Run(p, up).y - plant->Run(p, um).y) / (2 * h))
                       : Eigen::VectorXd((plant->Run(p, up).y - y) / h);
  }
  return g;
}

// A feedforward of every weight at its own size, 2 sin(1.7 i + 0.3).
Eigen::VectorXd WavyU(int nu) {
  Eigen::VectorXd u(nu);
  for (int i = 0; i < nu; ++i) u[i] = 2.0 * std::sin(1.7 * i + 0.3);
  return u;
}

// A perturbed run begins at the knot its weight acts after, from the state the run at U
// saved there: the same numbers as full runs, bit for bit, on every kind of arm.
// An arm of each kind: the papers', vertical, three links, the payload a task parameter,
// cubic splines, friction and stiffening; a Jacobian's test adds what it needs.
struct JacobianCase {
  const char* what;
  ArmOptions options;
  double tolerance = 1e-3;
};
std::vector<JacobianCase> ArmKinds(std::size_t count) {
  std::vector<JacobianCase> cases(count);
  cases[0].what = "the papers' arm";
  cases[1].what = "a vertical arm (gravity compensated)";
  cases[1].options.model_path = TASKFF_SOURCE_DIR "/models/arm2_vertical.xml";
  cases[2].what = "three links";
  cases[2].options.model_path = TASKFF_SOURCE_DIR "/models/arm3.xml";
  cases[3].what = "payload a task parameter";
  cases[3].options.payload_is_task_parameter = true;
  cases[4].what = "cubic splines";
  cases[4].options.spline_degree = 3;
  cases[5].what = "friction and stiffening";
  cases[5].options.physical[ArmValue::kLinkFriction] = {0.2};
  cases[5].options.physical[ArmValue::kRotorFriction] = {0.1};
  cases[5].options.physical[ArmValue::kStiffening] = {400};
  return cases;
}

TEST(ArmPlant, JacobianFromTheKnotsEqualsFullRunsBitForBit) {
  std::vector<JacobianCase> cases = ArmKinds(7);
  cases[5].what = "friction, stiffening and drive limits";
  cases[5].options.physical[ArmValue::kTorqueLimit] = {8, 4};
  cases[6].what = "a delay (the commanded torques restored at the knot) and a flexible link";
  cases[6].options.model_path = TASKFF_SOURCE_DIR "/models/arm2_flexlink.xml";
  cases[6].options.physical[ArmValue::kDelay] = {0.0075};
  cases[6].options.physical[ArmValue::kTorqueLimit] = {8, 4};
  for (const JacobianCase& c : cases) {
    SCOPED_TRACE(c.what);
    ArmPlant plant(c.options);
    const Eigen::VectorXd p = plant.TestMotion(), u = WavyU(plant.nu());
    for (const bool central : {false, true}) {
      const Eigen::MatrixXd want = JacobianOfRuns(&plant, p, u, 1e-3, central);
      const Eigen::VectorXd y = plant.Run(p, u).y;
      Eigen::MatrixXd got;
      const double runs = plant.Jacobian(
          p, u, y, 1e-3, central ? Differences::kCentral : Differences::kForward, &got);
      ASSERT_EQ(got.rows(), want.rows());
      ASSERT_EQ(got.cols(), want.cols());
      EXPECT_EQ((got - want).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_LT(runs, (central ? 2.0 : 1.0) * plant.nu());
      EXPECT_GT(runs, 0.5 * (central ? 2.0 : 1.0) * plant.nu());
    }
  }
}

// What the papers' arm saves: the hat of u(τ_k) acts from τ_(k-1) on, so its run takes
// 1 − (k − 1)/7 · 1.5/2 of the steps; one more run when the last run was not at (p, U).
TEST(ArmPlant, JacobianCountsTheStepsItTakesAndRunsAtUWhenTheLastRunWasElsewhere) {
  ArmPlant plant;
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd u = SomeU() * 0.1;
  const Eigen::VectorXd y = plant.Run(p, u).y;
  double expected = 0;
  for (int k = 0; k < 6; ++k) expected += 2 * (1.0 - k / 7.0 * 1.5 / 2.0);
  Eigen::MatrixXd g;
  EXPECT_NEAR(plant.Jacobian(p, u, y, 1e-3, Differences::kForward, &g), expected, 1e-12);
  plant.Run(p, u * 2.0);  // elsewhere: the states saved are of another U
  Eigen::MatrixXd again;
  EXPECT_NEAR(plant.Jacobian(p, u, y, 1e-3, Differences::kForward, &again), expected + 1, 1e-12);
  EXPECT_EQ((again - g).cwiseAbs().maxCoeff(), 0.0);
  // With a delay the commanded history is restored with the state: the same count.
  ArmOptions delayed;
  delayed.physical[ArmValue::kDelay] = {0.01};
  ArmPlant late(delayed);
  const Eigen::VectorXd y_late = late.Run(p, u).y;
  EXPECT_NEAR(late.Jacobian(p, u, y_late, 1e-3, Differences::kForward, &g), expected, 1e-12);
  EXPECT_EQ((g - JacobianOfRuns(&late, p, u, 1e-3, false)).cwiseAbs().maxCoeff(), 0.0);
  // Bad input is refused as Run refuses it.
  EXPECT_THROW(plant.Jacobian(p, u, y, 0.0, Differences::kForward, &g), std::invalid_argument);
  EXPECT_THROW(plant.Jacobian(p, u, y.head(3), 1e-3, Differences::kForward, &g),
               std::invalid_argument);
}

// The tangent equations' Jacobian against central differences of full runs (whose own error
// at a step of 1e-4 is below 1e-7 of it), on every kind of arm it solves: within 1e-3 where
// the dynamics are smooth (measured: 3e-6 to 4e-5; 5e-4 with a delay, friction and a
// flexible link). A drive's limit is a kink, where A jumps within a step and the tangent's A
// at the step's ends is first-order: within 2e-2 there (measured 7.2e-3), and about half of
// it at half the step. A delay shorter than a step is forward differences, bit for bit. It
// costs the run once more and 1 + N + 2·nv evaluations of the dynamics a step, where a run
// makes four.
TEST(ArmPlant, TangentJacobianAgreesWithDifferencesOfRuns) {
  std::vector<JacobianCase> cases = ArmKinds(11);
  cases[6].what = "a flexible link (a passive hinge)";
  cases[6].options.model_path = TASKFF_SOURCE_DIR "/models/arm2_flexlink.xml";
  cases[7].what = "drive limits";
  cases[7].options.physical[ArmValue::kTorqueLimit] = {8, 4};
  cases[7].tolerance = 2e-2;
  cases[8] = cases[7];
  cases[8].what = "drive limits, half the step";
  cases[8].options.max_timestep = ArmPlant().timestep() / 2;
  cases[9].what = "a delay of 7.5 ms";
  cases[9].options.physical[ArmValue::kDelay] = {0.0075};
  cases[10].what = "a delay, friction and a flexible link";
  cases[10].options.model_path = TASKFF_SOURCE_DIR "/models/arm2_flexlink.xml";
  cases[10].options.physical[ArmValue::kDelay] = {0.0075};
  cases[10].options.physical[ArmValue::kLinkFriction] = {0.2};
  cases[10].options.physical[ArmValue::kRotorFriction] = {0.1};
  std::vector<double> errors;
  for (const JacobianCase& c : cases) {
    SCOPED_TRACE(c.what);
    ArmPlant plant(c.options);
    const Eigen::VectorXd p = plant.TestMotion(), u = WavyU(plant.nu());
    const Eigen::MatrixXd want = JacobianOfRuns(&plant, p, u, 1e-4, true);
    const Eigen::VectorXd y = plant.Run(p, u).y;
    Eigen::MatrixXd got;
    const double runs = plant.Jacobian(p, u, y, 1e-3, Differences::kTangent, &got);
    errors.push_back((got - want).norm() / want.norm());
    std::printf("  %-45s relative error %.2e\n", c.what, errors.back());
    EXPECT_LT(errors.back(), c.tolerance);
    const int nv = plant.model().nv;
    EXPECT_NEAR(runs,
                1.0 + (plant.steps() + 1.0) * (1 + plant.links() + 2 * nv) / (4.0 * plant.steps()),
                1e-12);
    // The knots' states it saved serve a difference Jacobian at the same U.
    Eigen::MatrixXd forward;
    EXPECT_LT(plant.Jacobian(p, u, y, 1e-3, Differences::kForward, &forward), plant.nu());
    EXPECT_EQ((forward - JacobianOfRuns(&plant, p, u, 1e-3, false)).cwiseAbs().maxCoeff(), 0.0);
  }
  EXPECT_LT(errors[8], 0.6 * errors[7]);  // first order in the step: the kinks'
  ArmOptions delayed;  // shorter than a step: the servo blends the command made now
  delayed.physical[ArmValue::kDelay] = {0.5 * ArmPlant().timestep()};
  ArmPlant late(delayed);
  const Eigen::VectorXd p = late.TestMotion(), u = SomeU() * 0.1;
  const Eigen::VectorXd y = late.Run(p, u).y;
  Eigen::MatrixXd g;
  late.Jacobian(p, u, y, 1e-3, Differences::kTangent, &g);
  EXPECT_EQ((g - JacobianOfRuns(&late, p, u, 1e-3, false)).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ArmPlant, CloneGivesIdenticalResultsOnOtherThreads) {
  ArmPlant plant;
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd y = plant.Run(p, SomeU()).y;
  std::unique_ptr<Plant> a = plant.Clone();
  std::unique_ptr<Plant> b = plant.Clone();
  Eigen::VectorXd ya, yb;
  // Different tasks at the same time on two threads: the servo context must not leak.
  std::thread ta([&] {
    for (int i = 0; i < 20; ++i) ya = a->Run(p, SomeU()).y;
  });
  std::thread tb([&] {
    for (int i = 0; i < 20; ++i) yb = b->Run(Vec({2.0, 1.0, -1.0}), -SomeU()).y;
  });
  ta.join();
  tb.join();
  EXPECT_EQ(ya, y);  // bit-identical
  EXPECT_EQ(yb, plant.Run(Vec({2.0, 1.0, -1.0}), -SomeU()).y);
}

// The model is read, never written, while running: clones share it (a clone copies its
// mjData only), and with the payload a task parameter each clone has its own, whose mass
// each run sets; two clones of different payloads on two threads give what one gives alone.
TEST(ArmPlant, ClonesShareOneModelAndCopyOnlyTheirData) {
  ArmPlant plant;
  const std::unique_ptr<Plant> clone = plant.Clone();
  EXPECT_EQ(&dynamic_cast<const ArmPlant&>(*clone).model(), &plant.model());
  ArmOptions options;
  options.payload_is_task_parameter = true;
  ArmPlant loaded(options);
  const std::unique_ptr<Plant> a = loaded.Clone(), b = loaded.Clone();
  EXPECT_NE(&dynamic_cast<const ArmPlant&>(*a).model(), &loaded.model());
  const Eigen::VectorXd light = Vec({1.0, 1.8, 1.2, 0.0}), heavy = Vec({1.0, 1.8, 1.2, 0.4});
  const Eigen::VectorXd y_light = loaded.Run(light, SomeU()).y,
                        y_heavy = loaded.Run(heavy, SomeU()).y;
  ASSERT_NE(y_light, y_heavy);
  Eigen::VectorXd ya, yb;
  std::thread ta([&] {
    for (int i = 0; i < 10; ++i) ya = a->Run(light, SomeU()).y;
  });
  std::thread tb([&] {
    for (int i = 0; i < 10; ++i) yb = b->Run(heavy, SomeU()).y;
  });
  ta.join();
  tb.join();
  EXPECT_EQ(ya, y_light);
  EXPECT_EQ(yb, y_heavy);
}

TEST(ArmPlant, TrajectoryRecordsTheMotion) {
  ArmPlant plant;
  Trajectory traj;
  const Eigen::VectorXd p = plant.TestMotion();
  const TaskResult r = plant.Run(p, SomeU(), &traj);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(traj.rows(), 729u);
  const std::size_t t = traj.column("t"), q1 = traj.column("q1"), q2 = traj.column("q2");
  const std::size_t g2 = traj.column("gamma2"), qd2 = traj.column("qd2"), u1 = traj.column("u1");
  EXPECT_EQ(traj.at(0, t), 0.0);
  EXPECT_NEAR(traj.at(728, t), 2.0, 1e-12);
  EXPECT_EQ(traj.at(0, q2), p[0]);
  EXPECT_NEAR(traj.at(728, qd2), p[1], 1e-15);
  // u at the first knot (step 78 = T/7) equals U[0]; zero at 0 and after T.
  EXPECT_NEAR(traj.at(78, u1), SomeU()[0], 1e-12);
  EXPECT_EQ(traj.at(0, u1), 0.0);
  EXPECT_EQ(traj.at(600, u1), 0.0);
  // The recorded final state is the one Y was taken from.
  EXPECT_NEAR(traj.at(728, q1) - p[2], r.y[52], 1e-15);
  EXPECT_NEAR(traj.at(728, q2) - traj.at(728, g2), r.y[55], 1e-15);
}

TEST(ArmPlant, OtherSplineDegrees) {
  for (int degree : {0, 3}) {
    ArmOptions options;
    options.spline_degree = degree;
    ArmPlant plant(options);
    EXPECT_EQ(plant.nu(), degree == 0 ? 14 : 16);
    const TaskResult zero = plant.Run(plant.TestMotion(), Eigen::VectorXd::Zero(plant.nu()));
    const TaskResult some = plant.Run(plant.TestMotion(), Eigen::VectorXd::Ones(plant.nu()));
    ASSERT_TRUE(zero.ok() && some.ok());
    // Zero feedforward is the same motion whatever the basis.
    EXPECT_EQ(zero.y, ArmPlant().Run(plant.TestMotion(), Eigen::VectorXd::Zero(12)).y);
    EXPECT_GT((some.y - zero.y).norm(), 1e-3);
  }
}

TEST(ArmPlant, MeasurementNoiseIsSeededAndOfTheRightSize) {
  ArmPlant clean;
  const Eigen::VectorXd y0 = clean.Run(clean.TestMotion(), SomeU()).y;
  ArmPlant a, b;
  a.SetMeasurementNoise(1e-3, 7);
  b.SetMeasurementNoise(1e-3, 7);
  Eigen::VectorXd sum_sq = Eigen::VectorXd::Zero(y0.size());
  const int runs = 40;
  for (int i = 0; i < runs; ++i) {
    const Eigen::VectorXd ya = a.Run(a.TestMotion(), SomeU()).y;
    EXPECT_EQ(ya, b.Run(b.TestMotion(), SomeU()).y);
    sum_sq += (ya - y0).cwiseAbs2();
  }
  const double rms = std::sqrt(sum_sq.sum() / (runs * y0.size()));
  EXPECT_NEAR(rms, 1e-3, 1e-4);  // 2240 samples: the rms is within 3 % with certainty
}

// ---- Bad input -------------------------------------------------------------------

using testing_util::ErrorOf;

TEST(ArmPlantBadInput, WrongSizesAndNonFiniteValues) {
  ArmPlant plant;
  const Eigen::VectorXd p = plant.TestMotion();
  EXPECT_EQ(ErrorOf([&] { plant.Run(p, Eigen::VectorXd::Zero(11)); }),
            "arm: feedforward U: expected 12 values, got 11");
  EXPECT_EQ(ErrorOf([&] {
              plant.Run(Vec({1, 2}), SomeU());
            }),
            "arm: task parameters p: expected 3 values, got 2");
  Eigen::VectorXd u = SomeU();
  u[4] = NAN;
  EXPECT_EQ(ErrorOf([&] { plant.Run(p, u); }), "arm: feedforward U[5] = nan is not finite");
  u[4] = INFINITY;
  EXPECT_EQ(ErrorOf([&] { plant.Run(p, u); }), "arm: feedforward U[5] = inf is not finite");
}

TEST(ArmPlantBadInput, TaskOutsideTheBox) {
  ArmPlant plant;
  const std::string msg = ErrorOf([&] { plant.Run(Vec({1.0, 2.5, 0.0}), SomeU()); });
  EXPECT_NE(msg.find("p2 (elbow goal) = 2.5 is outside the task box"), std::string::npos) << msg;
  plant.set_allow_extrapolation(true);
  EXPECT_TRUE(plant.Run(Vec({1.0, 2.5, 0.0}), SomeU()).ok());
}

TEST(ArmPlantBadInput, DivergingSimulationIsAFailedTask) {
  ArmPlant plant;
  const TaskResult r = plant.Run(plant.TestMotion(), Eigen::VectorXd::Constant(12, 1e300));
  EXPECT_EQ(r.status, TaskStatus::kDiverged);
  // The warning named is the one MuJoCo's text is about.
  EXPECT_EQ(r.message.rfind("MuJoCo warning BADCTRL: ", 0), 0u) << r.message;
  EXPECT_NE(r.message.find("in CTRL"), std::string::npos) << r.message;
  std::printf("diverged: %s\n", r.message.c_str());
  EXPECT_TRUE(r.y.array().isNaN().all());
  // The plant is usable afterwards, with the same numbers as a fresh one.
  EXPECT_EQ(plant.Run(plant.TestMotion(), SomeU()).y,
            ArmPlant().Run(plant.TestMotion(), SomeU()).y);
}

TEST(ArmPlantBadInput, MissingBrokenOrWrongModelFile) {
  ArmOptions options;
  options.model_path = "/nonexistent/arm.xml";
  EXPECT_EQ(ErrorOf([&] { ArmPlant plant(options); }),
            "model file '/nonexistent/arm.xml' cannot be opened");

  const std::string broken = ::testing::TempDir() + "broken_arm.xml";
  std::ofstream(broken) << "<mujoco><worldbody><body name='a'><joint type='hinge'/>"
                           "<geom type='sphere' size='0.1'/></body></worldbody";
  options.model_path = broken;
  std::string msg = ErrorOf([&] { ArmPlant plant(options); });
  EXPECT_NE(msg.find("model file '" + broken + "' failed to load: "), std::string::npos) << msg;
  EXPECT_NE(msg.find("XML"), std::string::npos) << msg;  // MuJoCo's own message

  const std::string wrong = ::testing::TempDir() + "wrong_arm.xml";
  std::ofstream(wrong) << "<mujoco><worldbody><body name='a'><joint name='q1' type='hinge'/>"
                          "<geom type='sphere' size='0.1'/></body></worldbody></mujoco>";
  options.model_path = wrong;
  msg = ErrorOf([&] { ArmPlant plant(options); });
  EXPECT_EQ(msg, "model '" + wrong +
                     "': no joint named 'gamma1' (the rotor of q1): an arm's elements are named "
                     "q<i>, gamma<i>, spring<i> and drive<i> (docs/plant.md, Bring your own arm)");
}

TEST(ArmPlantBadInput, InvalidOptionsNameTheOption) {
  ArmOptions options;
  options.physical[ArmValue::kStiffness] = {200, -1};
  EXPECT_EQ(ErrorOf([&] { ArmPlant plant(options); }),
            "arm options: stiffness must be positive, got [200, -1]");
  options = ArmOptions();
  options.integrator = "RK5";
  EXPECT_EQ(ErrorOf([&] { ArmPlant plant(options); }),
            "arm options: integrator must be RK4, Euler or implicit, got 'RK5'");
  options = ArmOptions();
  options.spline_degree = 5;
  EXPECT_EQ(ErrorOf([&] { ArmPlant plant(options); }),
            "arm options: spline_degree must be 0, 1, 2 or 3, got 5");
}

}  // namespace
}  // namespace arm_plant_test
}  // namespace taskff
