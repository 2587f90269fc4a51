// R against learning runs (src/experiments/runs_plot.h): the budgets, a learner's R at its
// last checkpoint within a budget, an oracle's at every budget and marked as one.
#include "src/experiments/runs_plot.h"

#include <gtest/gtest.h>

#include <cmath>

namespace taskff {
namespace runs_plot_test {
namespace {

const RunsSeries kLearner{"probed", {{0, 1.0}, {299, 21.35}, {988, 35.45}, {2990, 40.94}}};
const RunsSeries kOffline{"best_fit", {{220200, 43.86}}};
const RunsSeries kOracle{"ceiling", {{0, 115.24}}, true};

TEST(RunsPlot, BudgetsRunFromAHundredInStepsOfThreeAndTenThirdsToTheMostSpent) {
  EXPECT_EQ(RunBudgets({kLearner}), (std::vector<double>{100, 300, 1000, 3000}));
  EXPECT_EQ(RunBudgets({kLearner, kOffline}).back(), 300000);
  EXPECT_EQ(RunBudgets({kOracle}), std::vector<double>{100});  // an oracle sets no budget
}

TEST(RunsPlot, ALearnersRIsItsLastCheckpointWithinTheBudget) {
  EXPECT_DOUBLE_EQ(ReductionWithin(kLearner, 100), 1.0);
  EXPECT_DOUBLE_EQ(ReductionWithin(kLearner, 299), 21.35);
  EXPECT_DOUBLE_EQ(ReductionWithin(kLearner, 987), 21.35);
  EXPECT_DOUBLE_EQ(ReductionWithin(kLearner, 1e6), 40.94);
  EXPECT_TRUE(std::isnan(ReductionWithin(kOffline, 200000)));  // not spent so little
  EXPECT_DOUBLE_EQ(ReductionWithin(kOracle, 100), 115.24);
}

TEST(RunsPlot, TheBudgetTableMarksAnOracleAndShowsADashWhereNothingWasSpent) {
  const std::string md = BudgetTable({kLearner, kOffline, kOracle});
  EXPECT_NE(md.find("| learning runs at most | R probed | R best_fit | R ceiling ‡ |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 1000 | 35.45 | — | 115.24 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 300 000 | 40.94 | 43.86 | 115.24 |"), std::string::npos) << md;
  EXPECT_NE(md.find("‡ an oracle"), std::string::npos) << md;
  EXPECT_EQ(BudgetTable({kLearner}).find("‡"), std::string::npos);
}

}  // namespace
}  // namespace runs_plot_test
}  // namespace taskff
