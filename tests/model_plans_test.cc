// Plans on a learner's model (learners/model_plans.h): a warm plan from a nearby task's
// optimum reaches the cold plan's cost at a fraction of its model runs once it starts with
// little damping (warm_mu) and fresh Jacobians; from the cold plan's μ₀ it spends its few
// linearizations lowering the damping and stops short (here 46 % above the optimum's cost).
#include "learners/model_plans.h"

#include <gtest/gtest.h>

#include "src/plants/arm_plant.h"

namespace taskff {
namespace model_plans_test {
namespace {

// The plan settings identified_model uses: ρ = 3e-9, 20 linearizations, forward differences.
ModelPlanOptions Options(bool warm, double warm_mu) {
  ModelPlanOptions o;
  o.plan.rho = 3e-9;
  o.plan.solver.max_iterations = 20;
  o.plan.solver.cost_tolerance = 1e-9;
  o.plan.differences = Differences::kForward;
  o.warm = warm;
  o.warm_iterations = 6;
  o.broyden = 0;
  o.warm_mu = warm_mu;
  return o;
}

TEST(ModelPlans, AWarmPlanWithLittleDampingReachesTheColdPlansCostForFewerRuns) {
  const ArmPlant arm;
  const TaskBox& box = arm.task_box();
  const Eigen::VectorXd p0 = box.lower() + 0.4 * (box.upper() - box.lower());
  const Eigen::VectorXd p1 = p0 + 0.02 * (box.upper() - box.lower());  // 0.02–0.05 rad away
  ModelPlans cold(Options(false, 0), box);
  const TaskPlan reference = cold.Propose(arm, p1, false);
  ASSERT_TRUE(reference.status != LmStatus::kFailed) << reference.message;
  double cost[2];
  int runs[2];
  const double mus[2] = {1e-8, 0};  // warm_mu; 0: the cold plan's μ₀ (1e-4)
  for (int k = 0; k < 2; ++k) {
    ModelPlans warm(Options(true, mus[k]), box);
    ASSERT_TRUE(warm.Propose(arm, p0, true).status != LmStatus::kFailed);  // cold: none before
    const TaskPlan r = warm.Propose(arm, p1, false);                       // warm from p0's
    cost[k] = r.cost;
    runs[k] = r.evaluations;
  }
  EXPECT_LT(cost[0], 1.05 * reference.cost) << "cold " << reference.cost;
  EXPECT_LT(runs[0], reference.evaluations / 2) << "cold " << reference.evaluations;
  EXPECT_GT(cost[1], 1.2 * cost[0]) << "the cold plan's μ₀ from a warm start";
}

}  // namespace
}  // namespace model_plans_test
}  // namespace taskff
