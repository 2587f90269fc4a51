#include "src/plants/task_plan.h"

#include <gtest/gtest.h>

#include "tests/affine_plant.h"

namespace taskff {
namespace lm_test {
namespace {

TEST(PlanTask, FindsTheClosedFormOptimumOfAnAffinePlant) {
  testing_util::AffinePlant plant(3, 5, 4);
  TaskPlanOptions options;
  options.rho = 1e-3;
  options.fd_step = 1e-2;
  const Eigen::Vector2d p(0.6, 0.2);
  const TaskPlan r = PlanTask(&plant, p, Eigen::VectorXd::Zero(3), options);
  EXPECT_EQ(r.status, LmStatus::kCostConverged);
  EXPECT_TRUE(r.converged());
  const Eigen::VectorXd u_star = plant.Optimum(p, 1e-3);
  EXPECT_GT(u_star.norm(), 0.1);
  EXPECT_LT((r.u - u_star).norm(), 1e-8 * u_star.norm());
  EXPECT_LT((r.jacobian - plant.G(p)).norm(), 1e-10);  // central differences are exact here
}

TEST(PlanTask, BadOptions) {
  testing_util::AffinePlant plant(3, 5, 4);
  TaskPlanOptions options;
  options.rho = -1;
  EXPECT_THROW(PlanTask(&plant, Eigen::Vector2d(0.5, 0.5), Eigen::VectorXd::Zero(3), options),
               std::invalid_argument);
}

// An affine plant Y = z + G U near U₀, and 100 higher everywhere else: the central
// differences (step 1e-7) see the affine slope, every Levenberg–Marquardt step (≥ 1e-3 long
// however damped) leaves the valley and raises the cost. The solver must say so: no descent,
// not converged (before the one solver, PlanTask reported such a run as converged).
class Valley final : public Plant {
 public:
  Valley() : box_(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), {"p1", "p2"}) {}
  std::string name() const override { return "valley"; }
  int nu() const override { return 2; }
  int ny() const override { return 2; }
  const TaskBox& task_box() const override { return box_; }
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<Valley>(*this); }

 private:
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>&,
                const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory*,
                TaskResult* result) override {
    result->y = Eigen::Vector2d(1, 2) + 3 * u;
    if (u.norm() > 1e-6) result->y.array() += 100;
  }
  TaskBox box_;
};

TEST(PlanTask, AllAttemptsFailingIsNoDescentNotConvergence) {
  Valley plant;
  TaskPlanOptions options;
  options.fd_step = 1e-7;
  const TaskPlan r = PlanTask(&plant, Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d::Zero(), options);
  EXPECT_EQ(r.status, LmStatus::kNoDescent);
  EXPECT_FALSE(r.converged());
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.u, Eigen::Vector2d::Zero());  // no step was taken
  // Its runs: the start, 4 for the Jacobian, 12 attempts, 4 for the final Jacobian.
  EXPECT_EQ(r.evaluations, 1 + 4 + 12 + 4);
}

}  // namespace
}  // namespace lm_test
}  // namespace taskff
