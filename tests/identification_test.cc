// Identification of the arm's physical parameters from its runs (src/plants/identification.h),
// against a perturbed arm whose values are known.
#include "src/plants/identification.h"

#include <gtest/gtest.h>

#include "src/numerics/random.h"
#include "src/plants/arm_plant.h"
#include "tests/test_util.h"

namespace taskff {
namespace identification_test {
namespace {

using testing_util::ErrorOf;

const std::vector<std::string> kParameters = {"stiffness", "rotor_inertia", "drive_damping",
                                              "payload"};

// `count` runs of `plant` at random tasks of its box and random U (|U_i| ≤ 2 N·m).
std::vector<MeasuredRun> RandomRuns(Plant* plant, int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<MeasuredRun> runs;
  const TaskBox& box = plant->task_box();
  for (int i = 0; i < count; ++i) {
    MeasuredRun r{Eigen::VectorXd(plant->np()), Eigen::VectorXd(plant->nu()), {}};
    for (int a = 0; a < plant->np(); ++a) r.p[a] = rng.Uniform(box.lower()[a], box.upper()[a]);
    for (int k = 0; k < plant->nu(); ++k) r.u[k] = rng.Uniform(-2, 2);
    r.y = plant->Run(r.p, r.u).y;
    runs.push_back(r);
  }
  return runs;
}

TEST(Identification, RecoversTheParametersOfAPerturbedArmFromItsRuns) {
  ArmOptions truth;  // the papers' arm (K = 200, J = 2, B = 0) carrying 0.3 kg
  truth.physical[ArmValue::kPayload] = {0.3};
  ArmPlant arm(truth);
  ArmOptions wrong;  // the model: every parameter 25 % off, no payload, damping where none is
  wrong.physical[ArmValue::kStiffness] = {150};
  wrong.physical[ArmValue::kRotorInertia] = {2.5};
  wrong.physical[ArmValue::kDriveDamping] = {0.5};
  wrong.physical[ArmValue::kPayload] = {0.0};
  const ArmPlant model(wrong);
  IdentificationOptions o;
  o.parameters = kParameters;
  o.threads = 2;
  const Identification id =
      Identify(model, StartValues(model, o.parameters), RandomRuns(&arm, 12, 5), o);
  ASSERT_EQ(id.names, (std::vector<std::string>{"stiffness[1]", "stiffness[2]", "rotor_inertia[1]",
                                                "rotor_inertia[2]", "drive_damping[1]",
                                                "drive_damping[2]", "payload"}));
  const Eigen::VectorXd known = (Eigen::VectorXd(7) << 200, 200, 2, 2, 0, 0, 0.3).finished();
  EXPECT_EQ(id.start, (Eigen::VectorXd(7) << 150, 150, 2.5, 2.5, 0.5, 0.5, 0).finished());
  for (int k = 0; k < 7; ++k) {
    EXPECT_NEAR(id.value[k], known[k], 1e-4 * std::max(1.0, known[k]))
        << id.names[k] << " " << id.ToJson();
  }
  EXPECT_LT(id.cost, 1e-12 * id.cost_start) << id.ToJson();
  EXPECT_GT(id.runs, 12 * 8);  // at least one Jacobian (8 evaluations of 12 runs)
  // The estimates as the model takes them: its variant reproduces the arm's runs.
  const std::unique_ptr<Plant> identified = model.WithParameters(id.values);
  for (const MeasuredRun& r : RandomRuns(&arm, 3, 9))
    EXPECT_LT((identified->Run(r.p, r.u).y - r.y).norm(), 1e-5 * r.y.norm());
}

// A value at its upper bound (a delay's, 0.1 s) is differenced backward: the forward point
// is no arm, and the fit went on from there (it stopped, its Jacobian not a number, before).
TEST(Identification, AValueAtItsUpperBoundIsDifferencedBackward) {
  ArmOptions truth;
  truth.physical[ArmValue::kDelay] = {0.08};
  ArmPlant arm(truth);
  ArmOptions at_bound;
  at_bound.physical[ArmValue::kDelay] = {ArmOptions::kMaxDelay};
  const ArmPlant model(at_bound);
  IdentificationOptions o;
  o.parameters = {"delay"};
  const Identification id =
      Identify(model, StartValues(model, o.parameters), RandomRuns(&arm, 4, 11), o);
  EXPECT_NE(id.stopped_by, "no_linearization") << id.ToJson();
  EXPECT_NEAR(id.value[0], 0.08, 1e-4) << id.ToJson();
}

TEST(Identification, RefusesWhatItCannotIdentifyNamingIt) {
  const ArmPlant model;
  EXPECT_EQ(ErrorOf([&] { StartValues(model, {"stiffnes"}); }),
            "identification: parameter 'stiffnes': the model (plant 'arm') has no such value");
  IdentificationOptions o;
  o.parameters = {"stiffness"};
  EXPECT_EQ(ErrorOf([&] { Identify(model, StartValues(model, o.parameters), {}, o); }),
            "identification: no runs to identify from");
  EXPECT_NE(ErrorOf([&] {
              model.WithParameters(Json{{"stiffness", -1}});
            }).find("stiffness"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              model.WithParameters(Json{{"kp", 1}});
            }).find("'kp'"),
            std::string::npos);
}

}  // namespace
}  // namespace identification_test
}  // namespace taskff
