// The CUSUM change detector: quiet on a stationary error, an alarm soon after the error's
// level rises, and a saved state that continues identically.
#include "src/numerics/change_detector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "src/numerics/random.h"

namespace taskff {
namespace change_detector_test {
namespace {

// A prediction-error-like sequence: log-normal around `level` with the spread measured
// on the arm (sd 0.67 of the log; README), times `factor` from step `change` on.
std::vector<double> Errors(std::uint64_t seed, int n, int change, double factor) {
  Rng rng(seed);
  std::vector<double> x;
  for (int k = 1; k <= n; ++k)
    x.push_back(0.004 * std::exp(0.67 * rng.Normal()) * (k >= change ? factor : 1.0));
  return x;
}

std::vector<int> Alarms(const std::vector<double>& x, const CusumOptions& o = CusumOptions()) {
  CusumDetector d(o);
  std::vector<int> alarms;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (d.Step(x[k])) alarms.push_back(static_cast<int>(k) + 1);
  }
  return alarms;
}

TEST(ChangeDetector, QuietOnAStationaryError) {
  int alarms = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed)
    alarms += static_cast<int>(Alarms(Errors(seed, 600, 601, 1)).size());
  EXPECT_EQ(alarms, 0) << "false alarms in 20 runs of 600 steps";
}

TEST(ChangeDetector, AlarmsSoonAfterTheErrorRises) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const std::vector<int> a = Alarms(Errors(seed, 600, 300, 3.0));  // a threefold rise
    ASSERT_FALSE(a.empty()) << "seed " << seed;
    EXPECT_GE(a.front(), 300) << "seed " << seed;
    EXPECT_LE(a.front(), 340) << "seed " << seed;
  }
}

TEST(ChangeDetector, SkipsNonPositiveAndNonFiniteValues) {
  CusumDetector d{CusumOptions()};
  for (double x : {0.0, -1.0, std::nan(""), HUGE_VAL}) EXPECT_FALSE(d.Step(x));
  EXPECT_EQ(d.State()["steps"], 0);
}

TEST(ChangeDetector, SavedStateContinuesIdentically) {
  const std::vector<double> x = Errors(7, 400, 200, 3);
  CusumDetector a{CusumOptions()}, b{CusumOptions()};
  for (int k = 0; k < 150; ++k) a.Step(x[k]);
  b.SetState(a.State(), "state");
  for (int k = 150; k < 400; ++k) {
    ASSERT_EQ(a.Step(x[k]), b.Step(x[k])) << k;
    ASSERT_EQ(a.statistic(), b.statistic());
  }
  EXPECT_THROW(b.SetState(Json{{"S", -1}, {"level", 0}, {"steps", 0}}, "state"),
               std::invalid_argument);
  EXPECT_THROW(b.SetState(Json{{"S", 0}}, "state"), std::invalid_argument);
}

TEST(ChangeDetector, BadOptionsAreRefused) {
  CusumOptions o;
  o.threshold = 0;
  EXPECT_THROW(CusumDetector{o}, std::invalid_argument);
  o = CusumOptions();
  o.memory = 0.5;
  EXPECT_THROW(CusumDetector{o}, std::invalid_argument);
}

}  // namespace
}  // namespace change_detector_test
}  // namespace taskff
