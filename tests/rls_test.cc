#include "src/numerics/rls.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "src/numerics/random.h"
#include "src/numerics/svd.h"
#include "tests/test_util.h"

namespace taskff {
namespace rls_test {
namespace {

using testing_util::ErrorOf;

// The reference of SPEC §8: Θ = argmin Σ_k λ^(N−k)‖y_k − Θx_k‖² + λ^N δ‖Θ‖²_F, solved
// in batch: Θ (Σ_k w_k x_k x_kᵀ + λ^N δ I) = Σ_k w_k y_k x_kᵀ, w_k = λ^(N−k).
Eigen::MatrixXd BatchRidge(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, double lambda,
                           double delta) {
  const long n = x.cols();
  Eigen::MatrixXd a = std::pow(lambda, n) * delta * Eigen::MatrixXd::Identity(x.rows(), x.rows());
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(y.rows(), x.rows());
  for (long k = 0; k < n; ++k) {
    const double w = std::pow(lambda, n - 1 - k);
    a += w * x.col(k) * x.col(k).transpose();
    b += w * y.col(k) * x.col(k).transpose();
  }
  return a.ldlt().solve(b.transpose()).transpose();
}

struct Data {
  Eigen::MatrixXd x, y;
};

// Regressors that overlap strongly, like Gaussian RBFs, and noisy outputs of a random Θ.
Data RandomData(int m, int n, int count, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd theta(m, n);
  for (int i = 0; i < theta.size(); ++i) theta.data()[i] = rng.Uniform(-1, 1);
  Data d{Eigen::MatrixXd(n, count), Eigen::MatrixXd(m, count)};
  for (int k = 0; k < count; ++k) {
    const double c = rng.Uniform(0, n);
    for (int j = 0; j < n; ++j) d.x(j, k) = std::exp(-(j - c) * (j - c) / 4.0);
    for (int i = 0; i < m; ++i) d.y(i, k) = theta.row(i).dot(d.x.col(k)) + 0.1 * rng.Normal();
  }
  return d;
}

Eigen::MatrixXd RunRls(const Data& d, const RlsOptions& o, RecursiveLeastSquares* rls = nullptr) {
  RecursiveLeastSquares local(static_cast<int>(d.y.rows()), static_cast<int>(d.x.rows()), o);
  if (rls == nullptr) rls = &local;
  Eigen::MatrixXd theta = Eigen::MatrixXd::Zero(d.y.rows(), d.x.rows());
  Eigen::VectorXd e(d.y.rows());
  for (Eigen::Index k = 0; k < d.x.cols(); ++k) {
    EXPECT_EQ(rls->Update(theta, d.x.col(k), d.y.col(k), e), RlsStatus::kUpdated);
  }
  return theta;
}

TEST(Rls, EqualsTheBatchRidgeSolutionWithoutForgetting) {
  const Data d = RandomData(4, 12, 300, 1);
  const RlsOptions o{1.0, 1e-2, 0.0};
  const Eigen::MatrixXd expected = BatchRidge(d.x, d.y, 1.0, 1e-2);
  const double err = (RunRls(d, o) - expected).cwiseAbs().maxCoeff();
  std::printf("λ = 1: max |Θ_rls − Θ_batch| = %.2e (|Θ| ~ %.2f)\n", err,
              expected.cwiseAbs().maxCoeff());
  EXPECT_LT(err, 1e-9);
}

TEST(Rls, EqualsTheWeightedBatchSolutionWithForgetting) {
  const Data d = RandomData(3, 10, 200, 2);
  for (const double lambda : {0.99, 0.95}) {
    const RlsOptions o{lambda, 1e-1, 0.0};
    const double err = (RunRls(d, o) - BatchRidge(d.x, d.y, lambda, 1e-1)).cwiseAbs().maxCoeff();
    std::printf("λ = %.2f: max |Θ_rls − Θ_batch| = %.2e\n", lambda, err);
    EXPECT_LT(err, 1e-9) << "λ = " << lambda;
  }
}

TEST(Rls, CovarianceStaysSymmetricPositiveDefiniteAndEqualsTheInverseGram) {
  const Data d = RandomData(2, 15, 2000, 3);
  const RlsOptions o{0.98, 1e-3, 0.0};
  RecursiveLeastSquares rls(2, 15, o);
  RunRls(d, o, &rls);
  const Eigen::MatrixXd p = rls.Covariance();
  EXPECT_EQ((p - p.transpose()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(p).info(), Eigen::Success);
  // P = (Σ_k λ^(N−k) x_k x_kᵀ + λ^N δ I)⁻¹.
  Eigen::MatrixXd gram = std::pow(0.98, 2000) * 1e-3 * Eigen::MatrixXd::Identity(15, 15);
  for (int k = 0; k < 2000; ++k)
    gram += std::pow(0.98, 1999 - k) * d.x.col(k) * d.x.col(k).transpose();
  // The Gram matrix of these overlapping regressors has a condition number near 1e8, so
  // P·Gram − I is at the round-off of that inverse, not at machine precision.
  const double err = ((p * gram) - Eigen::MatrixXd::Identity(15, 15)).cwiseAbs().maxCoeff();
  std::printf("after 2000 steps at λ = 0.98: max |P·Gram − I| = %.1e, cond(Gram) = %.1e\n", err,
              ConditionNumber(gram));
  EXPECT_LT(err, 1e-6);
}

TEST(Rls, DeadzoneSkipsTheStepEntirely) {
  RecursiveLeastSquares rls(1, 2, RlsOptions{0.9, 1.0, 0.5});
  Eigen::MatrixXd theta = Eigen::MatrixXd::Zero(1, 2);
  Eigen::VectorXd e(1);
  const Eigen::MatrixXd p0 = rls.Covariance();
  EXPECT_EQ(rls.Update(theta, Eigen::Vector2d(1, 0), Eigen::VectorXd::Constant(1, 0.4), e),
            RlsStatus::kInsideDeadzone);
  EXPECT_EQ(theta.norm(), 0.0);
  EXPECT_EQ(rls.Covariance(), p0);  // no forgetting either
  EXPECT_EQ(rls.Update(theta, Eigen::Vector2d(1, 0), Eigen::VectorXd::Constant(1, 0.6), e),
            RlsStatus::kUpdated);
  EXPECT_NEAR(theta(0, 0), 0.6 / (0.9 + 1.0), 1e-15);  // g = P x / (λ + xᵀPx)
}

TEST(Rls, RejectsANonFiniteRegressorAndKeepsItsState) {
  RecursiveLeastSquares rls(1, 2, RlsOptions{});
  Eigen::MatrixXd theta = Eigen::MatrixXd::Constant(1, 2, 0.5);
  const Eigen::MatrixXd p0 = rls.Covariance();
  EXPECT_EQ(rls.UpdateWithError(theta, Eigen::Vector2d(NAN, 1), Eigen::VectorXd::Constant(1, 1.0)),
            RlsStatus::kRejected);
  EXPECT_EQ(theta, Eigen::MatrixXd::Constant(1, 2, 0.5));
  EXPECT_EQ(rls.Covariance(), p0);
}

TEST(Rls, BadOptionsAreNamed) {
  EXPECT_EQ(ErrorOf([] {
              RecursiveLeastSquares(1, 1, RlsOptions{1.5, 1, 0});
            }),
            "recursive least squares: forgetting must be in (0, 1], got 1.5");
  EXPECT_EQ(ErrorOf([] {
              RecursiveLeastSquares(1, 1, RlsOptions{1, 0, 0});
            }),
            "recursive least squares: delta must be positive, got 0");
  EXPECT_EQ(ErrorOf([] {
              RecursiveLeastSquares(1, 1, RlsOptions{1, 1, -1});
            }),
            "recursive least squares: deadzone must be ≥ 0, got -1");
}

}  // namespace
}  // namespace rls_test
}  // namespace taskff
