// Probed Gauss–Newton against closed forms on the affine test plant (Y = G(p)U + Z(p)):
// the probes measure G exactly, the fit is the least-squares K of the tasks seen, growth
// carries the feedforward over, and a refinement step is the damped Gauss–Newton step.
#include "learners/probed_gauss_newton.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "tests/affine_plant.h"

namespace taskff {
namespace probed_gauss_newton_test {
namespace {

using testing_util::AffinePlant;
using testing_util::ErrorOf;

// The plant as probes give it: every run counted.
class PlantProbes final : public Probes {
 public:
  explicit PlantProbes(Plant* plant) : plant_(plant) {}
  TaskResult Run(const Eigen::Ref<const Eigen::VectorXd>& p,
                 const Eigen::Ref<const Eigen::VectorXd>& u, const std::string& purpose) override {
    CheckProbePurpose(purpose);
    ++runs;
    return plant_->Run(p, u);
  }
  long remaining() const override { return kUnlimited; }
  int runs = 0;

 private:
  Plant* plant_;
};

// Runs the learner on task p as the experiment loop does; returns the probes spent.
int LearnTask(Learner* learner, Plant* plant, const Eigen::VectorXd& p) {
  const Eigen::VectorXd u = learner->Propose(p);
  const TaskResult result = plant->Run(p, u);
  learner->Observe(p, u, result);
  PlantProbes probes(plant);
  learner->Explore(TaskRecord{p, u, result}, &probes);
  return probes.runs;
}

Json Options(const AffinePlant& plant, double mu) {
  return Json{{"nodes", plant.network().nodes_per_axis()},
              {"width", plant.network().width()},
              {"rho", 1e-3},
              {"mu", mu},
              {"ridge", 1e-12},
              {"fd_step", 1e-3}};
}

std::vector<Eigen::VectorXd> RandomTasks(int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::VectorXd> tasks;
  for (int i = 0; i < n; ++i) tasks.push_back(Eigen::Vector2d(rng.Uniform(), rng.Uniform()));
  return tasks;
}

TEST(ProbedGaussNewton, ExploreMeasuresEachTasksJacobianWithNuProbes) {
  AffinePlant plant(2, 3, 1);
  ProbedGaussNewton learner(Options(plant, 1e-6), LearnerContext::ForPlant(plant));
  const Eigen::Vector2d p(0.3, 0.7);
  EXPECT_EQ(LearnTask(&learner, &plant, p), 2);  // NU forward differences
  ASSERT_EQ(learner.tasks(), 1);
  // The plant is affine: forward differences are exact up to round-off.
  EXPECT_LT((learner.jacobian(0) - plant.G(p)).norm(), 1e-9 * plant.G(p).norm());
}

// With μ = 0 every solve is the least-squares K of the tasks seen (the ridge 1e-12 only
// makes it definite): min_K Σ_k ‖Z_k + G_k K Φ_k‖² + ρ‖KΦ_k‖², solved here on its own by
// dense normal equations in vec(K) (Kronecker products, not the learner's solver).
TEST(ProbedGaussNewton, ConvergesToTheLeastSquaresKOfTheTasksItSaw) {
  AffinePlant plant(2, 3, 4);
  ProbedGaussNewton learner(Options(plant, 0.0), LearnerContext::ForPlant(plant));
  const std::vector<Eigen::VectorXd> tasks = RandomTasks(40, 9);
  for (const Eigen::VectorXd& p : tasks) LearnTask(&learner, &plant, p);
  const RbfNetwork& net = plant.network();
  const int na = net.size(), nu = 2;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(nu * na, nu * na);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(nu * na);
  for (const Eigen::VectorXd& p : tasks) {
    const Eigen::VectorXd phi = net.Regressor(p);
    const Eigen::MatrixXd g = plant.G(p);
    Eigen::MatrixXd h = g.transpose() * g;
    h.diagonal().array() += 1e-3;
    Eigen::MatrixXd m(nu, nu * na);  // vec(KΦ) = (Φᵀ ⊗ I) vec(K)
    for (int j = 0; j < na; ++j)
      m.middleCols(nu * j, nu) = phi[j] * Eigen::MatrixXd::Identity(nu, nu);
    a += m.transpose() * h * m;
    b -= m.transpose() * (g.transpose() * plant.Z(p));
  }
  const Eigen::VectorXd k = a.ldlt().solve(b);
  const Eigen::Map<const Eigen::MatrixXd> expected(k.data(), nu, na);
  // Judged where it matters, on the feedforward at the tasks (K itself is determined only
  // up to the directions the tasks do not reach).
  for (const Eigen::VectorXd& p : tasks) {
    const Eigen::VectorXd want = expected * net.Regressor(p);
    EXPECT_LT((learner.Predict(p) - want).norm(), 1e-6 * (1 + want.norm()));
  }
}

TEST(ProbedGaussNewton, AStageGrowsTheNetworkAndCarriesTheFeedforwardOver) {
  AffinePlant plant(2, 3, 5);
  Json options = Options(plant, 1e-6);
  options["nodes"] = {2, 2};
  options["width"] = 0.8;
  options["stages"] = Json::array({{{"at", 12}, {"nodes", {5, 5}}, {"width", 0.4}}});
  ProbedGaussNewton learner(options, LearnerContext::ForPlant(plant));
  const std::vector<Eigen::VectorXd> tasks = RandomTasks(12, 3);
  for (int i = 0; i < 11; ++i) LearnTask(&learner, &plant, tasks[i]);
  EXPECT_EQ(learner.network().size(), 4);
  // What the 2 × 2 network's K gives at a few points, before the 12th task grows it.
  const std::vector<Eigen::VectorXd> probe_points = RandomTasks(5, 77);
  std::vector<Eigen::VectorXd> before;
  for (const Eigen::VectorXd& q : probe_points) before.push_back(learner.Predict(q));
  learner.AddTask(tasks[11], learner.Predict(tasks[11]),
                  plant.Run(tasks[11], learner.Predict(tasks[11])).y, plant.G(tasks[11]));
  EXPECT_EQ(learner.network().size(), 25);
  EXPECT_EQ(learner.weights().cols(), 25);
  // The 5 × 5 network holds a 2 × 2 one's smooth feedforward closely, and the solve after
  // the 12th task moves it by a bounded step (μ).
  for (std::size_t i = 0; i < probe_points.size(); ++i)
    EXPECT_LT((learner.Predict(probe_points[i]) - before[i]).norm(), 0.5 * (1 + before[i].norm()));
  // The saved state names no stage: the tasks kept say which network it is.
  ProbedGaussNewton restored(options, LearnerContext::ForPlant(plant));
  restored.LoadState(learner.SaveState());
  EXPECT_EQ(restored.network().size(), 25);
  for (const Eigen::VectorXd& q : probe_points) EXPECT_EQ(restored.Predict(q), learner.Predict(q));
}

// Records the inputs a refinement applies, on the plant.
class RecordingRefinement final : public Refinement {
 public:
  RecordingRefinement(Plant* plant, Eigen::VectorXd p, int budget)
      : plant_(plant), p_(std::move(p)), budget_(budget) {}
  TaskResult Apply(const Eigen::Ref<const Eigen::VectorXd>& u) override {
    applied.push_back(u);
    return plant_->Run(p_, u);
  }
  TaskResult Run(const Eigen::Ref<const Eigen::VectorXd>& p,
                 const Eigen::Ref<const Eigen::VectorXd>& u, const std::string&) override {
    applied.push_back(Eigen::VectorXd());
    return plant_->Run(p, u);
  }
  long remaining() const override { return budget_ - static_cast<long>(applied.size()); }
  std::vector<Eigen::VectorXd> applied;

 private:
  Plant* plant_;
  Eigen::VectorXd p_;
  int budget_;
};

// At a task it learned from, the nearest Jacobian is the plant's G, and on an affine plant
// Broyden's update keeps it so: every refinement run is the damped Gauss–Newton step
// U ← U − (GᵀG + (ρ + μ_r)I)⁻¹ (GᵀY + ρU) from the best point so far.
TEST(ProbedGaussNewton, RefinementStepsAreDampedGaussNewtonStepsWithTheNearestJacobian) {
  AffinePlant plant(2, 3, 6);
  Json options = Options(plant, 1e-6);
  options["refine_mu"] = 0.05;
  ProbedGaussNewton learner(options, LearnerContext::ForPlant(plant));
  const std::vector<Eigen::VectorXd> tasks = RandomTasks(6, 8);
  for (const Eigen::VectorXd& p : tasks) LearnTask(&learner, &plant, p);
  const Eigen::VectorXd& p = tasks[2];
  // Run 1 away from the optimum (the fit holds six tasks exactly), so that steps are taken.
  const Eigen::VectorXd u1 = learner.Predict(p) + Eigen::Vector2d(0.5, -0.3);
  const TaskResult first = plant.Run(p, u1);
  RecordingRefinement refinement(&plant, p, 3);
  learner.Refine(TaskRecord{p, u1, first}, &refinement);
  ASSERT_EQ(refinement.applied.size(), 3u);
  const Eigen::MatrixXd g = plant.G(p);
  Eigen::MatrixXd a = g.transpose() * g;
  a.diagonal().array() += 1e-3 + 0.05;
  Eigen::VectorXd u = u1;
  for (const Eigen::VectorXd& applied : refinement.applied) {
    const Eigen::VectorXd y = g * u + plant.Z(p);
    const Eigen::VectorXd next = u - a.ldlt().solve(g.transpose() * y + 1e-3 * u);
    EXPECT_LT((applied - next).norm(), 1e-8 * (1 + next.norm()));
    u = next;  // each step lowers this convex cost: the best point is the last
  }
  // The closed-form optimum is approached (a damped step contracts towards it).
  EXPECT_LT((u - plant.Optimum(p, 1e-3)).norm(), (u1 - plant.Optimum(p, 1e-3)).norm());
}

// The affine plant behind a saturation of its inputs, |U_i| ≤ 0.05, as a drive's torque
// limit: where a weight is saturated it has no effect, and Y(U) is only piecewise smooth.
class SaturatedPlant final : public Plant {
 public:
  explicit SaturatedPlant(AffinePlant inner) : inner_(std::move(inner)) {}
  std::string name() const override { return "saturated"; }
  int nu() const override { return inner_.nu(); }
  int ny() const override { return inner_.ny(); }
  const TaskBox& task_box() const override { return inner_.task_box(); }
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<SaturatedPlant>(*this); }

 private:
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory*,
                TaskResult* result) override {
    *result = inner_.Run(p, u.cwiseMax(-0.05).cwiseMin(0.05));
  }
  AffinePlant inner_;
};

TEST(ProbedGaussNewton, ItsReportSaysWhenMeasuredJacobiansHaveInputsWithNoEffect) {
  AffinePlant smooth(3, 5, 7);
  SaturatedPlant saturated(smooth);
  for (Plant* plant : std::vector<Plant*>{&smooth, &saturated}) {
    ProbedGaussNewton learner(Options(smooth, 1e-6), LearnerContext::ForPlant(*plant));
    for (const Eigen::VectorXd& p : RandomTasks(20, 3)) LearnTask(&learner, plant, p);
    const Json report = learner.Report();
    EXPECT_EQ(report.at("tasks"), 20);
    if (plant == &smooth) {
      EXPECT_EQ(report.at("tasks_with_dead_inputs"), 0) << report;
      EXPECT_FALSE(report.contains("note")) << report;
      continue;
    }
    // The optimum lies outside the limits (|U*| ≫ 0.05), so the solve pushes weights into
    // saturation and their probes measure nothing.
    EXPECT_GT(smooth.Optimum(Eigen::Vector2d(0.5, 0.5), 1e-3).cwiseAbs().maxCoeff(), 0.1);
    EXPECT_GT(report.at("tasks_with_dead_inputs").get<int>(), 0) << report;
    EXPECT_NE(report.at("note").get<std::string>().find("inputs with no effect"), std::string::npos)
        << report;
    EXPECT_TRUE(learner.weights().allFinite());
  }
}

TEST(ProbedGaussNewton, BadStagesAreRefusedNamingTheField) {
  AffinePlant plant(2, 3, 1);
  const LearnerContext c = LearnerContext::ForPlant(plant);
  EXPECT_EQ(ErrorOf([&] {
              ProbedGaussNewton({{"stages", 3}}, c);
            }),
            "learner 'probed_gauss_newton': option 'stages' = 3: must be an array of "
            "{\"at\", \"nodes\", \"width\"}");
  EXPECT_EQ(ErrorOf([&] {
              ProbedGaussNewton({{"stages", {{{"nodes", {2, 2}}}}}}, c);
            }),
            "learner 'probed_gauss_newton': option 'stages[0].at' = null: is required: the tasks "
            "from which the stage holds");
  const Json twice = Json::array({{{"at", 5}}, {{"at", 5}}});
  EXPECT_NE(ErrorOf([&] {
              ProbedGaussNewton({{"stages", twice}}, c);
            }).find("stages[1].at"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ProbedGaussNewton({{"stages", {{{"at", 5}, {"nodez", 1}}}}}, c);
            }).find("stages[0].nodez"),
            std::string::npos);
}

}  // namespace
}  // namespace probed_gauss_newton_test
}  // namespace taskff
