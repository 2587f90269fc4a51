#include "src/numerics/rbf.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_util.h"

namespace taskff {
namespace rbf_test {
namespace {

TaskBox Arm() { return testing_util::ArmTaskBox(); }

TEST(RbfNetwork, GridOfTheArm) {
  // [T VI-B]: 3 × 3 × 5 nodes, equal spacing π/4 on every axis.
  RbfNetwork net(Arm(), {3, 3, 5}, 1.5 * M_PI / 4);
  ASSERT_EQ(net.size(), 45);
  EXPECT_NEAR(net.centers()(1, 0) - net.centers()(0, 0), M_PI / 4, 1e-15);
  EXPECT_NEAR(net.centers()(3, 1) - net.centers()(0, 1), M_PI / 4, 1e-15);
  EXPECT_NEAR(net.centers()(9, 2) - net.centers()(0, 2), M_PI / 4, 1e-15);
  EXPECT_NEAR(net.centers()(44, 2), M_PI / 2, 1e-15);
}

TEST(RbfNetwork, Kernels) {
  const TaskBox box(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), {"p"});
  const double r2 = 0.09, d = 0.3;
  EXPECT_NEAR(RbfNetwork(box, {1}, d, RbfKernel::kGaussian).Kernel(r2), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(RbfNetwork(box, {1}, d, RbfKernel::kMultiquadric).Kernel(r2), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(RbfNetwork(box, {1}, d, RbfKernel::kInverseMultiquadric).Kernel(r2),
              1 / std::sqrt(2.0), 1e-15);
}

TEST(RbfNetwork, ExactInterpolationForEveryKernel) {
  const TaskBox box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), {"a", "b"});
  for (RbfKernel k :
       {RbfKernel::kGaussian, RbfKernel::kMultiquadric, RbfKernel::kInverseMultiquadric}) {
    RbfNetwork net(box, {4, 3}, 0.4, k);
    Eigen::MatrixXd values(2, net.size());
    for (int j = 0; j < net.size(); ++j) {
      values(0, j) = std::sin(3 * net.centers()(j, 0)) + net.centers()(j, 1);
      values(1, j) = std::cos(2 * net.centers()(j, 1));
    }
    SolveReport report;
    const Eigen::MatrixXd w = InterpolateAtNodes(net, values, &report);
    EXPECT_GT(report.condition_number, 1.0);
    for (int j = 0; j < net.size(); ++j) {
      EXPECT_LT((w * net.Regressor(net.centers().row(j).transpose()) - values.col(j)).norm(), 1e-10)
          << ToString(k);
    }
  }
}

TEST(RbfNetwork, RegularizedFitMatchesTheNormalEquations) {
  const TaskBox box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), {"a", "b"});
  RbfNetwork net(box, {3, 3}, 0.5);
  Eigen::MatrixXd points(2, 30), outputs(1, 30);
  for (int i = 0; i < 30; ++i) {
    points.col(i) << (i % 6) / 5.0, (i / 6) / 4.0;
    outputs(0, i) = points(0, i) * points(1, i);
  }
  const double alpha = 1e-3;
  const Eigen::MatrixXd theta = FitRegularized(net, points, outputs, alpha);
  // Independent check: the gradient of ‖𝐘 − θΦ‖² + α‖θ‖² vanishes.
  Eigen::MatrixXd phi(net.size(), 30);
  for (int i = 0; i < 30; ++i) phi.col(i) = net.Regressor(points.col(i));
  const Eigen::MatrixXd grad = (theta * phi - outputs) * phi.transpose() + alpha * theta;
  EXPECT_LT(grad.norm(), 1e-10);
}

TEST(RbfNetwork, ProjectionUpdateWithDeadzone) {
  Eigen::MatrixXd theta = Eigen::MatrixXd::Zero(2, 3);
  const Eigen::Vector3d x(1, 2, 2);
  const Eigen::Vector2d y(3, -1);
  Eigen::VectorXd e(2);
  EXPECT_FALSE(ProjectionUpdate(theta, x, y, 10.0, 0.0, e));  // ‖e‖ = √10 < 10: no change
  EXPECT_EQ(theta, Eigen::MatrixXd::Zero(2, 3));
  EXPECT_TRUE(ProjectionUpdate(theta, x, y, 1.0, 0.0, e));
  EXPECT_LT((theta * x - y).norm(), 1e-14);  // α = 0: the update interpolates the sample
}

TEST(RbfNetwork, EqualPerAxisWidthsAreTheIsotropicNetworkBitForBit) {
  const RbfNetwork iso(Arm(), {3, 3, 5}, M_PI);
  const RbfNetwork axes(Arm(), {3, 3, 5}, std::vector<double>{M_PI, M_PI, M_PI});
  const Eigen::Vector3d p(1.0, 2.0, 0.3);
  EXPECT_EQ(iso.Regressor(p), axes.Regressor(p));  // exact, not near
  EXPECT_EQ(axes.widths(), std::vector<double>(3, M_PI));
}

TEST(RbfNetwork, PerAxisWidthIsTheIsotropicNetworkOnARescaledAxis) {
  // A payload axis μ ∈ [0, 0.5] with width 0.25 next to an angle with width 2: the same
  // regressor as an isotropic width 2 over the box with μ stretched by 2/0.25 = 8.
  const TaskBox box(Eigen::Vector2d(0, 0), Eigen::Vector2d(M_PI, 0.5), {"angle", "payload"});
  const TaskBox stretched(Eigen::Vector2d(0, 0), Eigen::Vector2d(M_PI, 4.0), {"angle", "payload"});
  const RbfNetwork axes(box, {4, 3}, std::vector<double>{2.0, 0.25});
  const RbfNetwork iso(stretched, {4, 3}, 2.0);
  EXPECT_EQ(axes.width(), 2.0);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0.3, 0.1), Eigen::Vector2d(2.9, 0.45)}) {
    const Eigen::Vector2d q(p[0], 8 * p[1]);
    EXPECT_LT((axes.Regressor(p) - iso.Regressor(q)).cwiseAbs().maxCoeff(), 1e-15);
  }
  // One node's value by hand: exp(−(Δ1²/d1² + Δ2²/d2²)).
  const Eigen::Vector2d p(1.0, 0.2);
  const Eigen::RowVector2d q = axes.centers().row(5);
  const double expect =
      std::exp(-(std::pow((p[0] - q[0]) / 2.0, 2) + std::pow((p[1] - q[1]) / 0.25, 2)));
  EXPECT_NEAR(axes.Regressor(p)[5], expect, 1e-15);
}

TEST(RbfNetwork, BadArguments) {
  EXPECT_THROW(RbfNetwork(Arm(), {3, 3, 5}, std::vector<double>{1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(RbfNetwork(Arm(), {3, 3, 5}, std::vector<double>{1.0, -1.0, 1.0}),
               std::invalid_argument);
  EXPECT_THROW(RbfNetwork(Arm(), {3, 3}, 1.0), std::invalid_argument);
  EXPECT_THROW(RbfNetwork(Arm(), {3, 0, 5}, 1.0), std::invalid_argument);
  EXPECT_THROW(RbfNetwork(Arm(), {3, 3, 5}, 0.0), std::invalid_argument);
  EXPECT_THROW(ParseRbfKernel("cubic"), std::invalid_argument);
  // A node count whose product wraps an int (65536³ = 2⁴⁸) is refused, not allocated.
  try {
    RbfNetwork(Arm(), {65536, 65536, 65536}, 1.0);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "RBF grid: more than 1000000 nodes in all");
  }
  EXPECT_EQ(RbfNetwork(Arm(), {100, 100, 100}, 1.0).size(), kMaxRbfNodes);  // the bound itself
}

}  // namespace
}  // namespace rbf_test
}  // namespace taskff
