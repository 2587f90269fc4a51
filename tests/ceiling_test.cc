#include "learners/ceiling.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "learners/best_fit.h"
#include "learners/single_task.h"
#include "src/plants/arm_plant.h"
#include "tests/affine_plant.h"
#include "tests/test_util.h"

namespace taskff {
namespace ceiling_test {
namespace {

using testing_util::AffinePlant;
using testing_util::ErrorOf;

LearnerContext WithModel(const Plant& plant, std::shared_ptr<const Plant> model,
                         const std::string& cache = "") {
  LearnerContext c = LearnerContext::ForPlant(plant);
  c.model = std::move(model);
  c.model_id = "test model";
  c.cache = OfflineCache(cache);
  c.threads = 2;
  return c;
}

constexpr double kRho = 1e-2;

TEST(Ceiling, IsTheClosedFormOptimumOfEveryTaskOnAnAffinePlant) {
  AffinePlant plant(3, 5, 7);
  const Ceiling ceiling(Json{{"rho", kRho}, {"tolerance", 1e-14}},
                        WithModel(plant, std::make_shared<AffinePlant>(plant)));
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(0.3, 0.7), Eigen::Vector2d(0.9, 0.1), Eigen::Vector2d(0.5, 0.5)}) {
    const Eigen::VectorXd u_star = plant.Optimum(p, kRho);
    ASSERT_GT(u_star.norm(), 0.1);  // away from the start U = 0
    EXPECT_LT((ceiling.Predict(p) - u_star).norm(), 1e-8 * u_star.norm());
  }
  const Json report = ceiling.Report();
  EXPECT_EQ(report.at("tasks"), 3);
  EXPECT_EQ(report.at("converged"), 3);
  EXPECT_LT(report.at("gradient_ratio_max").get<double>(), 1e-8);
}

// Y_i = |u_i − 1| + 0.1: not differentiable at its optimum, as a plant with friction or a
// torque limit is not everywhere.
class KinkedPlant final : public Plant {
 public:
  std::string name() const override { return "kinked"; }
  int nu() const override { return 2; }
  int ny() const override { return 2; }
  const TaskBox& task_box() const override { return box_; }
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<KinkedPlant>(*this); }

 protected:
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>&,
                const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory*,
                TaskResult* result) override {
    result->y = (u.array() - 1).abs() + 0.1;
  }

 private:
  TaskBox box_{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), {"p1", "p2"}};
};

TEST(Ceiling, SaysSoWhenItsSolveStallsOnAPlantThatIsNotSmooth) {
  KinkedPlant plant;
  const Ceiling kinked(Json{{"rho", 1e-6}}, WithModel(plant, std::make_shared<KinkedPlant>()));
  const Eigen::VectorXd u = kinked.Predict(Eigen::Vector2d(0.5, 0.5));
  EXPECT_TRUE(u.allFinite());
  // The solve stalls short of the kink at u = 1 (Gauss–Newton's step on the secant
  // overshoots it), and the report says so rather than a converged optimum.
  EXPECT_GT((u.array() - 1).abs().maxCoeff(), 1e-2);
  const Json report = kinked.Report();
  EXPECT_EQ(report.at("converged"), 0) << report;
  EXPECT_NE(report.at("note").get<std::string>().find("1 of 1 solves stopped before converging"),
            std::string::npos)
      << report;
  AffinePlant smooth(3, 5, 7);  // the smooth plant's report has no such note
  const Ceiling ceiling(Json{{"rho", kRho}},
                        WithModel(smooth, std::make_shared<AffinePlant>(smooth)));
  ceiling.Predict(Eigen::Vector2d(0.3, 0.7));
  EXPECT_FALSE(ceiling.Report().contains("note")) << ceiling.Report();
}

TEST(Ceiling, AgreesWithTheSingleTaskLearnerConvergedOnOneTask) {
  AffinePlant plant(3, 5, 7);
  const auto model = std::make_shared<AffinePlant>(plant);
  const Eigen::Vector2d p(0.3, 0.7);
  SingleTaskLearner single(
      Json{{"jacobian", "given"}, {"rho", kRho}, {"mu", 1e-2}, {"excitation", 0.0}},
      WithModel(plant, model));
  for (int k = 0; k < 80; ++k) {
    const Eigen::VectorXd u = single.Propose(p);
    single.Observe(p, u, plant.Run(p, u));
  }
  const Ceiling ceiling(Json{{"rho", kRho}}, WithModel(plant, model));
  const Eigen::VectorXd u = ceiling.Predict(p);
  EXPECT_LT((single.Predict(p) - u).norm(), 1e-8 * u.norm());
}

// On the arm, a nonlinear plant: best_fit with one node and one training task has one
// free U (= Kφ), so its floor is that task's own optimum, found by another solver.
TEST(Ceiling, OnTheArmIsBestFitWithOneNodeOnOneTask) {
  const ArmPlant arm;
  const auto model = std::make_shared<ArmPlant>(arm);
  const double rho = 1e-7;
  const BestFit fit(Json{{"nodes", {1, 1, 1}},
                         {"training", 1},
                         {"rho", rho},
                         {"tolerance", 1e-9},
                         {"max_iterations", 40}},
                    WithModel(arm, model));
  ASSERT_TRUE(fit.report().converged) << fit.report().stopped_by;
  const Eigen::VectorXd p = fit.training().col(0);
  const Ceiling ceiling(Json{{"rho", rho}, {"tolerance", 1e-9}, {"max_iterations", 40}},
                        WithModel(arm, model));
  const TaskOptimum o = ceiling.Optimum(p);
  const Eigen::VectorXd u_fit = fit.Predict(p);
  std::printf("arm task: J(0) %.6g, best_fit J %.8g, ceiling J %.8g; |U*| %.4g, |ΔU| %.3g\n",
              o.cost_zero, fit.report().cost.back(), o.cost, o.u.norm(), (u_fit - o.u).norm());
  EXPECT_TRUE(o.converged);
  EXPECT_LT(o.cost, 0.05 * o.cost_zero);  // a real optimum, far below U = 0
  EXPECT_NEAR(fit.report().cost.back(), o.cost, 1e-6 * o.cost);
  EXPECT_LT((u_fit - o.u).norm(), 1e-3 * o.u.norm());
}

TEST(Ceiling, OptimaAreCachedPerTaskAndRestoredFromTheState) {
  AffinePlant plant(3, 5, 7);
  const std::string dir =
      testing_util::FreshTempDir("/ceiling_cache_" + std::to_string(::getpid()));
  const Eigen::Vector2d p(0.3, 0.7), q(0.6, 0.2);
  const Ceiling first(Json{{"rho", kRho}},
                      WithModel(plant, std::make_shared<AffinePlant>(plant), dir));
  const Eigen::VectorXd u = first.Predict(p);
  first.Predict(q);
  first.Predict(p);  // from memory
  EXPECT_EQ(testing_util::EntriesOf(dir).size(), 2u);
  AffinePlant changed = plant;
  changed.PerturbJacobian(0.5, 3);  // same model_id: the cache must be what answers
  const Ceiling second(Json{{"rho", kRho}},
                       WithModel(plant, std::make_shared<AffinePlant>(changed), dir));
  EXPECT_EQ(second.Predict(p), u);
  // The state carries the optima: restored without a cache or a model run.
  Ceiling third(Json{{"rho", kRho}}, WithModel(plant, std::make_shared<AffinePlant>(changed)));
  third.LoadState(first.SaveState());
  EXPECT_EQ(third.Predict(p), u);
  EXPECT_EQ(third.Report().at("tasks"), 2);
  std::filesystem::remove_all(dir);
}

TEST(Ceiling, OnlineItAppliesZeroUnlessAsked) {
  AffinePlant plant(3, 5, 7);
  const auto model = std::make_shared<AffinePlant>(plant);
  const Eigen::Vector2d p(0.3, 0.7);
  Ceiling off(Json{{"rho", kRho}}, WithModel(plant, model));
  EXPECT_EQ(off.Propose(p), Eigen::VectorXd::Zero(3));
  EXPECT_EQ(off.Observe(p, Eigen::VectorXd::Zero(3), plant.Run(p, Eigen::VectorXd::Zero(3))),
            Outcome::kNoUpdate);
  Ceiling on(Json{{"rho", kRho}, {"online", true}}, WithModel(plant, model));
  EXPECT_EQ(on.Propose(p), on.Predict(p));
  EXPECT_EQ(ErrorOf([&] {
              Ceiling(Json{{"rho", kRho}}, LearnerContext::ForPlant(plant));
            }),
            "learner 'ceiling' needs the plant as its offline model");
  EXPECT_EQ(ErrorOf([&] {
              Ceiling(Json{{"rh", kRho}}, WithModel(plant, model));
            }),
            "learner 'ceiling': option 'rh' = 0.01: unknown option (did you mean 'rho'?)");
}

}  // namespace
}  // namespace ceiling_test
}  // namespace taskff
