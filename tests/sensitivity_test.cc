#include "learners/sensitivity.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "learners/fixed_interpolation.h"
#include "tests/affine_plant.h"
#include "tests/learn_util.h"

namespace taskff {
namespace sensitivity_test {
namespace {

using testing_util::AffinePlant;
using testing_util::ErrorOf;
using testing_util::Learn;

Eigen::MatrixXd FourTasks() {
  Eigen::MatrixXd points(2, 4);
  points << 0.1, 0.8, 0.35, 0.9, 0.2, 0.3, 0.75, 0.95;
  return points;
}

LearnerContext WithModel(const Plant& plant, std::shared_ptr<const Plant> model) {
  LearnerContext c = LearnerContext::ForPlant(plant);
  c.model = std::move(model);
  c.model_id = "affine";
  c.threads = 2;
  return c;
}

const Json kOptions{{"nodes", {3, 3}},
                    {"width", 0.75},
                    {"rho", 1e-3},
                    {"mu", 1e-3},
                    {"offline", {{"max_iterations", 20}, {"fd_step", 1e-2}}}};

TEST(Sensitivity, TrueJacobianInterpolatedExactlyAndConverges) {
  AffinePlant plant(2, 3, 11);
  SensitivityLearner learner(kOptions, WithModel(plant, std::make_shared<AffinePlant>(plant)));
  // G(p) lies in the span: its interpolation from the nodes is exact everywhere.
  const Eigen::Vector2d p(0.43, 0.61);
  EXPECT_LT((learner.Jacobian(p) - plant.G(p)).norm(), 1e-8);
  Learn(&learner, &plant, FourTasks(), 4000, 3);
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd q = FourTasks().col(i);
    const Eigen::VectorXd u_star = plant.Optimum(q, 1e-3);
    const double err = (learner.Predict(q) - u_star).norm() / u_star.norm();
    EXPECT_LT(err, 1e-8) << "task " << i;
  }
}

TEST(Sensitivity, WrongModelStillConverges) {
  AffinePlant plant(2, 3, 11);
  AffinePlant wrong = plant;
  wrong.PerturbJacobian(0.02, 5);
  SensitivityLearner learner(kOptions, WithModel(plant, std::make_shared<AffinePlant>(wrong)));
  const Eigen::VectorXd q = FourTasks().col(2);
  const Eigen::VectorXd u_star = plant.Optimum(q, 1e-3);
  const double before = (learner.Predict(q) - u_star).norm();
  Learn(&learner, &plant, FourTasks(), 2000, 3);
  const double after = (learner.Predict(q) - u_star).norm();
  std::printf("sensitivity with a 2 %% wrong model: |U - U*| %.3e -> %.3e\n", before, after);
  EXPECT_LT(after, 0.05 * before);
}

TEST(Sensitivity, DeadzoneAndSaveRestore) {
  AffinePlant plant(2, 3, 11);
  Json options = kOptions;
  options["deadzone"] = 1e9;
  SensitivityLearner learner(options, WithModel(plant, std::make_shared<AffinePlant>(plant)));
  const Eigen::VectorXd p = FourTasks().col(0);
  const Eigen::VectorXd u = learner.Propose(p);
  const Json before = learner.SaveState();
  EXPECT_EQ(learner.Observe(p, u, plant.Run(p, u)), Outcome::kInsideDeadzone);
  EXPECT_EQ(learner.SaveState(), before);

  SensitivityLearner a(kOptions, WithModel(plant, std::make_shared<AffinePlant>(plant)));
  Learn(&a, &plant, FourTasks(), 7, 3);
  SensitivityLearner b(kOptions, WithModel(plant, std::make_shared<AffinePlant>(plant)));
  b.LoadState(Json::parse(a.SaveState().dump()));
  EXPECT_EQ(a.Propose(p), b.Propose(p));
  EXPECT_EQ(ErrorOf([&] { SensitivityLearner l(kOptions, LearnerContext::ForPlant(plant)); }),
            "learner 'sensitivity' needs an offline model plant");
}

}  // namespace
}  // namespace sensitivity_test
}  // namespace taskff
