#include "learners/best_fit.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cstdio>
#include <filesystem>

#include "src/io/files.h"
#include "src/plants/arm_plant.h"
#include "tests/affine_plant.h"
#include "tests/learn_util.h"
#include "tests/test_util.h"

namespace taskff {
namespace best_fit_test {
namespace {

using testing_util::AffinePlant;
using testing_util::ErrorOf;
using testing_util::WithAffineModel;

// min_K Σ_i ‖Z_i + G_i K Φ_i‖² + ρ‖KΦ_i‖², written out with explicit Kronecker products:
// vec(G K Φ) = (Φᵀ ⊗ G) vec(K).
Eigen::MatrixXd LeastSquaresK(const AffinePlant& plant, const RbfNetwork& net,
                              const Eigen::MatrixXd& points, double rho) {
  const int nu = plant.nu(), na = net.size(), n = nu * na;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::VectorXd p = points.col(i), phi = net.Regressor(p);
    Eigen::MatrixXd x(plant.ny(), n), u(nu, n);
    for (int j = 0; j < na; ++j) {
      x.middleCols(nu * j, nu) = phi[j] * plant.G(p);
      u.middleCols(nu * j, nu) = phi[j] * Eigen::MatrixXd::Identity(nu, nu);
    }
    a += x.transpose() * x + rho * u.transpose() * u;
    b -= x.transpose() * plant.Z(p);
  }
  const Eigen::VectorXd k = a.ldlt().solve(b);
  return Eigen::Map<const Eigen::MatrixXd>(k.data(), nu, na);
}

Json Options() {
  return Json{{"nodes", {3, 3}}, {"width", 0.5},   {"rho", 1e-3},       {"training", 60},
              {"damping", 1e-9}, {"ridge", 1e-14}, {"tolerance", 1e-12}};
}

TEST(BestFit, ReturnsTheLeastSquaresKOfItsTrainingTasksOnAnAffinePlant) {
  // The affine plant has G and Z in the span of a 3 × 3 network of width 0.75; best_fit
  // fits a narrower network (0.5), so the floor is not zero: K* is a real compromise.
  AffinePlant plant(2, 5, 17);
  const BestFit fit(Options(), WithAffineModel(plant));
  const Eigen::MatrixXd expected = LeastSquaresK(plant, fit.network(), fit.training(), 1e-3);
  const double err = (fit.weights() - expected).norm() / expected.norm();
  std::printf(
      "best_fit vs least-squares K*: relative error %.2e after %d iterations; mean |Y| %.4f → "
      "%.4f\n",
      err, fit.report().iterations, fit.report().mean_norm_y.front(),
      fit.report().mean_norm_y.back());
  EXPECT_LT(err, 1e-8);
  EXPECT_TRUE(fit.report().converged);
  EXPECT_GT(fit.report().mean_norm_y.back(), 1e-3);  // a floor, not an exact fit
  EXPECT_LT(fit.report().mean_norm_y.back(), fit.report().mean_norm_y.front());
}

// The damping must fall after every good step: held up (it grew by 4/3 per iteration
// before, the loop's ×4 running after an accepted step's ÷3), it stalls the fit. From a
// damping 100 times the largest curvature, each undamped-enough step must come.
TEST(BestFit, FromAHeavilyDampedStartTheDampingFallsAndTheFitConverges) {
  AffinePlant plant(2, 5, 17);
  Json o = Options();
  o["damping"] = 100.0;
  o["max_iterations"] = 40;
  // Stop on the gradient only, at 1e-11 of its start: this fit's round-off ends it at about
  // 4e-12, where no step lowers the cost any more (a stop by no descent, not convergence).
  o["gradient_tolerance"] = 1e-11;
  o["tolerance"] = 0.0;
  const BestFit fit(o, WithAffineModel(plant));
  const std::vector<double>& mu = fit.report().mu;
  ASSERT_GE(mu.size(), 3u);
  for (std::size_t i = 1; i < mu.size(); ++i) EXPECT_LT(mu[i], mu[i - 1]) << "step " << i;
  const Eigen::MatrixXd expected = LeastSquaresK(plant, fit.network(), fit.training(), 1e-3);
  EXPECT_TRUE(fit.report().converged) << fit.report().stopped_by;
  EXPECT_EQ(fit.report().stopped_by, "gradient");
  EXPECT_LT((fit.weights() - expected).norm(), 1e-8 * expected.norm());
  EXPECT_LT(fit.report().iterations, 40);
}

// Restoring a saved state (taskff eval, render) takes K and the report from it: no fit.
TEST(BestFit, RestoringASavedStateDoesNoOfflineWork) {
  AffinePlant plant(2, 5, 17);
  const BestFit fit(Options(), WithAffineModel(plant));
  LearnerContext c = WithAffineModel(plant);
  c.restoring = true;
  BestFit restored(Options(), c);
  EXPECT_EQ(restored.report().iterations, 0);  // nothing was computed
  EXPECT_EQ(restored.weights(), Eigen::MatrixXd::Zero(2, 9));
  restored.LoadState(fit.SaveState());
  EXPECT_EQ(restored.weights(), fit.weights());
  EXPECT_EQ(restored.report().cost, fit.report().cost);
  EXPECT_EQ(restored.Report(), fit.Report());
}

TEST(BestFit, TrainingTasksComeFromTheirOwnSeedInsideTheBox) {
  AffinePlant plant(2, 5, 17);
  const BestFit a(Options(), WithAffineModel(plant));
  Json other = Options();
  other["training_seed"] = 1;
  const BestFit b(other, WithAffineModel(plant));
  EXPECT_EQ(a.training().cols(), 60);
  EXPECT_NE(a.training(), b.training());
  EXPECT_GE(a.training().minCoeff(), 0.0);
  EXPECT_LT(a.training().maxCoeff(), 1.0);
  EXPECT_EQ(a.training(), BestFit(Options(), WithAffineModel(plant)).training());
}

TEST(BestFit, CachedResultIsReadBackIdentically) {
  AffinePlant plant(2, 5, 17);
  const std::string dir =
      testing_util::FreshTempDir("/best_fit_cache_" + std::to_string(::getpid()));
  const BestFit first(Options(), WithAffineModel(plant, dir));
  ASSERT_EQ(testing_util::EntriesOf(dir).size(), 1u);
  AffinePlant changed = plant;
  changed.PerturbJacobian(0.5, 3);  // same model_id: the cache must be what answers
  const BestFit second(Options(), WithAffineModel(changed, dir));
  EXPECT_EQ(second.weights(), first.weights());
  EXPECT_EQ(second.report().cost, first.report().cost);
  std::filesystem::remove_all(dir);
}

// On the arm (nonlinear in U): from K = 0 and from the converged K perturbed by 50 %
// (start_state), Gauss–Newton ends at one cost: the floor is a minimum, not where a
// crawl stopped.
TEST(BestFit, OnTheArmTwoStartsEndAtOneCost) {
  const ArmPlant arm;
  LearnerContext c = LearnerContext::ForPlant(arm);
  c.model = std::make_shared<ArmPlant>(arm);
  c.model_id = "arm";
  c.threads = 2;
  const Json o{
      {"nodes", {1, 1, 2}}, {"width", 3.0}, {"training", 4}, {"rho", 1e-7}, {"tolerance", 1e-8}};
  const BestFit zero_start(o, c);
  const std::string state =
      ::testing::TempDir() + "/best_fit_start_" + std::to_string(::getpid()) + ".json";
  WriteFileDurably(state, SealJson(kLearnerStateFormat, kLearnerStateVersion,
                                   Json{{"learner", zero_start.SaveState()}}));
  Json perturbed = o;
  perturbed["start_state"] = state;
  perturbed["start_perturbation"] = 0.5;
  const BestFit other_start(perturbed, c);
  const BestFitReport& a = zero_start.report();
  const BestFitReport& b = other_start.report();
  std::printf(
      "cost from K = 0: %.6g → %.10g (%d Jacobians, %s); from the perturbed K: %.6g → %.10g (%d, "
      "%s)\n",
      a.cost.front(), a.cost.back(), a.iterations, a.stopped_by.c_str(), b.cost.front(),
      b.cost.back(), b.iterations, b.stopped_by.c_str());
  EXPECT_TRUE(a.converged);
  EXPECT_TRUE(b.converged);
  EXPECT_GT(b.cost.front(), 2 * a.cost.back());  // the perturbation moved it well away
  EXPECT_NEAR(b.cost.back(), a.cost.back(), 1e-5 * a.cost.back());
  std::remove(state.c_str());
}

TEST(BestFit, NeedsAModelAndNamesBadOptions) {
  AffinePlant plant(2, 5, 17);
  EXPECT_EQ(ErrorOf([&] { BestFit(Options(), LearnerContext::ForPlant(plant)); }),
            "learner 'best_fit' needs the plant as its offline model");
  auto error = [&](const char* key, const Json& value) {
    Json o = Options();
    o[key] = value;
    return ErrorOf([&] { BestFit::CheckOptions(o, LearnerContext::ForPlant(plant)); });
  };
  EXPECT_EQ(error("training", 0), "learner 'best_fit': option 'training' = 0: must be ≥ 1");
  EXPECT_EQ(error("rho", -1), "learner 'best_fit': option 'rho' = -1.0: must be ≥ 0");
  EXPECT_EQ(error("damping", 0), "learner 'best_fit': option 'damping' = 0.0: must be positive");
  EXPECT_EQ(error("mu", 1e-6),
            "learner 'best_fit': option 'mu' = 1e-06: replaced by 'damping', the initial damping "
            "relative "
            "to the largest curvature");
  EXPECT_EQ(error("start_perturbation", 0.1),
            "learner 'best_fit': option 'start_perturbation' = 0.1: applies only with start_state");
  EXPECT_EQ(error("max_iterations", 0),
            "learner 'best_fit': option 'max_iterations' = 0: must be ≥ 1");
  EXPECT_EQ(error("fd_step", -1e-3),
            "learner 'best_fit': option 'fd_step' = -0.001: must be positive");
  EXPECT_EQ(error("trainig", 3),
            "learner 'best_fit': option 'trainig' = 3: unknown option (did you mean 'training'?)");
}

}  // namespace
}  // namespace best_fit_test
}  // namespace taskff
