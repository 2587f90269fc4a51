// identified_model: identifies a wrong model of the arm from the runs it is shown and plans
// on it; the plan on the identified model is the plant's own optimum.
#include "learners/identified_model.h"

#include <gtest/gtest.h>

#include "src/numerics/random.h"
#include "src/plants/arm_plant.h"
#include "tests/test_util.h"

namespace taskff {
namespace identified_model_test {
namespace {

using testing_util::ErrorOf;

// The papers' arm's learner context with a wrong model: stiffness 150 (200), rotor inertia
// 2.5 (2), drive damping 0.5 (0); the model's runs counted.
LearnerContext WrongModel(const ArmPlant& arm) {
  ArmOptions wrong;
  wrong.physical[ArmValue::kStiffness] = {150};
  wrong.physical[ArmValue::kRotorInertia] = {2.5};
  wrong.physical[ArmValue::kDriveDamping] = {0.5};
  wrong.physical[ArmValue::kPayload] = {0.0};
  LearnerContext c = LearnerContext::ForPlant(arm);
  c.SetModel(ArmPlant(wrong), "wrong arm");
  c.threads = 2;
  return c;
}

TEST(IdentifiedModel, IdentifiesTheArmFromTwoRunsAndPlansItsOptimum) {
  ArmPlant arm;
  IdentifiedModel learner(Json::object(), WrongModel(arm));
  Rng rng(3);
  const TaskBox& box = arm.task_box();
  const auto random_task = [&] {
    Eigen::VectorXd p(arm.np());
    for (int a = 0; a < arm.np(); ++a) p[a] = rng.Uniform(box.lower()[a], box.upper()[a]);
    return p;
  };
  // Any U the learner is shown identifies the arm: two runs at random inputs.
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd p = random_task();
    Eigen::VectorXd u(arm.nu());
    for (int i = 0; i < arm.nu(); ++i) u[i] = rng.Uniform(-2, 2);
    const TaskResult r = arm.Run(p, u);
    EXPECT_EQ(learner.Observe(p, u, r), Outcome::kUpdated);
    learner.Explore(TaskRecord{p, u, r}, nullptr);  // as the loop: the identification
  }
  const Json& v = learner.values();
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(v.at("stiffness")[i].get<double>(), 200, 1e-6) << v;
    EXPECT_NEAR(v.at("rotor_inertia")[i].get<double>(), 2, 1e-8) << v;
    EXPECT_NEAR(v.at("drive_damping")[i].get<double>(), 0, 1e-8) << v;
  }
  EXPECT_NEAR(v.at("payload").get<double>(), 0, 1e-8) << v;
  EXPECT_EQ(learner.Report().at("identifications"), 2);
  // Its plan for a new task is the plant's optimum: R far above the wrong model's.
  const Eigen::VectorXd p = random_task();
  const double zero = arm.Run(p, Eigen::VectorXd::Zero(arm.nu())).y.norm();
  const Eigen::VectorXd plan = learner.Predict(p);
  EXPECT_GT(zero / arm.Run(p, plan).y.norm(), 50);
  // None of it was a run of the plant: the identifications' and the plan's runs are the
  // model's, counted by it.
  const long identification = learner.Report().at("identification_runs").get<long>();
  EXPECT_GT(identification, 2 * 8);  // a Jacobian of each identification at least
  EXPECT_GT(learner.OfflineRuns(), identification + arm.nu());
  // Its state restores to the same values and plan.
  IdentifiedModel restored(Json::object(), WrongModel(arm));
  restored.LoadState(learner.SaveState());
  EXPECT_EQ(restored.SaveState(), learner.SaveState());
  EXPECT_EQ(restored.Predict(p), plan);
  // A state read from disk is checked before it is believed.
  Json bad = learner.SaveState();
  bad["state"]["values"].erase("payload");
  EXPECT_NE(ErrorOf([&] { restored.LoadState(bad); }).find("values: not one value of each of"),
            std::string::npos);
  bad = learner.SaveState();
  bad["state"]["values"]["stiffness"] = {-1, 200};
  EXPECT_NE(ErrorOf([&] { restored.LoadState(bad); }).find("stiffness"), std::string::npos);
  bad = learner.SaveState();
  bad["state"]["tasks"] = -3;
  EXPECT_NE(ErrorOf([&] { restored.LoadState(bad); }).find("tasks"), std::string::npos);
  EXPECT_EQ(restored.Predict(p), plan);  // a refused state changed nothing
}

// A model it cannot identify to the plant (only the payload free, the stiffness 25 % off):
// the residual network learns, task after task, what the plan on it misses.
TEST(IdentifiedModel, ItsResidualLearnsWhatTheModelCannotHold) {
  ArmPlant arm;
  const Eigen::VectorXd p = arm.TestMotion();
  std::vector<double> norms[2];
  for (int with = 0; with < 2; ++with) {
    Json o{{"identify", {"payload"}}, {"max_iterations", 2}, {"identify_starts", 1}};
    if (with) o["residual"] = Json{{"nodes", {2, 2, 2}}};
    IdentifiedModel learner(o, WrongModel(arm));
    for (int k = 0; k < 4; ++k) {
      const Eigen::VectorXd u = learner.Propose(p);
      const TaskResult r = arm.Run(p, u);
      norms[with].push_back(r.y.norm());
      learner.Observe(p, u, r);
      learner.Explore(TaskRecord{p, u, r}, nullptr);
    }
  }
  // The plan alone stays where the wrong model puts it; with the residual, ‖Y‖ falls (to
  // where the wrong model's Jacobian sees no descent: Ĝᵀ Y + ρU = 0, not the optimum).
  EXPECT_GT(norms[0].back(), 0.9 * norms[0].front()) << testing::PrintToString(norms[0]);
  EXPECT_EQ(norms[1].front(), norms[0].front());  // K_r = 0 at the start
  for (std::size_t k = 1; k < norms[1].size(); ++k)
    EXPECT_LT(norms[1][k], norms[1][k - 1]) << testing::PrintToString(norms[1]);
  EXPECT_LT(norms[1].back(), 0.9 * norms[1].front()) << testing::PrintToString(norms[1]);
}

TEST(IdentifiedModel, RefusesParametersItCannotIdentifyNamingThem) {
  ArmPlant arm;
  const LearnerContext c = WrongModel(arm);
  EXPECT_NE(ErrorOf([&] {
              IdentifiedModel(Json{{"identify", {"mass"}}}, c);
            }).find("option 'identify' = [\"mass\"]: entry 1 is not one of"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              IdentifiedModel(Json{{"identify", "stiffness"}}, c);
            }).find("must be \"all\" or a list"),
            std::string::npos);
  LearnerContext none = LearnerContext::ForPlant(arm);
  EXPECT_EQ(ErrorOf([&] { IdentifiedModel(Json::object(), none); }),
            "learner 'identified_model' needs an offline model to identify");
}

}  // namespace
}  // namespace identified_model_test
}  // namespace taskff
