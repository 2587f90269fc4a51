#include "learners/fixed_interpolation.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "tests/affine_plant.h"
#include "tests/learn_util.h"
#include "tests/test_util.h"

namespace taskff {
namespace fixed_interpolation_test {
namespace {

using testing_util::AffinePlant;
using testing_util::ErrorOf;
using testing_util::WithAffineModel;

const Json kOptions{{"nodes", {3, 3}}, {"width", 0.5}, {"rho", 1e-3}, {"fd_step", 1e-2}};

TEST(FixedInterpolation, ReproducesTheNodeOptimaExactlyAtTheNodes) {
  AffinePlant plant(2, 3, 11);
  FixedInterpolation learner(kOptions, WithAffineModel(plant));
  const RbfNetwork& net = learner.network();
  for (int j = 0; j < net.size(); ++j) {
    const Eigen::VectorXd q = net.centers().row(j).transpose();
    const Eigen::VectorXd u_star = plant.Optimum(q, 1e-3);
    // The offline LM found the optimum, and the interpolation reproduces it.
    EXPECT_LT((learner.node_optima().u.col(j) - u_star).norm(), 1e-8 * u_star.norm()) << j;
    EXPECT_LT((learner.Predict(q) - learner.node_optima().u.col(j)).norm(), 1e-12) << j;
  }
  EXPECT_GT(learner.condition_number(), 1.0);
  // Between nodes it is an approximation, not exact.
  const Eigen::Vector2d mid(0.25, 0.25);
  EXPECT_GT((learner.Predict(mid) - plant.Optimum(mid, 1e-3)).norm(), 1e-6);
  // It never learns.
  const Eigen::VectorXd u = learner.Propose(mid);
  EXPECT_EQ(learner.Observe(mid, u, plant.Run(mid, u)), Outcome::kNoUpdate);
}

TEST(FixedInterpolation, CachesTheNodeOptima) {
  const std::string dir = testing_util::FreshTempDir("taskff_cache_test");
  std::filesystem::create_directories(dir);
  AffinePlant plant(2, 3, 11);
  FixedInterpolation first(kOptions, WithAffineModel(plant, dir));
  const std::vector<std::string> files = testing_util::EntriesOf(dir);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(std::filesystem::path(files[0]).extension(), ".json");
  FixedInterpolation second(kOptions, WithAffineModel(plant, dir));
  EXPECT_EQ(first.weights(), second.weights());  // bit-identical from the cache
}

TEST(FixedInterpolation, SingularInterpolationAndBadOptions) {
  AffinePlant plant(2, 3, 11);
  // A very wide Gaussian makes H numerically singular.
  EXPECT_NE(ErrorOf([&] {
              FixedInterpolation l(Json{{"nodes", {3, 3}}, {"width", 1e4}, {"fd_step", 1e-2}},
                                   WithAffineModel(plant));
            }).find("is singular (condition number"),
            std::string::npos);
  EXPECT_EQ(ErrorOf([&] {
              FixedInterpolation l(Json{{"max_iterations", 0}}, WithAffineModel(plant));
            }),
            "learner 'fixed_interpolation': option 'max_iterations' = 0: must be ≥ 1");
  EXPECT_EQ(ErrorOf([&] { FixedInterpolation l(Json::object(), LearnerContext::ForPlant(plant)); }),
            "learner 'fixed_interpolation' needs an offline model plant");
}

}  // namespace
}  // namespace fixed_interpolation_test
}  // namespace taskff
