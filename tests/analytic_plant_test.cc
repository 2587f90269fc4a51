#include "src/plants/analytic_plant.h"

#include <gtest/gtest.h>

#include <cmath>

namespace taskff {
namespace analytic_plant_test {
namespace {

TEST(AnalyticPlant, MatchesItsFormula) {
  AnalyticPlant plant;
  ASSERT_EQ(plant.np(), 2);
  ASSERT_EQ(plant.nu(), 1);
  ASSERT_EQ(plant.ny(), 1);
  for (double p1 : {0.0, 0.3, 1.0}) {
    for (double p2 : {0.0, 0.55, 1.0}) {
      for (double u : {-2.0, 0.0, 0.7}) {
        const double expected = 0.5 * std::exp(p1) + std::cos(M_PI * p1) * std::sin(M_PI * p2) -
                                (1 - 0.5 * std::cos(M_PI * p2)) * u;
        const TaskResult r = plant.Run(Eigen::Vector2d(p1, p2), Eigen::VectorXd::Constant(1, u));
        ASSERT_TRUE(r.ok());
        EXPECT_NEAR(r.y[0], expected, 1e-15);
      }
    }
  }
}

TEST(AnalyticPlant, BadInput) {
  AnalyticPlant plant;
  EXPECT_THROW(plant.Run(Eigen::Vector2d(1.2, 0.5), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
  EXPECT_THROW(plant.Run(Eigen::Vector2d(0.5, 0.5), Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
  plant.set_allow_extrapolation(true);
  EXPECT_TRUE(plant.Run(Eigen::Vector2d(1.2, 0.5), Eigen::VectorXd::Zero(1)).ok());
}

}  // namespace
}  // namespace analytic_plant_test
}  // namespace taskff
