// The main job's report (src/experiments/report.h): the table of runs of the same tasks,
// with the shorter run's last value carried and marked, its numbers the runs' own, and the
// refusal of runs of other tasks.
#include "src/experiments/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "src/experiments/experiment.h"
#include "src/io/files.h"
#include "src/io/text.h"
#include "tests/test_util.h"

namespace taskff {
namespace report_test {
namespace {

using testing_util::ErrorOf;

// fig5 (the papers' learner) or fig5_ls on a few tasks, into a fresh folder.
std::string RunFig5(const std::string& scene, const std::string& name, int tasks,
                    std::vector<std::string> settings = {}) {
  settings.insert(settings.end(),
                  {"tasks.count=" + std::to_string(tasks), "heldout.count=8",
                   "heldout.at=[0," + std::to_string(tasks / 2) + "]", "output.plots=false"});
  RunOptions o;
  o.out_dir = testing_util::FreshTempDir("taskff_report_" + name);
  o.threads = 2;
  o.progress = false;
  RunScene(LoadScene(std::string(TASKFF_SOURCE_DIR) + "/scenes/" + scene + ".json", settings), o);
  return o.out_dir;
}

TEST(Report, TheTableHoldsBothRunsAndCarriesTheShorterOnesLastValue) {
  const std::string papers = RunFig5("fig5", "papers", 10);
  const std::string ls = RunFig5("fig5_ls", "ls", 20);
  const std::string out = testing_util::FreshTempDir("taskff_report_out");
  const std::string table = WriteRunsReport(out, {{"papers", papers}, {"least_squares", ls}});
  const RunResult a = LoadRunResult(papers), b = LoadRunResult(ls);
  // rows 0, 5, 10 (both), 20 (the papers' run carried), each R with its interval
  const auto row = [&](const std::string& tasks) {
    const std::size_t at = table.find("\n| " + tasks + " | ");
    EXPECT_NE(at, std::string::npos) << tasks << "\n" << table;
    return at == std::string::npos ? std::string()
                                   : table.substr(at + 1, table.find('\n', at + 1) - at - 1);
  };
  const auto r = [](double x) { return FormatSignificant(x, 3) + " ["; };
  EXPECT_EQ(row("5").rfind("| 5 | " + r(a.checkpoints[1].reduction), 0), 0u) << row("5");
  EXPECT_NE(row("5").find("] | — |"), std::string::npos) << row("5");
  EXPECT_NE(row("10").find("] | " + r(b.checkpoints[1].reduction)), std::string::npos) << row("10");
  EXPECT_EQ(row("20").rfind("| 20 | " + r(a.checkpoints[2].reduction), 0), 0u) << row("20");
  EXPECT_NE(row("20").find("] † | " + r(b.checkpoints[2].reduction)), std::string::npos)
      << row("20");
  EXPECT_NE(table.find("| least_squares | papers | last checkpoint | "), std::string::npos)
      << table;
  EXPECT_NE(table.find("† a shorter run's last value, carried"), std::string::npos);
  EXPECT_EQ(ReadTextFile(out + "/main_table.md"), table);
  const std::string csv = ReadTextFile(out + "/main_table.csv");
  EXPECT_NE(csv.find("tasks,R_papers,carried_papers,R_lo_papers,R_hi_papers,R_least_squares,"
                     "carried_least_squares,R_lo_least_squares,R_hi_least_squares"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("\n20," + FormatDouble(a.checkpoints[2].reduction) + ",1,"), std::string::npos)
      << csv;
  for (const char* f : {"learning_curves.csv", "heldout_curves.csv", "test_motion.csv"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
}

TEST(Report, RunsOfOtherTasksAreRefusedNamingWhatDiffers) {
  const std::string one = RunFig5("fig5", "seed1", 6);
  const std::string two = RunFig5("fig5", "seed2", 6, {"seed=2"});
  const std::string other_heldout = RunFig5("fig5", "heldout", 6, {"heldout.seed=9001"});
  const std::string out = ::testing::TempDir() + "taskff_report_refused";
  EXPECT_NE(ErrorOf([&] {
              WriteRunsReport(out, {{"a", one}, {"b", two}});
            }).find("runs 'a' and 'b' differ at task 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              WriteRunsReport(out, {{"a", one}, {"b", other_heldout}});
            }).find("differ in the held-out set (777 against 9001)"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              WriteRunsReport(out, {{"a", one}, {"a", one}});
            }).find("the label 'a' is given twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseReportRun("bad label=" + one); }).find("LABEL=DIR"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out + "/main_table.md"));
}

// A comparison folder reported: each learner's run of its median seed by final R (the lower
// middle of an even count), its own task sequence, on the same plant and held-out set.
TEST(Report, AComparisonIsReportedByEachLearnersMedianSeed) {
  const std::string cmp = testing_util::FreshTempDir("taskff_report_comparison");
  RunComparison(
      LoadScene(std::string(TASKFF_SOURCE_DIR) + "/scenes/fig5.json",
                {"tasks.count=6", "heldout.count=6", "heldout.at=[0,3]", "compare.seeds=[1,2,3,4]",
                 "compare.table_at=[]",
                 R"(compare.learners=[{"label":"zero","name":"zero"},)"
                 R"({"label":"papers","name":"adaptive_affine","options":{"nodes":[2,2,2]}}])"}),
      cmp, 2, "");
  std::string chosen;
  const std::vector<ReportRun> runs = ComparisonMedianRuns(cmp, &chosen);
  ASSERT_EQ(runs.size(), 2u);
  std::vector<std::pair<double, std::string>> papers;  // every seed's final R, by hand
  for (const std::uint64_t seed : {1, 2, 3, 4}) {
    const std::string dir = cmp + "/cells/" + CompareRunName("papers", seed);
    papers.push_back({LoadRunResult(dir).checkpoints.back().reduction, dir});
  }
  std::sort(papers.begin(), papers.end());
  EXPECT_EQ(runs[1].label, "papers");
  EXPECT_EQ(runs[1].dir, papers[1].second);  // the lower middle of four
  EXPECT_NE(chosen.find("the median of 4 seeds"), std::string::npos) << chosen;
  const std::string out = testing_util::FreshTempDir("taskff_report_comparison_out");
  const std::string table = WriteRunsReport(out, runs);  // other seeds: other sequences
  EXPECT_NE(table.find("papers"), std::string::npos);
}

}  // namespace
}  // namespace report_test
}  // namespace taskff
