#include "learners/zero.h"

#include <gtest/gtest.h>

#include "tests/affine_plant.h"

namespace taskff {
namespace zero_test {
namespace {

TEST(ZeroLearner, AlwaysZeroAndNeverUpdates) {
  testing_util::AffinePlant plant(2, 3, 1);
  ZeroLearner learner(Json::object(), LearnerContext::ForPlant(plant));
  const Eigen::Vector2d p(0.2, 0.4);
  const Eigen::VectorXd u = learner.Propose(p);
  EXPECT_EQ(u, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(learner.Observe(p, u, plant.Run(p, u)), Outcome::kNoUpdate);
  EXPECT_THROW(ZeroLearner(Json{{"rho", 1}}, LearnerContext::ForPlant(plant)),
               std::invalid_argument);
}

}  // namespace
}  // namespace zero_test
}  // namespace taskff
