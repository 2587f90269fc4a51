#include "src/plants/lm.h"

#include <gtest/gtest.h>

#include "tests/affine_plant.h"

namespace taskff {
namespace lm_test {
namespace {

TEST(MinimizeTask, FindsTheClosedFormOptimumOfAnAffinePlant) {
  testing_util::AffinePlant plant(3, 5, 4);
  LmOptions options;
  options.rho = 1e-3;
  options.fd_step = 1e-2;
  const Eigen::Vector2d p(0.6, 0.2);
  const LmResult r = MinimizeTask(&plant, p, Eigen::VectorXd::Zero(3), options);
  EXPECT_EQ(r.status, LmStatus::kConverged);
  const Eigen::VectorXd u_star = plant.Optimum(p, 1e-3);
  EXPECT_GT(u_star.norm(), 0.1);
  EXPECT_LT((r.u - u_star).norm(), 1e-8 * u_star.norm());
  EXPECT_LT((r.jacobian - plant.G(p)).norm(), 1e-10);  // central differences are exact here
}

TEST(MinimizeTask, BadOptions) {
  testing_util::AffinePlant plant(3, 5, 4);
  LmOptions options;
  options.rho = -1;
  EXPECT_THROW(MinimizeTask(&plant, Eigen::Vector2d(0.5, 0.5), Eigen::VectorXd::Zero(3), options),
               std::invalid_argument);
}

TEST(LmDamping, FallsByAThirdOnAGoodStepAndClimbsEverFasterOnRejections) {
  LmDamping d(1.0, 1e-6);
  d.Accept(1.0);  // the model predicted the decrease exactly
  EXPECT_DOUBLE_EQ(d.mu(), 1.0 / 3);
  d.Reject();
  EXPECT_DOUBLE_EQ(d.mu(), 2.0 / 3);
  d.Reject();
  EXPECT_DOUBLE_EQ(d.mu(), 8.0 / 3);
  d.Reject();
  EXPECT_DOUBLE_EQ(d.mu(), 64.0 / 3);
  d.Accept(0.5);  // a poor model: μ kept, the growth reset
  EXPECT_DOUBLE_EQ(d.mu(), 64.0 / 3);
  d.Reject();
  EXPECT_DOUBLE_EQ(d.mu(), 128.0 / 3);
  for (int i = 0; i < 40; ++i) d.Accept(1.0);
  EXPECT_DOUBLE_EQ(d.mu(), 1e-6);  // down to the floor, not below
  EXPECT_NE(testing_util::ErrorOf([] { LmDamping(1.0, 0.0); }), "(no error)");
}

}  // namespace
}  // namespace lm_test
}  // namespace taskff
