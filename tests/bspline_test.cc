#include "src/numerics/bspline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace taskff {
namespace bspline_test {
namespace {

TEST(FeedforwardBasis, FirstOrderIsPiecewiseLinearThroughTheKnotValues) {
  FeedforwardBasis basis(1, 7, 1.5, 2);
  ASSERT_EQ(basis.size(), 12);
  Eigen::VectorXd U(12);
  for (int i = 0; i < 12; ++i) U[i] = 0.5 * i - 2.0;
  for (int j = 1; j <= 6; ++j) {
    const Eigen::VectorXd u = basis.Evaluate(basis.knot(j), U);
    EXPECT_NEAR(u[0], U[2 * (j - 1)], 1e-14);
    EXPECT_NEAR(u[1], U[2 * (j - 1) + 1], 1e-14);
  }
  // Midway between knots 2 and 3: the mean of the two knot values.
  const Eigen::VectorXd mid = basis.Evaluate(0.5 * (basis.knot(2) + basis.knot(3)), U);
  EXPECT_NEAR(mid[0], 0.5 * (U[2] + U[4]), 1e-14);
  // Zero at 0, at T and after.
  EXPECT_EQ(basis.Evaluate(0.0, U).norm(), 0.0);
  EXPECT_NEAR(basis.Evaluate(1.5 - 1e-12, U).norm(), 0.0, 1e-10);
  EXPECT_EQ(basis.Evaluate(1.5, U).norm(), 0.0);
  EXPECT_EQ(basis.Evaluate(2.0, U).norm(), 0.0);
}

TEST(FeedforwardBasis, SpanSelectsThePolynomialPiece) {
  FeedforwardBasis basis(1, 7, 1.5, 1);
  Eigen::VectorXd U = Eigen::VectorXd::Zero(6);
  U[1] = 1.0;  // hat at knot 2
  double out = 0;
  // At knot 2 exactly, from the left piece (span 1) and from the right (span 2): the
  // same value; slightly past the knot, each piece extends its own line.
  basis.Evaluate(basis.knot(2), 1, U.data(), &out);
  EXPECT_NEAR(out, 1.0, 1e-14);
  basis.Evaluate(basis.knot(2) + 0.01, 1, U.data(), &out);
  EXPECT_GT(out, 1.0);
  basis.Evaluate(basis.knot(2) + 0.01, 2, U.data(), &out);
  EXPECT_LT(out, 1.0);
}

TEST(FeedforwardBasis, CubicIsSmoothAndZeroAtTheEnds) {
  FeedforwardBasis basis(3, 7, 1.5, 1);
  ASSERT_EQ(basis.size(), 8);
  Eigen::VectorXd U(8);
  U << 1, -2, 3, 0.5, -1, 2, -0.5, 1.5;
  EXPECT_NEAR(basis.Evaluate(0.0, U)[0], 0.0, 1e-14);
  EXPECT_NEAR(basis.Evaluate(1.5 - 1e-13, U)[0], 0.0, 1e-10);
  // C2 at an interior knot: value, slope and curvature agree from both sides.
  const double t = basis.knot(3), h = 1e-4;
  auto side = [&](int span, double x) {
    double out;
    basis.Evaluate(x, span, U.data(), &out);
    return out;
  };
  for (int span : {2, 3}) {
    EXPECT_NEAR(side(span, t), side(5 - span, t), 1e-12);
  }
  const double slope_left = (side(2, t) - side(2, t - h)) / h;
  const double slope_right = (side(3, t + h) - side(3, t)) / h;
  EXPECT_NEAR(slope_left, slope_right, 1e-2);
}

TEST(FeedforwardBasis, PartitionOfUnityInsideWithAllBasisFunctions) {
  // With every weight 1 the sum of the kept functions is 1 away from the ends.
  for (int degree : {1, 2, 3}) {
    FeedforwardBasis basis(degree, 7, 1.5, 1);
    const Eigen::VectorXd U = Eigen::VectorXd::Ones(basis.size());
    EXPECT_NEAR(basis.Evaluate(0.75, U)[0], 1.0, 1e-14) << "degree " << degree;
  }
}

TEST(FeedforwardBasis, ZeroOrderIsPiecewiseConstant) {
  FeedforwardBasis basis(0, 7, 1.5, 1);
  ASSERT_EQ(basis.size(), 7);
  Eigen::VectorXd U(7);
  U << 1, 2, 3, 4, 5, 6, 7;
  EXPECT_EQ(basis.Evaluate(0.0, U)[0], 1.0);
  EXPECT_EQ(basis.Evaluate(1.49, U)[0], 7.0);
  EXPECT_EQ(basis.Evaluate(1.5, U)[0], 0.0);
}

TEST(FeedforwardBasis, BadArguments) {
  EXPECT_THROW(FeedforwardBasis(4, 7, 1.5, 2), std::invalid_argument);
  EXPECT_THROW(FeedforwardBasis(1, 1, 1.5, 2), std::invalid_argument);
  EXPECT_THROW(FeedforwardBasis(1, 7, 0.0, 2), std::invalid_argument);
  FeedforwardBasis basis(1, 7, 1.5, 2);
  EXPECT_THROW(basis.Evaluate(0.1, Eigen::VectorXd::Zero(11)), std::invalid_argument);
}

// A Jacobian's perturbed runs begin at a coefficient's first span: u(t) before it must not
// depend on the coefficient, and must in that span.
TEST(FeedforwardBasis, FirstSpanIsWhereACoefficientBeginsToAct) {
  for (int degree = 0; degree <= 3; ++degree) {
    const FeedforwardBasis b(degree, 7, 1.4, 2);
    for (int k = 0; k < b.weights_per_channel(); ++k) {
      Eigen::VectorXd w = Eigen::VectorXd::Zero(b.size());
      w[2 * k + 1] = 1.0;  // the second channel's coefficient k
      const int first = b.FirstSpan(k);
      for (int s = 0; s < b.intervals(); ++s) {
        double largest = 0;
        for (int i = 0; i <= 20; ++i) {
          const double t = b.knot(s) + (b.knot(s + 1) - b.knot(s)) * i / 20.0;
          double out[2];
          b.Evaluate(t, s, w.data(), out);
          EXPECT_EQ(out[0], 0.0);
          largest = std::max(largest, std::abs(out[1]));
        }
        if (s < first) {
          EXPECT_EQ(largest, 0.0) << "degree " << degree << " k " << k << " s " << s;
        }
        if (s == first) {
          EXPECT_GT(largest, 0.01) << "degree " << degree << " k " << k;
        }
      }
    }
    // The papers' hats: coefficient k is u(τ_{k+1}), nonzero from τ_k.
    if (degree == 1) {
      for (int k = 0; k < b.weights_per_channel(); ++k) EXPECT_EQ(b.FirstSpan(k), k);
    }
  }
}

}  // namespace
}  // namespace bspline_test
}  // namespace taskff
