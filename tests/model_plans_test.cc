// Plans on a learner's model (learners/model_plans.h): a warm plan from a nearby task's
// optimum reaches the cold plan's cost at a fraction of its model runs once it starts with
// little damping (warm_mu) and fresh Jacobians; from the cold plan's μ₀ it spends its few
// linearizations lowering the damping and stops short (here 46 % above the optimum's cost).
// Carried to the task by the neighbour's ∂U*/∂p (tangent), a start further away is better
// than none where the neighbour's own U* is worse than U = 0. Held-out plans start from the
// plans on the current model (heldout_current), and a copy plans them the same. A fresh
// Jacobian at a carried start (fresh) beats the neighbour's there.
#include "learners/model_plans.h"

#include <gtest/gtest.h>

#include "src/plants/arm_plant.h"
#include "src/plants/counting_plant.h"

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

TEST(ModelPlans, ATangentStartReachesTheOptimumWhereTheNeighboursOwnIsWorseThanNone) {
  const ArmPlant arm;
  const TaskBox& box = arm.task_box();
  const Eigen::VectorXd p0 = box.lower() + 0.4 * (box.upper() - box.lower());
  Eigen::VectorXd step = 0.1 * (box.upper() - box.lower());
  for (Eigen::Index a = 1; a < step.size(); a += 2) step[a] = -step[a];
  const Eigen::VectorXd p1 = p0 + step;  // 0.1 of the box along each axis
  ModelPlans cold(Options(false, 0), box);
  const TaskPlan reference = cold.Propose(arm, p1, false);
  double cost[2];
  int runs[2];
  for (int k = 0; k < 2; ++k) {
    ModelPlanOptions o = Options(true, 1e-8);
    o.warm_iterations = 3;
    o.tangent = k == 0;
    ModelPlans warm(o, box);
    warm.Propose(arm, p0, true);
    const TaskPlan r = warm.Propose(arm, p1, false);
    cost[k] = r.cost;
    runs[k] = r.evaluations;
  }
  EXPECT_LT(cost[0], 1.01 * reference.cost);  // tangent: three linearizations
  EXPECT_LT(runs[0], reference.evaluations / 3) << reference.evaluations;
  EXPECT_GE(runs[1], reference.evaluations) << "without it: p0's U* worse than none, cold";
}

// The neighbour's Jacobian at its optimum is a poor model at a start carried 0.3 of the box
// away: its step is rejected until the damping has grown, and the plan's two linearizations go
// on from there. A fresh Jacobian at the start (fresh) reaches near the cold plan's cost. A
// held-out plan takes heldout_iterations linearizations, not warm_iterations.
TEST(ModelPlans, AFreshFirstJacobianAtACarriedStartGoesFurtherAndHeldOutPlansTakeTheirOwnCount) {
  const ArmPlant arm;
  const TaskBox& box = arm.task_box();
  auto counter = std::make_shared<RunCounter>();
  const CountingPlant model(arm.Clone(), counter);
  const Eigen::VectorXd p0 = box.lower() + 0.4 * (box.upper() - box.lower());
  Eigen::VectorXd step = 0.3 * (box.upper() - box.lower());
  for (Eigen::Index a = 0; a < step.size(); a += 2) step[a] = -step[a];
  const Eigen::VectorXd p1 = p0 + step;  // 0.3 of the box along each axis
  ModelPlans cold(Options(false, 0), box);
  const double reference = cold.Propose(arm, p1, false).cost;
  // The neighbour's plan, made once: each variant starts from a copy of its state.
  auto variant = [&](bool fresh, int heldout_iterations) {
    ModelPlanOptions o = Options(true, 1e-8);
    o.warm_iterations = 2;
    o.tangent = o.heldout_current = true;
    o.fresh = fresh;
    o.heldout_iterations = heldout_iterations;
    return ModelPlans(o, box);
  };
  ModelPlans seed = variant(false, 0);
  seed.Propose(model, p0, true);
  const Json state = seed.ToJson();
  double cost[2];
  long runs[2];
  for (int k = 0; k < 2; ++k) {
    ModelPlans warm = variant(k == 0, 0);
    warm.FromJson(state, arm.np(), arm.nu(), arm.ny(), "state ");
    cost[k] = warm.Propose(model, p1, false).cost;
    ModelPlans heldout = variant(true, k == 0 ? 1 : 3);
    heldout.FromJson(state, arm.np(), arm.nu(), arm.ny(), "state ");
    const long before = counter->value();
    heldout.Predict(model, "m", p1);
    runs[k] = counter->value() - before;
  }
  EXPECT_LT(cost[0], 1.25 * reference) << "cold " << reference;         // 1.16 when written
  EXPECT_GT(cost[1], 2 * cost[0]) << "the neighbour's Jacobian first";  // 3.1
  EXPECT_LE(runs[0], 2 + arm.nu() + 4);  // the zero and start runs, a Jacobian, its trials
  EXPECT_GT(runs[1], runs[0] + arm.nu());
}

TEST(ModelPlans, HeldOutPlansStartFromThePlansOnTheCurrentModelAndACopyPlansThemTheSame) {
  const ArmPlant arm;
  const TaskBox& box = arm.task_box();
  auto counter = std::make_shared<RunCounter>();
  const CountingPlant model(arm.Clone(), counter);
  ModelPlanOptions o = Options(true, 1e-8);
  o.tangent = true;
  o.heldout_current = true;
  ModelPlans plans(o, box);
  const Eigen::VectorXd p0 = box.lower() + 0.4 * (box.upper() - box.lower());
  const Eigen::VectorXd p1 = p0 + 0.03 * (box.upper() - box.lower());
  plans.ModelChanged();  // a new model: no plan on it yet, none before it
  long before = counter->value();
  const Eigen::VectorXd from_frozen = plans.Predict(model, "m", p1);
  const long frozen_runs = counter->value() - before;  // cold
  plans.Propose(model, p0, true);                      // on the current model
  const ModelPlans copy = plans;                       // as a held-out worker's frozen learner
  before = counter->value();
  const Eigen::VectorXd u = copy.Predict(model, "m", p1);
  const long current_runs = counter->value() - before;
  EXPECT_LT(current_runs, frozen_runs / 2) << frozen_runs;  // a start on this model: near
  before = counter->value();
  EXPECT_EQ(plans.Predict(model, "m", p1), u);  // memoized under the same set: no runs
  EXPECT_EQ(counter->value(), before);
  ModelPlans other(o, box);  // the same plans by another route: the same held-out plan
  other.FromJson(plans.ToJson(), arm.np(), arm.nu(), arm.ny(), "state ");
  EXPECT_EQ(other.Predict(model, "m", p1), u);
  EXPECT_NE(from_frozen, u);  // the memo keeps the set a plan started from
}

}  // namespace
}  // namespace model_plans_test
}  // namespace taskff
