#include "src/experiments/tasks.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace taskff {
namespace tasks_test {
namespace {

TaskBox ArmBox() { return testing_util::ArmTaskBox(); }

TEST(Tasks, ChainedTasksStartWhereThePreviousEnded) {
  const auto tasks = MakeTasks(TaskGenerator::kChained, ArmBox(), 100, 9);
  ASSERT_EQ(tasks.size(), 100u);
  for (std::size_t k = 1; k < tasks.size(); ++k) {
    EXPECT_EQ(tasks[k][0], tasks[k - 1][1]);
    EXPECT_TRUE(ArmBox().Contains(tasks[k]));
  }
  EXPECT_NE(tasks[1][1], tasks[2][1]);
}

TEST(Tasks, UniformCoversTheBoxAndIsSeeded) {
  const auto a = MakeTasks(TaskGenerator::kUniform, ArmBox(), 2000, 3);
  const auto b = MakeTasks(TaskGenerator::kUniform, ArmBox(), 2000, 3);
  const auto c = MakeTasks(TaskGenerator::kUniform, ArmBox(), 2000, 4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : a) mean += p / 2000.0;
  EXPECT_NEAR(mean[0], M_PI / 2, 0.03);
  EXPECT_NEAR(mean[2], 0.0, 0.05);
}

TEST(Tasks, ListRepeatsAndBadNames) {
  const std::vector<Eigen::VectorXd> list = {Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(2, 2, 0)};
  const auto tasks = MakeTasks(TaskGenerator::kList, ArmBox(), 5, 0, list);
  EXPECT_EQ(tasks[4], list[0]);
  EXPECT_EQ(tasks[3], list[1]);
  EXPECT_THROW(MakeTasks(TaskGenerator::kList, ArmBox(), 5, 0, {}), std::invalid_argument);
  EXPECT_THROW(ParseTaskGenerator("random"), std::invalid_argument);
}

}  // namespace
}  // namespace tasks_test
}  // namespace taskff
