// The bench through the program (src/experiments/bench.h, docs/bench.md), on a protocol of one
// arm of the analytic plant small enough to run in seconds: the stored baselines made by
// --store; a learner scored against them, paired (a baseline against itself: ratio 1, not
// resolved); a changed protocol or plant refused; the job list run by GNU parallel from another
// folder and collected into the scorecard (tests/slurm_test.sh runs one as a Slurm array).
#include "src/experiments/bench.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "src/io/csv.h"
#include "tests/test_util.h"

namespace taskff {
namespace bench_test {
namespace {

namespace fs = std::filesystem;
using testing_util::RunShell;
using testing_util::RunTaskffTool;

const std::string kPapers =
    R"({"name": "adaptive_affine", "options": {"nodes": [6, 6], "width": 0.3, "rho": 0.0004,
        "mu": 0.002, "c": 1, "deadzone": 0.002, "excitation": 1.0}})";

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A protocol of one arm (a copy of the illustrative scene, in dir) with the papers' learner
// and the ceiling as its baselines, at `version`.
std::string WriteProtocol(const std::string& dir, int version) {
  fs::create_directories(dir);
  if (!fs::exists(dir + "/arm.json"))
    fs::copy_file(std::string(TASKFF_SOURCE_DIR) + "/scenes/illustrative.json", dir + "/arm.json");
  std::string papers = kPapers;
  papers.insert(1, R"("label": "papers", )");
  Write(dir + "/protocol.json",
        R"({"format": "taskff-bench-protocol", "name": "tiny", "version": )" +
            std::to_string(version) +
            R"(, "seeds": [1, 2], "heldout": 8, "checkpoints": [0, 10, 30], "budgets": [10, 30],
  "refine": 3, "arms": [{"name": "flat", "scene": "arm.json", "baselines": [)" +
            papers + R"(, {"label": "ceiling", "name": "ceiling", "options": {}}]}]})");
  return dir + "/protocol.json";
}

// The scorecard.csv rows of kind `kind` against `learner`.
std::vector<std::vector<std::string>> Rows(const std::string& dir, const std::string& kind,
                                           const std::string& learner) {
  const CsvTable t = ParseCsv(Read(dir + "/scorecard.csv"), "scorecard.csv");
  std::vector<std::vector<std::string>> rows;
  for (const auto& row : t.rows)
    if (row[t.Column("kind", "")] == kind && row[t.Column("learner", "")] == learner)
      rows.push_back(row);
  return rows;
}

TEST(Bench, ABaselineScoredAgainstItselfIsRatioOneNotResolved) {
  const std::string d = testing_util::FreshTempDir("taskff_bench_self");
  const std::string protocol = WriteProtocol(d + "/protocol", 1);
  auto [rc, out] = RunTaskffTool("bench --protocol " + protocol +
                                 " --store --provenance test --jobs 2 --out " + d + "/store");
  ASSERT_EQ(rc, 0) << out;
  ASSERT_TRUE(fs::exists(d + "/protocol/flat/baseline.json"));
  // A stored run names its scene relative to the folder that holds the scenes' folder (the
  // repository), never by the path of the clone that made it; its seal is made again (the
  // scorecard below reads it through the seal).
  const std::string stored = Read(d + "/protocol/flat/papers_seed=1/summary.json");
  EXPECT_NE(stored.find(R"("scene_file": "protocol/arm.json")"), std::string::npos) << stored;
  EXPECT_EQ(stored.find(d), std::string::npos) << stored;
  // A file changed since its run sealed it is refused, not sealed again.
  fs::copy(d + "/protocol/flat/papers_seed=1", d + "/changed");
  std::ofstream(d + "/changed/heldout.csv", std::ios::app) << "1,2,3\n";
  EXPECT_NE(
      testing_util::ErrorOf([&] { StoreRunRelativeTo(d + "/changed", d); }).find("heldout.csv"),
      std::string::npos);
  std::tie(rc, out) = RunTaskffTool("bench --protocol " + protocol + " --learner '" + kPapers +
                                    "' --jobs 2 --out " + d + "/mine");
  ASSERT_EQ(rc, 0) << out;
  const auto pairs = Rows(d + "/mine", "pair", "papers");
  ASSERT_EQ(pairs.size(), 3u) << out;  // within 10, within 30, R_3
  const CsvTable t = ParseCsv(Read(d + "/mine/scorecard.csv"), "scorecard.csv");
  for (const auto& row : pairs) {
    EXPECT_EQ(std::stod(row[t.Column("value", "")]), 1.0) << row[t.Column("at", "")];
    EXPECT_EQ(row[t.Column("verdict", "")], "not resolved");
  }
  // Against the ceiling it is resolved: far below on the analytic plant.
  for (const auto& row : Rows(d + "/mine", "pair", "ceiling"))
    EXPECT_EQ(row[t.Column("verdict", "")], "worse") << row[t.Column("at", "")];
  EXPECT_NE(Read(d + "/mine/scorecard.md").find("| within 30 learning runs |"), std::string::npos);
  // The stored baselines' table (nothing run) gives the baseline the R the scorecard gave the
  // same learner scored against it, at every budget and R_3, and the ceiling all of itself.
  std::tie(rc, out) =
      RunTaskffTool("bench --protocol " + protocol + " --baselines --out " + d + "/table");
  ASSERT_EQ(rc, 0) << out;
  const CsvTable table = ParseCsv(Read(d + "/table/baselines.csv"), "baselines.csv");
  const auto scores = Rows(d + "/mine", "score", "adaptive_affine");  // kPapers, unlabelled
  ASSERT_EQ(scores.size(), 3u);
  int checked = 0;
  for (const auto& row : table.rows) {
    const std::string at = row[table.Column("at", "")];
    if (row[table.Column("learner", "")] == "ceiling") {
      EXPECT_EQ(std::stod(row[table.Column("fraction_of_ceiling", "")]), 1.0) << at;
      continue;
    }
    for (const auto& score : scores)
      if (score[t.Column("at", "")] == at) {
        EXPECT_EQ(row[table.Column("value", "")], score[t.Column("value", "")]) << at;
        EXPECT_EQ(row[table.Column("fraction_of_ceiling", "")],
                  score[t.Column("fraction_of_ceiling", "")])
            << at;
        ++checked;
      }
  }
  EXPECT_EQ(checked, 3);
  EXPECT_NE(out.find("| flat | papers |"), std::string::npos) << out;
  // Options of one arm (per_arm) reach that arm's runs: here another grid, another learner.
  std::string other = kPapers;
  other.insert(other.size() - 1, R"(, "per_arm": {"flat": {"nodes": [3, 3]}})");
  std::tie(rc, out) = RunTaskffTool("bench --protocol " + protocol + " --learner '" + other +
                                    "' --jobs 2 --out " + d + "/per_arm");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(Read(d + "/per_arm/flat/sweep.json").find(R"(nodes\":[3,3])"), std::string::npos);
  for (const auto& row : Rows(d + "/per_arm", "pair", "papers"))
    EXPECT_NE(std::stod(row[t.Column("value", "")]), 1.0) << row[t.Column("at", "")];
}

TEST(Bench, StoredBaselinesOfAnotherProtocolVersionOrPlantAreRefused) {
  const std::string d = testing_util::FreshTempDir("taskff_bench_refused");
  std::string protocol = WriteProtocol(d + "/protocol", 1);
  auto [rc, out] = RunTaskffTool("bench --protocol " + protocol +
                                 " --store --provenance test --jobs 2 --out " + d + "/store");
  ASSERT_EQ(rc, 0) << out;
  protocol = WriteProtocol(d + "/protocol", 2);  // the protocol changed, the baselines not
  std::tie(rc, out) = RunTaskffTool("bench --protocol " + protocol + " --learner '" + kPapers +
                                    "' --jobs 2 --out " + d + "/v2");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("were made under"), std::string::npos) << out;
  EXPECT_NE(out.find("\"version\":1"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(d + "/v2"));  // refused before any run
  // The same protocol, the arm's plant changed since the baselines were made.
  protocol = WriteProtocol(d + "/protocol", 1);
  std::string arm = Read(d + "/protocol/arm.json");
  arm.replace(arm.find(R"("type": "analytic")"), 18, R"("type": "analytic", "noise": 0.01)");
  Write(d + "/protocol/arm.json", arm);
  std::tie(rc, out) = RunTaskffTool("bench --protocol " + protocol + " --learner '" + kPapers +
                                    "' --jobs 2 --out " + d + "/noisy");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("are not on the arm's plant and tasks"), std::string::npos) << out;
  EXPECT_NE(out.find("plant.noise (absent from the baseline)"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(d + "/noisy"));  // refused before any run, as for the version
}

// The shipped protocols' baselines are stored, for the protocol as it is and on the arms as
// their scenes and model files are now (a changed model file fails here, not after a bench
// has run for hours): a plan of each writes one job per arm and seed.
TEST(Bench, TheShippedProtocolsHaveTheirBaselinesOnTodaysArmsAndPlanAJobPerArmAndSeed) {
  const std::string d = testing_util::FreshTempDir("taskff_bench_shipped");
  for (const auto& [name, jobs] : {std::pair<std::string, int>{"quick", 4 * 3}, {"full", 4 * 5}}) {
    auto [rc, out] = RunTaskffTool("bench --protocol " + name +
                                   R"( --learner '{"name": "adaptive_affine", "label": "mine"}')" +
                                   " --plan --out " + d + "/" + name);
    ASSERT_EQ(rc, 0) << name << ": " << out;
    std::ifstream list(d + "/" + name + "/jobs.txt");
    int lines = 0;
    for (std::string line; std::getline(list, line);) {
      ++lines;
      EXPECT_NE(line.find(" run "), std::string::npos) << line;
      EXPECT_NE(line.find("--continue"), std::string::npos) << line;
    }
    EXPECT_EQ(lines, jobs) << name;
    EXPECT_NE(
        Read(d + "/" + name + "/slurm.sbatch").find("#SBATCH --array=1-" + std::to_string(jobs)),
        std::string::npos)
        << name;
  }
}

TEST(Bench, ThePlannedJobListRunsFromAnotherFolderAndCollectsIntoTheScorecard) {
  const std::string d = testing_util::FreshTempDir("taskff_bench_plan");
  const std::string protocol = WriteProtocol(d + "/protocol", 1);
  ASSERT_EQ(RunTaskffTool("bench --protocol " + protocol + " --store --provenance test --jobs 2 " +
                          "--out " + d + "/store")
                .first,
            0);
  auto [rc, out] = RunTaskffTool("bench --protocol " + protocol + " --learner '" + kPapers +
                                 "' --plan --out " + d + "/planned");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_FALSE(fs::exists(d + "/planned/scorecard.md"));
  EXPECT_NE(Read(d + "/planned/slurm.sbatch").find("#SBATCH --array=1-2"), std::string::npos);
  std::tie(rc, out) = RunTaskffTool("collect " + d + "/planned");  // nothing run yet
  EXPECT_EQ(rc, 3) << out;
  // The job list run by GNU parallel from another folder, as a cluster's node would.
  ASSERT_EQ(RunShell("parallel --version").first, 0) << "GNU parallel (tools/setup.sh installs it)";
  std::tie(rc, out) =
      RunShell("cd / && parallel -j 2 --halt now,fail=1 < " + d + "/planned/jobs.txt");
  ASSERT_EQ(rc, 0) << out;
  std::tie(rc, out) = RunTaskffTool("collect " + d + "/planned");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(Read(d + "/planned/scorecard.md").find("# Scorecard: adaptive_affine"),
            std::string::npos);
  // A bench.json edited on disk is checked before it is believed: each field of the wrong
  // type is refused (exit 2) by name, and the scorecard is left as it was.
  const std::string good = Read(d + "/planned/bench.json");
  const std::string card = Read(d + "/planned/scorecard.md");
  const std::vector<std::pair<std::string, std::string>> edits = {
      {R"("store": false)", R"("store": "no")"},
      {"\"version\": 1\n  },", "\"version\": \"1\"\n  },"},
      {R"("provenance": "")", R"("provenance": 7)"},
      {R"("learners": [)", R"("learners": 3, "x": [)"}};
  const std::vector<std::string> named = {"'store'", "'protocol.version'", "'provenance'",
                                          "'learners'"};
  for (std::size_t i = 0; i < edits.size(); ++i) {
    std::string bad = good;
    ASSERT_NE(bad.find(edits[i].first), std::string::npos) << edits[i].first << " in " << good;
    bad.replace(bad.find(edits[i].first), edits[i].first.size(), edits[i].second);
    Write(d + "/planned/bench.json", bad);
    std::tie(rc, out) = RunTaskffTool("collect " + d + "/planned");
    EXPECT_EQ(rc, 2) << named[i] << ": " << out;
    EXPECT_NE(out.find(named[i]), std::string::npos) << out;
    EXPECT_EQ(Read(d + "/planned/scorecard.md"), card);
  }
}

}  // namespace
}  // namespace bench_test
}  // namespace taskff
