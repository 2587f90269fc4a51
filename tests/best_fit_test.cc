#include "learners/best_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>

#include "tests/affine_plant.h"

namespace taskff {
namespace {

using testing_util::AffinePlant;
using testing_util::ErrorOf;

LearnerContext WithModel(const AffinePlant& plant, const std::string& cache = "") {
  LearnerContext c = LearnerContext::ForPlant(plant);
  c.model = std::make_shared<AffinePlant>(plant);
  c.model_id = "affine test plant";
  c.cache_dir = cache;
  c.threads = 2;
  return c;
}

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
              {"mu", 1e-12},     {"ridge", 1e-14}, {"tolerance", 1e-12}};
}

TEST(BestFit, ReturnsTheLeastSquaresKOfItsTrainingTasksOnAnAffinePlant) {
  // The affine plant has G and Z in the span of a 3 × 3 network of width 0.75; best_fit
  // fits a narrower network (0.5), so the floor is not zero: K* is a real compromise.
  AffinePlant plant(2, 5, 17);
  const BestFit fit(Options(), WithModel(plant));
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

TEST(BestFit, TrainingTasksComeFromTheirOwnSeedInsideTheBox) {
  AffinePlant plant(2, 5, 17);
  const BestFit a(Options(), WithModel(plant));
  Json other = Options();
  other["training_seed"] = 1;
  const BestFit b(other, WithModel(plant));
  EXPECT_EQ(a.training().cols(), 60);
  EXPECT_NE(a.training(), b.training());
  EXPECT_GE(a.training().minCoeff(), 0.0);
  EXPECT_LT(a.training().maxCoeff(), 1.0);
  EXPECT_EQ(a.training(), BestFit(Options(), WithModel(plant)).training());
}

TEST(BestFit, CachedResultIsReadBackIdentically) {
  AffinePlant plant(2, 5, 17);
  const std::string dir = ::testing::TempDir() + "/best_fit_cache_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const BestFit first(Options(), WithModel(plant, dir));
  ASSERT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);
  AffinePlant changed = plant;
  changed.PerturbJacobian(0.5, 3);  // same model_id: the cache must be what answers
  const BestFit second(Options(), WithModel(changed, dir));
  EXPECT_EQ(second.weights(), first.weights());
  EXPECT_EQ(second.report().cost, first.report().cost);
  std::filesystem::remove_all(dir);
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
  EXPECT_EQ(error("mu", 0), "learner 'best_fit': option 'mu' = 0.0: must be positive");
  EXPECT_EQ(error("max_iterations", 0),
            "learner 'best_fit': option 'max_iterations' = 0: must be ≥ 1");
  EXPECT_EQ(error("fd_step", -1e-3),
            "learner 'best_fit': option 'fd_step' = -0.001: must be positive");
  EXPECT_EQ(error("trainig", 3), "learner 'best_fit': option 'trainig' = 3: unknown option");
}

}  // namespace
}  // namespace taskff
