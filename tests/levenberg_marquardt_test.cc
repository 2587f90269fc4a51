// The one solver's iteration and damping rules, on scripted problems whose trials are
// accepted or rejected as the test says: the damping sequence of each rule, and every
// status.
#include "src/numerics/levenberg_marquardt.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <deque>

#include "tests/test_util.h"

namespace taskff {
namespace levenberg_marquardt_test {
namespace {

// Trials cost what the script says, in order (a cost ≥ the current one is a rejection);
// every μ asked for is recorded; the gain ratio is `ratio`.
class Scripted final : public LeastSquaresProblem {
 public:
  Scripted(std::deque<double> trials, double ratio = 1.0)
      : trials_(std::move(trials)), ratio_(ratio) {}
  double Linearize() override {
    return ++linearizations == fail_linearization_at ? std::nan("") : gradient_ /= 2;
  }
  bool SolveDamped(double mu) override {
    mus.push_back(mu);
    return true;
  }
  double TrialCost() override {
    const double c = trials_.front();
    trials_.pop_front();
    return c;
  }
  double GainRatio(double) const override { return ratio_; }
  void AcceptTrial() override { ++accepted; }
  double StepNorm() const override { return step; }
  double ParameterNorm() const override { return 1.0; }
  std::vector<double> mus;
  int accepted = 0;
  double step = 1.0;
  int linearizations = 0, fail_linearization_at = 0;

 private:
  std::deque<double> trials_;
  double ratio_;
  double gradient_ = 2;
};

LevenbergMarquardtOptions Options(LevenbergMarquardtOptions::Damping rule) {
  LevenbergMarquardtOptions o;
  o.damping = rule;
  o.initial_damping = 1.0;
  o.min_damping = 1e-6;
  o.cost_tolerance = 0;
  return o;
}

TEST(LevenbergMarquardt, GainRatioDampingFallsByAThirdAndClimbsEverFasterOnRejections) {
  // Accepted (ratio 1: μ / 3), then three rejections (μ × 2, × 4, × 8), then accepted.
  Scripted p({9, 10, 10, 10, 8, 7}, 1.0);
  LevenbergMarquardtOptions o = Options(LevenbergMarquardtOptions::Damping::kGainRatio);
  o.max_iterations = 3;
  const LevenbergMarquardtSummary s = MinimizeLeastSquares(&p, 10, o);
  ASSERT_EQ(p.mus.size(), 6u);
  EXPECT_DOUBLE_EQ(p.mus[0], 1.0);
  EXPECT_DOUBLE_EQ(p.mus[1], 1.0 / 3);
  EXPECT_DOUBLE_EQ(p.mus[2], 2.0 / 3);
  EXPECT_DOUBLE_EQ(p.mus[3], 8.0 / 3);
  EXPECT_DOUBLE_EQ(p.mus[4], 64.0 / 3);
  EXPECT_DOUBLE_EQ(p.mus[5], 64.0 / 9);
  EXPECT_EQ(s.status, LmStatus::kMaxIterations);
  EXPECT_EQ(s.cost, std::vector<double>({10, 9, 8, 7}));
  EXPECT_EQ(s.damping, std::vector<double>({1.0, 64.0 / 3, 64.0 / 9}));
}

TEST(LevenbergMarquardt, APoorModelKeepsTheGainRatioDampingAndItNeverFallsBelowItsFloor) {
  Scripted poor({9}, 0.5);  // r = 1/2: 1 − (2r − 1)³ = 1, μ kept
  LevenbergMarquardtOptions o = Options(LevenbergMarquardtOptions::Damping::kGainRatio);
  o.max_iterations = 1;
  MinimizeLeastSquares(&poor, 10, o);
  ASSERT_EQ(poor.mus.size(), 1u);
  std::deque<double> falling;
  for (int i = 0; i < 40; ++i) falling.push_back(10 - 0.1 * i);
  Scripted steps(falling, 1.0);
  o.max_iterations = 39;
  MinimizeLeastSquares(&steps, 10.05, o);
  EXPECT_DOUBLE_EQ(steps.mus.back(), 1e-6);  // (1/3)^38 would be far below
}

TEST(LevenbergMarquardt, FixedFactorsDampingIsAThirdAndFourTimes) {
  Scripted p({9, 10, 10, 8}, 0.123);  // the ratio plays no part
  LevenbergMarquardtOptions o = Options(LevenbergMarquardtOptions::Damping::kFixedFactors);
  o.max_iterations = 2;
  MinimizeLeastSquares(&p, 10, o);
  EXPECT_EQ(p.mus, std::vector<double>({1.0, 1.0 / 3, 4.0 / 3, 16.0 / 3}));
}

TEST(LevenbergMarquardt, EveryStatus) {
  LevenbergMarquardtOptions o = Options(LevenbergMarquardtOptions::Damping::kFixedFactors);
  {  // a decrease of 1e-3 of the cost, with the tolerance 1e-2: converged by the cost
    Scripted p({9.99});
    o.cost_tolerance = 1e-2;
    const auto s = MinimizeLeastSquares(&p, 10, o);
    EXPECT_EQ(s.status, LmStatus::kCostConverged);
    EXPECT_TRUE(s.converged());
    o.cost_tolerance = 0;
  }
  {  // every attempt rejected: no descent, not converged
    Scripted p(std::deque<double>(12, 11));
    const auto s = MinimizeLeastSquares(&p, 10, o);
    EXPECT_EQ(s.status, LmStatus::kNoDescent);
    EXPECT_FALSE(s.converged());
    EXPECT_EQ(p.mus.size(), 12u);
    EXPECT_EQ(p.accepted, 0);
  }
  {  // the gradient halves at each linearization: 1/8 of the first at the fourth
    Scripted p(std::deque<double>({9, 8, 7, 6}));
    o.gradient_tolerance = 0.2;
    const auto s = MinimizeLeastSquares(&p, 10, o);
    EXPECT_EQ(s.status, LmStatus::kGradientConverged);
    EXPECT_EQ(s.iterations, 4);
    EXPECT_EQ(s.gradient, std::vector<double>({1, 0.5, 0.25, 0.125}));
    o.gradient_tolerance = 0;
  }
  {  // a step of 1e-9 of the parameters
    Scripted p({9});
    p.step = 1e-9;
    o.step_tolerance = 1e-8;
    EXPECT_EQ(MinimizeLeastSquares(&p, 10, o).status, LmStatus::kStepConverged);
    o.step_tolerance = 0;
  }
  {  // a start that cannot be evaluated
    Scripted p({});
    EXPECT_EQ(MinimizeLeastSquares(&p, INFINITY, o).status, LmStatus::kFailed);
  }
  {  // a linearization that fails (a perturbed run diverged): no solve of a model it lacks
    Scripted p({9, 8});
    p.fail_linearization_at = 2;
    const auto s = MinimizeLeastSquares(&p, 10, o);
    EXPECT_EQ(s.status, LmStatus::kNoLinearization);
    EXPECT_EQ(p.mus.size(), 1u);  // the first linearization's solve only
    EXPECT_EQ(s.cost.back(), 9);  // at the last accepted point
    EXPECT_STREQ(ToString(s.status), "no_linearization");
  }
  o.max_attempts = 0;
  Scripted p({});
  EXPECT_EQ(testing_util::ErrorOf([&] { MinimizeLeastSquares(&p, 1, o); }),
            "Levenberg–Marquardt options: max_attempts must be ≥ 1, got 0");
}

TEST(DampedStep, IsTheMinimizerOfTheDampedModel) {
  // s minimizes ‖Y + G s‖² + ρ‖U + s‖² + μ‖s‖²: its gradient there is zero.
  Eigen::MatrixXd g(5, 3);
  g << 1, 2, 0, 0, 1, 3, 2, 0, 1, 1, 1, 1, 0, 2, 1;
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(5, -1, 2), u = Eigen::Vector3d(0.5, -1, 2);
  const double rho = 0.1, mu = 0.3;
  DampedStep step(3);
  Eigen::VectorXd s(3);
  ASSERT_TRUE(step.Compute(g, y, u, rho, mu, s));
  const Eigen::VectorXd gradient = g.transpose() * (y + g * s) + rho * (u + s) + mu * s;
  EXPECT_LT(gradient.norm(), 1e-12);
  EXPECT_GT(s.norm(), 0.1);
}

}  // namespace
}  // namespace levenberg_marquardt_test
}  // namespace taskff
