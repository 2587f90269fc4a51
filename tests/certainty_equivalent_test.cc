#include "src/numerics/certainty_equivalent.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "src/numerics/random.h"
#include "tests/affine_plant.h"

namespace taskff {
namespace certainty_equivalent_test {
namespace {

using testing_util::AffinePlant;

// The cost of the header, written out term by term (the reference).
double Cost(const AffinePlant& plant, const Eigen::MatrixXd& points, const Eigen::MatrixXd& k,
            const Eigen::MatrixXd& k_old, const CertaintyEquivalentOptions& o) {
  double c = o.ridge * (k - k_old).squaredNorm();
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::VectorXd p = points.col(i);
    const Eigen::VectorXd phi = plant.network().Regressor(p), u = k * phi;
    c += (plant.Z(p) + plant.G(p) * u).squaredNorm() + o.rho * u.squaredNorm() +
         o.mu * ((k - k_old) * phi).squaredNorm();
  }
  return c;
}

Eigen::MatrixXd RandomPoints(int count, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd points(2, count);
  for (int i = 0; i < points.size(); ++i) points.data()[i] = rng.Uniform();
  return points;
}

CertaintyEquivalentSolver Filled(const AffinePlant& plant, const Eigen::MatrixXd& points) {
  CertaintyEquivalentSolver solver(plant.nu(), plant.network().size(), 2);  // grows
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::VectorXd p = points.col(i);
    solver.Add(plant.network().Regressor(p), plant.G(p), plant.Z(p));
  }
  return solver;
}

TEST(CertaintyEquivalent, ExactModelGivesTheClosedFormMinimizer) {
  // With the true G, Z and μ = 0, one solve must give K* = argmin Σ‖Z + GKΦ‖² + ρ‖KΦ‖²
  // (+ ε‖K‖²), whose gradient vanishes: Σ_k (G_kᵀ(Z_k + G_kK*Φ_k) + ρK*Φ_k)Φ_kᵀ + εK* = 0.
  AffinePlant plant(2, 4, 7);
  const Eigen::MatrixXd points = RandomPoints(40, 1);
  CertaintyEquivalentSolver solver = Filled(plant, points);
  const CertaintyEquivalentOptions o{1e-3, 0.0, 1e-12};
  const Eigen::MatrixXd k_old = Eigen::MatrixXd::Zero(2, 9);
  Eigen::MatrixXd k;
  ASSERT_TRUE(solver.Solve(o, k_old, &k));
  Eigen::MatrixXd gradient = o.ridge * k;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::VectorXd p = points.col(i), phi = plant.network().Regressor(p);
    const Eigen::MatrixXd g = plant.G(p);
    gradient += (g.transpose() * (plant.Z(p) + g * k * phi) + o.rho * k * phi) * phi.transpose();
  }
  std::printf("|gradient| at the solve = %.2e, |K| = %.2f\n", gradient.norm(), k.norm());
  EXPECT_LT(gradient.norm(), 1e-10 * k.norm());
  // Nine tasks of the span: with ρ → 0 each task's U is its own optimum U*(p).
  EXPECT_LT(solver.ModelCost(k, o.rho), Cost(plant, points, k_old, k_old, o));
}

TEST(CertaintyEquivalent, MatchesAKroneckerSolveWrittenOutAndIsAMinimum) {
  // An independent assembly of the normal equations with explicit Kronecker products, at
  // μ > 0 and K_old ≠ 0, and the cost is not lowered by any small perturbation.
  AffinePlant plant(3, 5, 9, {2, 3}, 0.6);
  const Eigen::MatrixXd points = RandomPoints(7, 2);
  CertaintyEquivalentSolver solver = Filled(plant, points);
  const CertaintyEquivalentOptions o{1e-2, 0.3, 1e-4};
  Rng rng(3);
  Eigen::MatrixXd k_old(3, 6);
  for (int i = 0; i < k_old.size(); ++i) k_old.data()[i] = rng.Uniform(-1, 1);
  Eigen::MatrixXd k;
  ASSERT_TRUE(solver.Solve(o, k_old, &k));

  const int n = 18;
  Eigen::MatrixXd a = o.ridge * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd b = o.ridge * Eigen::Map<const Eigen::VectorXd>(k_old.data(), n);
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::VectorXd p = points.col(i), phi = plant.network().Regressor(p);
    const Eigen::MatrixXd g = plant.G(p);
    Eigen::MatrixXd x(plant.ny(), n), u_of_k(3, n);  // vec(GKΦ) = (Φᵀ ⊗ G)vec(K)
    for (int j = 0; j < 6; ++j) {
      x.middleCols(3 * j, 3) = phi[j] * g;
      u_of_k.middleCols(3 * j, 3) = phi[j] * Eigen::MatrixXd::Identity(3, 3);
    }
    a += x.transpose() * x + (o.rho + o.mu) * u_of_k.transpose() * u_of_k;
    b += -x.transpose() * plant.Z(p) + o.mu * u_of_k.transpose() * (k_old * phi);
  }
  const Eigen::VectorXd expected = a.ldlt().solve(b);
  EXPECT_LT((Eigen::Map<const Eigen::VectorXd>(k.data(), n) - expected).norm(),
            1e-10 * expected.norm());
  const double c = Cost(plant, points, k, k_old, o);
  for (int t = 0; t < 20; ++t) {
    Eigen::MatrixXd dk(3, 6);
    for (int i = 0; i < dk.size(); ++i) dk.data()[i] = 1e-4 * rng.Uniform(-1, 1);
    EXPECT_GT(Cost(plant, points, k + dk, k_old, o), c);
  }
}

TEST(CertaintyEquivalent, OneTaskGivesThePapersStepAtThatTask) {
  // |S| = 1: the change at the task, (K − K_old)Φ, is s = −((ρ+μ)I + GᵀG)⁻¹(GᵀŶ + ρU0)
  // of [T 52], with Ŷ = GU0 + Z and U0 = K_oldΦ (ε → 0).
  AffinePlant plant(2, 3, 5);
  const Eigen::Vector2d p(0.3, 0.6);
  const Eigen::VectorXd phi = plant.network().Regressor(p);
  CertaintyEquivalentSolver solver(2, 9);
  solver.Add(phi, plant.G(p), plant.Z(p));
  const CertaintyEquivalentOptions o{1e-3, 1e-2, 1e-13};
  const Eigen::MatrixXd k_old = Eigen::MatrixXd::Constant(2, 9, 0.1);
  Eigen::MatrixXd k;
  ASSERT_TRUE(solver.Solve(o, k_old, &k));
  const Eigen::MatrixXd g = plant.G(p);
  const Eigen::VectorXd u0 = k_old * phi, yhat = g * u0 + plant.Z(p);
  Eigen::MatrixXd m = g.transpose() * g;
  m.diagonal().array() += o.rho + o.mu;
  const Eigen::VectorXd s = -m.ldlt().solve(g.transpose() * yhat + o.rho * u0);
  EXPECT_LT(((k - k_old) * phi - s).norm(), 1e-8 * s.norm());
}

TEST(CertaintyEquivalent, EmptySetLeavesKAlone) {
  CertaintyEquivalentSolver solver(2, 3);
  Eigen::MatrixXd k = Eigen::MatrixXd::Ones(2, 3);
  EXPECT_FALSE(solver.Solve(CertaintyEquivalentOptions{}, k, &k));
  EXPECT_EQ(k, Eigen::MatrixXd::Ones(2, 3));
}

}  // namespace
}  // namespace certainty_equivalent_test
}  // namespace taskff
