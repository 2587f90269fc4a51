// Tests of the names' suggestions (src/io/text.h): the edit distance and what an error
// about an unknown name adds.
#include "src/io/text.h"

#include <gtest/gtest.h>

#include <cmath>

namespace taskff {
namespace text_test {
namespace {

TEST(Suggestion, TheEditDistanceCountsEditsAndATranspositionAsOne) {
  EXPECT_EQ(EditDistance("rho", "rho"), 0);
  EXPECT_EQ(EditDistance("rhoo", "rho"), 1);
  EXPECT_EQ(EditDistance("cout", "count"), 1);
  EXPECT_EQ(EditDistance("sede", "seed"), 1);  // a transposition
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
}

TEST(Suggestion, TheClosestNameOrEveryValidOne) {
  const std::vector<std::string> names = {"count", "generator", "seed", "list"};
  EXPECT_EQ(Suggestion("cout", names), "did you mean 'count'?");
  EXPECT_EQ(Suggestion("generatr", names), "did you mean 'generator'?");
  EXPECT_EQ(Suggestion("xyzzy", names), "valid: count, generator, seed, list");
  EXPECT_EQ(Suggestion("--sed", {"--seed", "--set", "--out"}), "did you mean '--seed' or '--set'?");
  EXPECT_EQ(Suggestion("x", {}), "");
  // A short name is not "close" to everything: one edit at most below six letters.
  EXPECT_EQ(Suggestion("mu", {"rho", "nodes"}), "valid: rho, nodes");
  EXPECT_EQ(Suggestion(std::string(10000, 'a'), {"a"}), "valid: a");  // no quadratic work
}

TEST(Text, DurationsReadAsAProgressLineSaysThem) {
  EXPECT_EQ(FormatDuration(0), "0 s");
  EXPECT_EQ(FormatDuration(59.9), "59 s");
  EXPECT_EQ(FormatDuration(200), "3 min 20 s");
  EXPECT_EQ(FormatDuration(7500), "2 h 05 min");
  EXPECT_EQ(FormatDuration(-3), "0 s");
  EXPECT_EQ(FormatDuration(std::nan("")), "0 s");
  EXPECT_EQ(FormatDuration(1e300), "277777 h 46 min");  // bounded, no overflow
}

}  // namespace
}  // namespace text_test
}  // namespace taskff
