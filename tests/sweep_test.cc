// taskff sweep and collect, end to end through the program: the same small sweep run
// three ways gives the same table; two sweeps at once sharing one cache; the
// Slurm script runs its array task's line; a bad --grid is refused before any cell runs.
#include "src/experiments/sweep.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/io/files.h"
#include "tests/test_util.h"

namespace taskff {
namespace sweep_test {
namespace {

namespace fs = std::filesystem;
using testing_util::RunShell;
using testing_util::RunTaskffTool;

std::string Dir(const std::string& name) {
  return testing_util::FreshTempDir("taskff_sweep_" + name);
}

// 2 values × 2 seeds of a few tasks of the arm.
std::string SmallSweep(const std::string& out, const std::string& cache) {
  return std::string(TASKFF_SOURCE_DIR) +
         "/scenes/fig5_ls.json --grid learner.options.rho=1e-7,1e-6 --seeds 1-2 --set "
         "tasks.count=10 "
         "--set heldout.count=5 --set heldout.at=[5] --out " +
         out + " --cache " + cache;
}

// sweep.csv without its time column (the last).
std::string WithoutTime(const std::string& csv) {
  std::stringstream in(csv), out;
  for (std::string line; std::getline(in, line);) out << line.substr(0, line.rfind(',')) << "\n";
  return out.str();
}

bool HaveParallel() { return RunShell("parallel --version").first == 0; }

TEST(Sweep, ThreeWaysGiveTheSameTable) {
  if (!HaveParallel()) GTEST_SKIP() << "GNU parallel is not installed (tools/setup.sh installs it)";
  const std::string cache = Dir("cache3"), a = Dir("jobs"), b = Dir("parallel"), c = Dir("halves");
  // 1: taskff runs the cells itself.
  auto [rc, out] = RunTaskffTool("sweep " + SmallSweep(a, cache) + " --jobs 2");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("4 of 4 cells done"), std::string::npos) << out;
  // 2: plan, GNU parallel, collect.
  ASSERT_EQ(RunTaskffTool("sweep " + SmallSweep(b, cache) + " --plan").first, 0);
  EXPECT_FALSE(fs::exists(b + "/sweep.csv"));
  ASSERT_EQ(RunShell("parallel -j 2 < " + b + "/jobs.txt").first, 0);
  ASSERT_EQ(RunTaskffTool("collect " + b).first, 0);
  // 3: plan, half the lines, collect (names the missing cells), the rest, collect.
  ASSERT_EQ(RunTaskffTool("sweep " + SmallSweep(c, cache) + " --plan").first, 0);
  ASSERT_EQ(RunShell("head -n 2 " + c + "/jobs.txt | bash").first, 0);
  std::tie(rc, out) = RunTaskffTool("collect " + c);
  EXPECT_EQ(rc, 3) << out;
  EXPECT_NE(out.find("2 of 4 cells done"), std::string::npos) << out;
  EXPECT_NE(out.find("rho=1e-6_seed=1: missing"), std::string::npos) << out;
  EXPECT_NE(out.find("rho=1e-6_seed=2: missing"), std::string::npos) << out;
  const std::string half = ReadTextFile(c + "/sweep.csv");
  EXPECT_EQ(std::count(half.begin(), half.end(), '\n'), 3);  // header + 2 cells
  ASSERT_EQ(RunShell("tail -n 2 " + c + "/jobs.txt | bash").first, 0);
  ASSERT_EQ(RunTaskffTool("collect " + c).first, 0);

  const std::string table = WithoutTime(ReadTextFile(a + "/sweep.csv"));
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 5);  // header + 4 cells
  EXPECT_EQ(WithoutTime(ReadTextFile(b + "/sweep.csv")), table);
  EXPECT_EQ(WithoutTime(ReadTextFile(c + "/sweep.csv")), table);
  EXPECT_TRUE(fs::exists(a + "/sweep_learner.options.rho.png") || !fs::exists("/usr/bin/gnuplot"));
  // Run again: every cell is skipped, the table is the same.
  std::tie(rc, out) = RunTaskffTool("sweep " + SmallSweep(a, cache) + " --jobs 2");
  EXPECT_NE(out.find("4 done before, running 0"), std::string::npos) << out;
  EXPECT_EQ(WithoutTime(ReadTextFile(a + "/sweep.csv")), table);
}

// Collected with the cells of the first two learners missing, the plot draws the third's
// data under its own name: gnuplot drops empty data blocks, so an empty block for each
// missing learner put the third's data under the first learner's title.
TEST(Sweep, APartialPlotNamesTheLearnersItDraws) {
  const std::string cache = Dir("cache_partial"), d = Dir("partial");
  const std::string learners =
      " --set 'compare={\"learners\":[{\"label\":\"first\",\"name\":\"adaptive_affine\"},"
      "{\"label\":\"second\",\"name\":\"adaptive_affine\"},{\"label\":\"third\",\"name\":"
      "\"adaptive_affine\"}],\"seeds\":[1]}'";
  ASSERT_EQ(RunTaskffTool("sweep " + SmallSweep(d, cache) + learners + " --plan").first, 0);
  ASSERT_EQ(RunShell("grep -F '_third_seed=' " + d + "/jobs.txt | bash").first, 0);
  const auto [rc, out] = RunTaskffTool("collect " + d);
  EXPECT_EQ(rc, 3) << out;  // cells missing
  EXPECT_NE(out.find("4 of 12 cells done"), std::string::npos) << out;
  const std::string script = ReadTextFile(d + "/sweep_learner.options.rho.gp");
  EXPECT_NE(script.find("index 0 using 1:2 with linespoints lw 2 lc 3 title 'third'"),
            std::string::npos)
      << script;
  EXPECT_EQ(script.find("'first'"), std::string::npos) << script;
  EXPECT_EQ(script.find("index 1"), std::string::npos) << script;
  const std::string data = ReadTextFile(d + "/sweep_learner.options.rho.dat");
  EXPECT_EQ(data.find("# learner 1"), std::string::npos) << data;
  EXPECT_EQ(data.rfind("# learner 3\n", 0), 0u) << data;            // the only block, first
  EXPECT_EQ(std::count(data.begin(), data.end(), ','), 6) << data;  // 2 values × 3 commas
}

TEST(Sweep, AKilledCellResumesFromItsCheckpoint) {
  const std::string cache = Dir("cache_kill"), a = Dir("kill_ref"), b = Dir("kill");
  const std::string sweep = " --set output.checkpoint_every=3 --set tasks.count=12";
  ASSERT_EQ(RunTaskffTool("sweep " + SmallSweep(a, cache) + sweep + " --jobs 2").first, 0);
  ASSERT_EQ(RunTaskffTool("sweep " + SmallSweep(b, cache) + sweep + " --plan").first, 0);
  // The first line, killed once it has a checkpoint; then the whole sweep.
  const std::string jobs = ReadTextFile(b + "/jobs.txt");
  const std::string line = jobs.substr(0, jobs.find('\n'));
  const std::string cell = b + "/cells/rho=1e-7_seed=1";
  RunShell("(bash -c \"" + std::string("exec ") + line.substr(0, line.find(" > ")) +
           "\" & pid=$!; "
           "while [ ! -f '" +
           cell + "/checkpoint.json' ]; do sleep 0.01; done; kill -9 $pid; wait $pid) > /dev/null");
  ASSERT_TRUE(fs::exists(cell + "/checkpoint.json"));
  auto [rc, out] = RunTaskffTool("collect " + b);
  EXPECT_NE(out.find("rho=1e-7_seed=1: unfinished"), std::string::npos) << out;
  ASSERT_EQ(RunTaskffTool("sweep --resume " + b + " --jobs 2").first, 0);
  EXPECT_NE(ReadTextFile(cell + "/timing.json").find("\"resumed\": true"), std::string::npos);
  EXPECT_EQ(WithoutTime(ReadTextFile(b + "/sweep.csv")),
            WithoutTime(ReadTextFile(a + "/sweep.csv")));
}

TEST(Sweep, SigtermStopsTheSweepWithItsCellsCheckpointedAndNoWorkerLeft) {
  const std::string cache = Dir("cache_term"), a = Dir("term_ref"), b = Dir("term");
  const std::string longer = " --set tasks.count=80 --set output.checkpoint_every=10";
  ASSERT_EQ(RunTaskffTool("sweep " + SmallSweep(a, cache) + longer + " --jobs 2").first, 0);
  // Stopped once the first cells have begun: the sweep exits 143 naming its folder, its
  // threads with it (no taskff process of the folder is left), and resumes to the table.
  const auto [rc, out] = RunShell(
      "(" + std::string(TASKFF_TOOL) + " sweep " + SmallSweep(b, cache) + longer + " --jobs 2 > " +
      b + ".log 2>&1 & pid=$!; while ! ls " + b +
      "/cells/*/curve.csv > /dev/null 2>&1; do sleep 0.05; done; sleep 0.3; kill -TERM $pid; "
      "wait $pid; echo \"exit $?\"; pgrep -a -f -- '^" +
      std::string(TASKFF_TOOL) + " .*" + b + "' || echo 'no worker left')");
  EXPECT_NE(out.find("exit 143"), std::string::npos) << out << ReadTextFile(b + ".log");
  EXPECT_NE(out.find("no worker left"), std::string::npos) << out;
  EXPECT_NE(ReadTextFile(b + ".log").find("the sweep in " + b + " was stopped"), std::string::npos)
      << ReadTextFile(b + ".log");
  const auto [rc2, resumed] = RunTaskffTool("sweep --resume " + b + " --jobs 2");
  ASSERT_EQ(rc2, 0) << resumed;
  EXPECT_EQ(WithoutTime(ReadTextFile(b + "/sweep.csv")),
            WithoutTime(ReadTextFile(a + "/sweep.csv")));
}

TEST(Sweep, TwoSweepsAtOnceShareOneCache) {
  // best_fit computes an offline cache entry per ρ: both sweeps want the same two. (Two
  // sweeps into one folder: the second is refused, folder_lock_test.cc.)
  const std::string cache = Dir("cache2"), d = Dir("twice"), d2 = Dir("twice_other");
  auto sweep_into = [&](const std::string& out) {
    return std::string(TASKFF_TOOL) + " sweep " + SmallSweep(out, cache) +
           " --set 'learner={\"name\":\"best_fit\",\"options\":{\"nodes\":[2,2,2],\"width\":2.0,"
           "\"training\":6,\"max_iterations\":2}}' --jobs 2";
  };
  const auto [rc, out] =
      RunShell("(" + sweep_into(d) + " > " + d + ".1 2>&1 & " + sweep_into(d2) + " > " + d +
               ".2 2>&1 & wait %1; a=$?; wait %2; b=$?; echo \"exit $a $b\")");
  EXPECT_NE(out.find("exit 0 0"), std::string::npos)
      << out << ReadTextFile(d + ".1") << ReadTextFile(d + ".2");
  for (const std::string& folder : {d, d2}) {
    const auto [rc2, collected] = RunTaskffTool("collect " + folder);
    EXPECT_EQ(rc2, 0) << collected;
    EXPECT_NE(collected.find("4 of 4 cells done"), std::string::npos) << collected;
  }
  EXPECT_EQ(WithoutTime(ReadTextFile(d2 + "/sweep.csv")),
            WithoutTime(ReadTextFile(d + "/sweep.csv")));
  int entries = 0;
  for (const std::string& name : testing_util::EntriesOf(cache)) {
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
    const std::string path = cache + "/" + name;  // whole, sealed and of its key
    const Json j = OpenSealedJson(ReadTextFile(path), kCacheFormat, kCacheVersion, path);
    EXPECT_TRUE(j.contains("key")) << path;
    ++entries;
  }
  EXPECT_EQ(entries, 2);
  // Every cell's files are complete and the cache reads back: the same cells again, in
  // a new folder, take their K from it (no offline work) and give the same table.
  const std::string again = Dir("twice_again");
  ASSERT_EQ(RunShell(sweep_into(again)).first, 0);
  EXPECT_EQ(WithoutTime(ReadTextFile(again + "/sweep.csv")),
            WithoutTime(ReadTextFile(d + "/sweep.csv")));
  for (const char* cell : {"rho=1e-7_seed=1", "rho=1e-6_seed=2"}) {
    const Json timing = Json::parse(ReadTextFile(again + "/cells/" + cell + "/timing.json"));
    EXPECT_LT(timing["offline_s"].get<double>(), 0.5) << cell;
  }
}

// A model file given on the command line relative to the folder the plan is made in: the
// job lines name it absolute, so that one runs from any other folder (as a scheduler may).
TEST(Sweep, AJobLineRunsFromAnyFolderWithAModelFileGivenRelative) {
  const std::string d = Dir("relative"), work = Dir("relative_work");
  fs::create_directories(work);
  fs::copy_file(TASKFF_SOURCE_DIR "/models/flexible_arm.xml", work + "/my_arm.xml");
  const std::string compare =
      "cd " + work + " && " + testing_util::TaskffTool() + " compare " + TASKFF_SOURCE_DIR +
      "/scenes/compare.json --out " + d + " --cache " + Dir("cache_relative") +
      " --set plant.model_path=my_arm.xml --set 'compare.seeds=[1]'"
      " --set 'compare.learners=[{\"label\":\"papers\",\"name\":\"adaptive_affine\"}]'"
      " --set tasks.count=3 --set heldout.count=2 --set 'heldout.at=[]' --plan";
  const auto [planned, planned_out] = RunShell(compare);
  ASSERT_EQ(planned, 0) << planned_out;
  const std::string jobs = ReadTextFile(d + "/jobs.txt");
  EXPECT_NE(jobs.find("plant.model_path=" + work + "/my_arm.xml"), std::string::npos) << jobs;
  const auto [ran, ran_out] = RunShell("cd / && head -n 1 " + d + "/jobs.txt | bash");
  EXPECT_EQ(ran, 0) << ran_out;
}

TEST(Sweep, SlurmScriptRunsTheLineOfItsArrayTask) {
  const std::string d = Dir("sbatch");
  ASSERT_EQ(RunTaskffTool("sweep " + SmallSweep(d, Dir("cache_sbatch")) + " --plan").first, 0);
  const auto [syntax, message] = RunShell("bash -n " + d + "/slurm.sbatch");
  EXPECT_EQ(syntax, 0) << message;
  EXPECT_NE(ReadTextFile(d + "/slurm.sbatch").find("#SBATCH --array=1-4"), std::string::npos);
  ASSERT_EQ(RunShell("SLURM_ARRAY_TASK_ID=3 bash " + d + "/slurm.sbatch").first, 0);
  const auto [rc, out] = RunTaskffTool("collect " + d);
  EXPECT_NE(out.find("1 of 4 cells done"), std::string::npos) << out;
  // The third line is ρ = 1e-6, seed 1: the one cell done.
  const Json plan = Json::parse(ReadTextFile(d + "/sweep.json"));
  const std::string third = plan["cells"][2]["name"];
  EXPECT_EQ(third, "rho=1e-6_seed=1");
  EXPECT_TRUE(fs::exists(d + "/cells/" + third + "/summary.json"));
  for (int i : {0, 1, 3})
    EXPECT_NE(out.find(plan["cells"][i]["name"].get<std::string>() + ": missing"),
              std::string::npos)
        << out;
}

TEST(Sweep, BadGridIsRefusedBeforeAnyCellRuns) {
  const std::string scene = std::string(TASKFF_SOURCE_DIR) + "/scenes/fig5_ls.json";
  struct Case {
    std::string grid, expect;
  };
  for (const Case& c :
       {Case{"learner.options.rhoo=1,2", "rhoo"}, Case{"learner.options.rho=1e-7,-1", "= -1"},
        Case{"learner.options.rho=", "empty list"},
        Case{"learner.options.rho=1,,2", "an empty value"},
        Case{"tasks.generator=chained,spiral", "spiral"}, Case{"=1,2", "expected FIELD=v1,v2"}}) {
    const std::string d = Dir("bad");
    const auto [rc, out] = RunTaskffTool("sweep " + scene + " --grid '" + c.grid + "' --out " + d);
    EXPECT_EQ(rc, 2) << c.grid << ": " << out;
    EXPECT_NE(out.find(c.expect), std::string::npos) << c.grid << ": " << out;
    EXPECT_FALSE(fs::exists(d)) << c.grid;
  }
  const auto [rc, out] = RunTaskffTool("sweep " + scene + " --seeds 5-1 --out " + Dir("bad"));
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("--seeds '5-1'"), std::string::npos) << out;
}

// A comparison entry "from": "learner" reaches its cells as the learner it resolved to: the
// scene's, with the entry's label and its options patched in.
TEST(Sweep, ACellOfAnEntryFromTheLearnerRunsTheSceneLearnerPatched) {
  const std::string d = Dir("from");
  fs::create_directories(d);
  const std::string file = d + "/from.json";
  WriteFileDurably(file, R"({"learner": {"name": "adaptive_affine",
      "options": {"rho": 1e-6, "mu": 1e-5, "nodes": [3, 3, 5]}},
    "compare": {"learners": [{"from": "learner", "label": "a"},
                             {"from": "learner", "label": "b", "options": {"mu": null,
                                                                         "rho": 1e-7}}],
                "seeds": [3]}})");
  const SweepPlan plan = MakeSweepPlan(file, {}, {}, {});
  ASSERT_EQ(plan.cells.size(), 2u);
  EXPECT_EQ(plan.learners, (std::vector<std::string>{"a", "b"}));
  const Scene a = CellScene(plan, plan.cells[0]), b = CellScene(plan, plan.cells[1]);
  EXPECT_EQ(a.learner.label, "a");
  EXPECT_EQ(a.learner.options, Json::parse(R"({"rho": 1e-6, "mu": 1e-5, "nodes": [3, 3, 5]})"));
  EXPECT_EQ(b.learner.name, "adaptive_affine");
  EXPECT_EQ(b.learner.options, Json::parse(R"({"rho": 1e-7, "nodes": [3, 3, 5]})"));
  EXPECT_EQ(b.seed, 3u);
}

}  // namespace
}  // namespace sweep_test
}  // namespace taskff
