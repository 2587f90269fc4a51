// The illustrative example of [T V-B] for the adaptive learner: the paper's settings on
// the analytic plant, and the least-squares forms against the network's minimax bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "learners/adaptive_affine.h"
#include "src/plants/analytic_plant.h"
#include "tests/learn_util.h"

namespace taskff {
namespace adaptive_affine_illustrative_test {
namespace {

// The learner of the illustrative example [T V-B]: 6 × 6 Gaussian grid, d = 0.3,
// ρ = 4e-4, μ = 5ρ, Δ = 0.002, |ξ| ≤ 1/k.
Json IllustrativeOptions() {
  return Json{{"nodes", {6, 6}},   {"width", 0.3},      {"rho", 4e-4}, {"mu", 2e-3},
              {"deadzone", 0.002}, {"excitation", 1.0}, {"seed", 1}};
}

// The 200 tasks of the illustrative example [T V-B], uniform in the unit square.
void LearnIllustrative(AdaptiveAffine* learner, AnalyticPlant* plant) {
  Rng rng(2024);
  for (int k = 0; k < 200; ++k) {
    // Drawn one statement at a time: the order in which a call's arguments are evaluated
    // is unspecified (GCC and clang differ); p2 first is the order these tests were set on.
    const double p2 = rng.Uniform();
    const double p1 = rng.Uniform();
    const Eigen::Vector2d p(p1, p2);
    const Eigen::VectorXd u = learner->Propose(p);
    learner->Observe(p, u, plant->Run(p, u));
  }
}

TEST(AdaptiveAffine, IllustrativeExampleOfThePaper) {
  // [T V-B]: 6 × 6 Gaussian grid, d = 0.3, ρ = 0.0004, μ = 5ρ, Δ = 0.002, |ξ| ≤ 1/k,
  // p uniform in the unit square. After 200 tasks the largest |Y| over a fine grid
  // must be at least 40 times smaller than with U = 0 (the paper's figure).
  AnalyticPlant plant;
  AdaptiveAffine learner(IllustrativeOptions(), LearnerContext::ForPlant(plant));
  LearnIllustrative(&learner, &plant);
  double max_zero = 0, max_learned = 0, sum_zero = 0, sum_learned = 0;
  for (int i = 0; i <= 50; ++i) {
    for (int j = 0; j <= 50; ++j) {
      const Eigen::Vector2d p(i / 50.0, j / 50.0);
      const double y0 = std::abs(plant.Run(p, Eigen::VectorXd::Zero(1)).y[0]);
      const double y = std::abs(plant.Run(p, learner.Predict(p)).y[0]);
      max_zero = std::max(max_zero, y0);
      max_learned = std::max(max_learned, y);
      sum_zero += y0;
      sum_learned += y;
    }
  }
  std::printf(
      "illustrative: max|Y| with U = 0: %.4f, learned: %.5f, factor %.1f; mean|Y| "
      "factor %.1f\n",
      max_zero, max_learned, max_zero / max_learned, sum_zero / sum_learned);
  // The paper's factor 40 on the maximum is NOT reached: the largest errors sit at the
  // corners (1, 1) and (1, 0), where 200 uniform tasks leave the Gaussians little data;
  // the factor is 2.0 on the maximum and about 13 on the mean over the square. These
  // bounds guard what is reached (see the issue note); they are not the paper's claim.
  EXPECT_GE(max_zero / max_learned, 1.9);
  EXPECT_GE(sum_zero / sum_learned, 10.0);
}

// The 51 × 51 grid over the unit square of the illustrative example: Y = y0 + b U there
// (the plant is affine in U), as rows of the regressor b(p)Φ(p)ᵀ of a network's K.
struct IllustrativeGrid {
  Eigen::VectorXd y0, b;
  std::vector<Eigen::Vector2d> p;
  explicit IllustrativeGrid(AnalyticPlant* plant) {
    for (int i = 0; i <= 50; ++i) {
      for (int j = 0; j <= 50; ++j) p.emplace_back(i / 50.0, j / 50.0);
    }
    y0.resize(static_cast<Eigen::Index>(p.size()));
    b.resize(y0.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      y0[i] = plant->Run(p[i], Eigen::VectorXd::Zero(1)).y[0];
      b[i] = plant->Run(p[i], Eigen::VectorXd::Ones(1)).y[0] - y0[i];
    }
  }
};

// A lower bound on min_K max_i |Y_i| over the grid for a network, by Lawson's
// iteratively reweighted least squares: for any weights w ≥ 0 with Σw = 1 and any K,
// max_i |Y_i| ≥ (Σ w_i Y_i²)^½ ≥ min_K (Σ w_i Y_i²)^½, the weighted least-squares
// residual. Lawson's update w_i ← w_i |Y_i| / Σ w|Y| drives the bound up to the minimax
// value; *achieved receives the largest |Y| of the last K (an upper bound).
double MinimaxLowerBound(const IllustrativeGrid& grid, const RbfNetwork& net, double* achieved) {
  const Eigen::Index n = grid.y0.size();
  Eigen::MatrixXd x(n, net.size());
  for (Eigen::Index i = 0; i < n; ++i) x.row(i) = grid.b[i] * net.Regressor(grid.p[i]).transpose();
  Eigen::VectorXd w = Eigen::VectorXd::Constant(n, 1.0 / n);
  double bound = 0;
  for (int it = 0; it < 1500; ++it) {
    const Eigen::MatrixXd xtw = x.transpose() * w.asDiagonal();
    const Eigen::VectorXd k = -(xtw * x).ldlt().solve(xtw * grid.y0);
    const Eigen::VectorXd r = (grid.y0 + x * k).cwiseAbs();
    bound = std::max(bound, std::sqrt(w.dot(r.cwiseProduct(r))));
    *achieved = r.maxCoeff();
    w = w.cwiseProduct(r) / w.dot(r);
  }
  return bound;
}

TEST(AdaptiveAffineLs, IllustrativeExampleAndTheNetworksMinimaxBoundOnTheMaximum) {
  // [T V-B] settings (6 × 6, d = 0.3, ρ = 4e-4, μ = 5ρ, Δ = 0.002, |ξ| ≤ 1/k, 200 tasks),
  // with the RLS model and the certainty-equivalent control every task. The papers'
  // factor 40 on the largest |Y| over the square is out of reach of this network for ANY
  // K: no K has max|Y| below the minimax bound over the grid, a factor of 26.4 (README).
  AnalyticPlant plant;
  Json options = IllustrativeOptions();
  options.update(
      Json{{"model_update", "rls"}, {"control_update", "certainty_equivalent"}, {"ce_every", 1}});
  AdaptiveAffine learner(options, LearnerContext::ForPlant(plant));
  LearnIllustrative(&learner, &plant);
  const IllustrativeGrid grid(&plant);
  double max_learned = 0, sum_learned = 0;
  for (std::size_t i = 0; i < grid.p.size(); ++i) {
    const double y = std::abs(grid.y0[i] + grid.b[i] * learner.Predict(grid.p[i])[0]);
    max_learned = std::max(max_learned, y);
    sum_learned += y;
  }
  double achieved = 0;
  const double bound = MinimaxLowerBound(grid, learner.network(), &achieved);
  const double max_zero = grid.y0.cwiseAbs().maxCoeff();
  std::printf(
      "illustrative, least squares: max|Y| %.4f → %.4f (factor %.1f), mean |Y| factor %.1f; "
      "minimax of the "
      "network: ≥ %.5f (achieved %.5f): factor at most %.1f\n",
      max_zero, max_learned, max_zero / max_learned, grid.y0.cwiseAbs().sum() / sum_learned, bound,
      achieved, max_zero / bound);
  EXPECT_LT(achieved, 1.001 * bound);  // the bound is tight: Lawson converged
  EXPECT_LT(max_zero / bound, 40.0);   // the papers' 40 is beyond the network
  EXPECT_GE(max_learned, bound);       // no K beats the bound (a check of the bound)
  // The least-squares learner fits the mean: 43.6 on the mean |Y| (the projection: 11);
  // its largest |Y| stays at the corners, which 200 uniform tasks barely visit (factor
  // 2.1, as the projection's 2.0). These bounds guard what is reached.
  EXPECT_GT(grid.y0.cwiseAbs().sum() / sum_learned, 30.0);
  EXPECT_GT(max_zero / max_learned, 2.0);
}

}  // namespace
}  // namespace adaptive_affine_illustrative_test
}  // namespace taskff
