#include "src/numerics/task_box.h"

#include <gtest/gtest.h>

#include <cmath>

namespace taskff {
namespace task_box_test {
namespace {

TaskBox Box() { return TaskBox(Eigen::Vector2d(0, -1), Eigen::Vector2d(1, 1), {"a", "b"}); }

TEST(TaskBox, ContainsAndViolation) {
  const TaskBox box = Box();
  EXPECT_TRUE(box.Contains(Eigen::Vector2d(0.5, 0)));
  EXPECT_TRUE(box.Contains(Eigen::Vector2d(1, -1)));
  EXPECT_FALSE(box.Contains(Eigen::Vector2d(0.5, 1.5)));
  EXPECT_EQ(box.Violation(Eigen::Vector2d(0.5, 1.5)),
            "task parameter b = 1.5 is outside the task box [-1, 1]");
  EXPECT_FALSE(box.Contains(Eigen::Vector2d(NAN, 0)));
  EXPECT_EQ(box.Violation(Eigen::Vector3d(0, 0, 0)),
            "task parameter vector has 3 components, expected 2");
}

TEST(TaskBox, FromUnit) {
  EXPECT_EQ(Box().FromUnit(Eigen::Vector2d(0.5, 0.25)), Eigen::Vector2d(0.5, -0.5));
}

TEST(TaskBox, RejectsInvertedBounds) {
  EXPECT_THROW(TaskBox(Eigen::Vector2d(0, 2), Eigen::Vector2d(1, 1), {"a", "b"}),
               std::invalid_argument);
}

}  // namespace
}  // namespace task_box_test
}  // namespace taskff
