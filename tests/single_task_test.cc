#include "learners/single_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/affine_plant.h"

namespace taskff {
namespace single_task_test {
namespace {

using testing_util::AffinePlant;
using testing_util::ErrorOf;

const Eigen::Vector2d kTask(0.3, 0.7);

// Runs n repetitions of the fixed task.
void Repeat(Learner* learner, Plant* plant, int n) {
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd u = learner->Propose(kTask);
    learner->Observe(kTask, u, plant->Run(kTask, u));
  }
}

LearnerContext WithModel(const Plant& plant, std::shared_ptr<const Plant> model) {
  LearnerContext c = LearnerContext::ForPlant(plant);
  c.model = std::move(model);
  return c;
}

constexpr double kRho = 1e-2;

TEST(SingleTask, GivenJacobianConvergesToTheClosedForm) {
  AffinePlant plant(3, 5, 7);
  auto model = std::make_shared<AffinePlant>(plant);  // exact model: Ĝ = G
  SingleTaskLearner learner(Json{{"jacobian", "given"}, {"rho", kRho}, {"mu", 1e-2}},
                            WithModel(plant, model));
  Repeat(&learner, &plant, 60);
  const Eigen::VectorXd u_star = plant.Optimum(kTask, kRho);
  EXPECT_GT(u_star.norm(), 0.1);  // the optimum is away from zero
  EXPECT_LT((learner.Predict(kTask) - u_star).norm(), 1e-10 * u_star.norm());
}

TEST(SingleTask, GivenJacobianWithAnErrorInsideTheBoundStillConverges) {
  // [S 48]: σ̄(Ĝ − G) < 2ρ/√(ρ+μ) suffices. Make the error 80 % of that bound.
  AffinePlant plant(3, 5, 7);
  const double mu = 1e-2;
  const double bound = 2 * kRho / std::sqrt(kRho + mu);
  Eigen::MatrixXd error = Eigen::MatrixXd::Zero(5, 3);
  error(0, 0) = 0.8 * bound;
  error(2, 1) = -0.8 * bound;
  SingleTaskLearner learner(
      Json{{"jacobian", "given"}, {"rho", kRho}, {"mu", mu}, {"task", {0.3, 0.7}}},
      LearnerContext::ForPlant(plant));
  learner.SetJacobian(plant.G(kTask) + error);
  Repeat(&learner, &plant, 3000);
  // It converges — to the fixed point ρU + ĜᵀY(U) = 0 of the wrong Ĝ, which is near U*.
  const Eigen::MatrixXd g_hat = plant.G(kTask) + error;
  const Eigen::VectorXd u = learner.Predict(kTask);
  const Eigen::VectorXd residual = kRho * u + g_hat.transpose() * plant.Run(kTask, u).y;
  EXPECT_LT(residual.norm(), 1e-10);
  const Eigen::VectorXd u_star = plant.Optimum(kTask, kRho);
  EXPECT_LT((u - u_star).norm(), 0.2 * u_star.norm());
}

TEST(SingleTask, BroydenConvergesToTheClosedForm) {
  AffinePlant plant(3, 5, 7);
  AffinePlant wrong = plant;
  wrong.PerturbJacobian(0.05, 99);  // the model's Jacobian is 5 % off
  SingleTaskLearner learner(
      Json{{"jacobian", "broyden"}, {"rho", kRho}, {"mu", 1e-2}, {"c", 1e-3}, {"excitation", 0.2}},
      WithModel(plant, std::make_shared<AffinePlant>(wrong)));
  Repeat(&learner, &plant, 200);
  const Eigen::VectorXd u_star = plant.Optimum(kTask, kRho);
  const double err = (learner.Predict(kTask) - u_star).norm() / u_star.norm();
  std::printf("broyden: |U - U*|/|U*| = %.2e\n", err);
  EXPECT_LT(err, 1e-3);
}

TEST(SingleTask, ProjectionEstimateFromNothingConvergesToTheClosedForm) {
  AffinePlant plant(3, 5, 7);
  SingleTaskLearner learner(Json{{"jacobian", "projection"},
                                 {"rho", kRho},
                                 {"mu", 1e-2},
                                 {"deadzone", 1e-12},
                                 {"excitation", 0.5},
                                 {"excitation_decay", "none"}},
                            LearnerContext::ForPlant(plant));
  // The excitation does not decay here, so the model is identified in every direction
  // (with |ξ| ≤ a/k its energy is finite, and Ĝ stays wrong where it was not excited).
  Repeat(&learner, &plant, 2000);
  const Eigen::VectorXd u_star = plant.Optimum(kTask, kRho);
  const double err = (learner.Predict(kTask) - u_star).norm() / u_star.norm();
  std::printf("projection: |U - U*|/|U*| = %.2e\n", err);
  EXPECT_LT(err, 1e-8);
}

TEST(SingleTask, InsideTheDeadzoneTheStateIsUnchanged) {
  AffinePlant plant(3, 5, 7);
  SingleTaskLearner learner(Json{{"deadzone", 1e9}}, LearnerContext::ForPlant(plant));
  Repeat(&learner, &plant, 3);
  const Eigen::VectorXd u = learner.Propose(kTask);
  const Json before = learner.SaveState();
  EXPECT_EQ(learner.Observe(kTask, u, plant.Run(kTask, u)), Outcome::kInsideDeadzone);
  EXPECT_EQ(learner.SaveState(), before);
}

TEST(SingleTask, SaveRestoreAndBadInput) {
  AffinePlant plant(3, 5, 7);
  SingleTaskLearner a(Json::object(), LearnerContext::ForPlant(plant));
  Repeat(&a, &plant, 9);
  SingleTaskLearner b(Json::object(), LearnerContext::ForPlant(plant));
  b.LoadState(Json::parse(a.SaveState().dump()));
  EXPECT_EQ(a.Propose(kTask), b.Propose(kTask));
  EXPECT_NE(ErrorOf([&] { a.Propose(Eigen::Vector2d(0.1, 0.1)); }).find("learns one task"),
            std::string::npos);
  const LearnerContext c = LearnerContext::ForPlant(plant);
  EXPECT_EQ(ErrorOf([&] {
              SingleTaskLearner l(Json{{"jacobian", "newton"}}, c);
            }),
            "learner 'single_task': option 'jacobian' = \"newton\": must be given, broyden or "
            "projection");
  EXPECT_EQ(ErrorOf([&] {
              SingleTaskLearner l(Json{{"rho", -0.5}}, c);
            }),
            "learner 'single_task': option 'rho' = -0.5: must be ≥ 0");
  EXPECT_EQ(ErrorOf([&] {
              SingleTaskLearner l(Json{{"task", {0.5}}}, c);
            }),
            "learner 'single_task': option 'task' = [0.5]: needs 2 values");
}

}  // namespace
}  // namespace single_task_test
}  // namespace taskff
