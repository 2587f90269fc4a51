// End-to-end runs of each kind of scene on few tasks: the files, their columns, and
// that the same scene and seed give identical results.
#include "src/experiments/experiment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/experiments/comparison_stats.h"
#include "src/experiments/run_folder.h"
#include "src/io/files.h"
#include "src/io/plot.h"
#include "src/io/text.h"
#include "src/plants/arm_plant.h"
#include "src/plants/trajectory.h"
#include "tests/test_util.h"

namespace taskff {
namespace experiment_test {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

// The result files that must be identical for the same scene and seed.
const char* const kResultFiles[] = {"curve.csv",          "heldout.csv",
                                    "heldout_curve.csv",  "summary.json",
                                    "learner_state.json", "test_motion_learned.csv"};

Scene Shipped(const std::string& name, const std::vector<std::string>& settings) {
  return LoadScene(std::string(TASKFF_SOURCE_DIR) + "/scenes/" + name + ".json", settings);
}

RunOptions Options(const std::string& name) {
  RunOptions o;
  o.out_dir = testing_util::FreshTempDir("taskff_run_" + name);
  o.cache_dir = ::testing::TempDir() + "taskff_cache";
  o.threads = 2;
  o.progress = false;
  return o;
}

const std::vector<std::string> kSmallOffline = {"learner.options.nodes=[2,2,2]",
                                                "learner.options.width=2.0",
                                                "learner.options.max_iterations=2"};

TEST(Experiment, AdaptiveArmRunWritesEveryFileWithItsColumns) {
  const Scene scene = Shipped("fig5", {"tasks.count=12", "heldout.count=6", "heldout.at=[4,8]"});
  const RunOptions o = Options("fig5");
  const RunResult r = RunScene(scene, o);
  for (const char* f :
       {"curve.csv", "timing.csv", "timing.json", "checkpoint.json", "heldout.csv",
        "heldout_curve.csv", "summary.json", "learner_state.json", "test_motion_learned.csv",
        "test_motion_zero.csv", "fig5_learning_curve.png", "fig6_feedforward.png",
        "fig7_deformation_learned.png", "fig8_deformation_zero.png"}) {
    EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/" + f)) << f;
  }
  const auto curve = Lines(ReadTextFile(o.out_dir + "/curve.csv"));
  ASSERT_EQ(curve.size(), 13u);
  EXPECT_EQ(curve[0], "k,p1,p2,p3,norm_y,norm_u,outcome");
  EXPECT_EQ(Lines(ReadTextFile(o.out_dir + "/timing.csv"))[0],
            "k,propose_us,plant_ms,observe_us,explore_us,probes_ms");
  EXPECT_FALSE(std::filesystem::exists(o.out_dir + "/probes.csv"));  // the learner made none
  const auto heldout = Lines(ReadTextFile(o.out_dir + "/heldout.csv"));
  ASSERT_EQ(heldout.size(), 7u);
  EXPECT_EQ(heldout[0], "i,p1,p2,p3,norm_y0,norm_y_k4,norm_y_k8,norm_y_k12");
  const Json summary = Json::parse(ReadTextFile(o.out_dir + "/summary.json"));
  ASSERT_EQ(r.checkpoints.size(), 3u);
  EXPECT_EQ(summary["reduction"], r.checkpoints.back().reduction);
  EXPECT_EQ(summary["scene"], scene.json);
  EXPECT_TRUE(summary.contains("version"));
  EXPECT_GT(r.timing["physics_s"].get<double>(), 0.0);
  EXPECT_FALSE(summary.contains("times"));  // wall-clock times live in timing.json
  // Every run by purpose: 12 tasks, no probe, no offline model; the held-out set of 6 at
  // U = 0 and at the 3 checkpoints. Each checkpoint has spent its own tasks.
  EXPECT_EQ(summary["plant_runs"],
            Json::parse(R"({"online": 12, "probe": 0, "offline": 0, "model": 0, "heldout": 24})"));
  for (const Json& cp : summary["heldout"]["checkpoints"]) {
    EXPECT_EQ(cp["plant_runs"],
              Json({{"online", cp["tasks"]}, {"probe", 0}, {"offline", 0}, {"model", 0}}));
  }
  EXPECT_FALSE(summary["heldout"].contains("refinement"));
  // The held-out baseline is the mean of the U = 0 column.
  double sum = 0;
  for (std::size_t i = 1; i < heldout.size(); ++i) {
    std::stringstream row(heldout[i]);
    std::string cell;
    for (int c = 0; c < 5; ++c) std::getline(row, cell, ',');
    sum += std::stod(cell);
  }
  EXPECT_NEAR(r.checkpoints[0].mean_y0, sum / 6, 1e-12);
}

TEST(Experiment, SameSceneAndSeedGiveIdenticalFiles) {
  const Scene scene =
      Shipped("fig5", {"tasks.count=8", "heldout.count=4", "heldout.at=[3]", "plant.noise=1e-4"});
  RunOptions a = Options("same_a"), b = Options("same_b");
  a.plots = b.plots = false;
  b.threads = 1;  // the number of held-out workers must not matter
  RunScene(scene, a);
  RunScene(scene, b);
  for (const char* f : kResultFiles)
    EXPECT_EQ(ReadTextFile(a.out_dir + "/" + f), ReadTextFile(b.out_dir + "/" + f)) << f;
  // A different seed gives different tasks.
  RunOptions c = Options("same_c");
  c.plots = false;
  Scene other = scene;
  other.seed = 2;
  RunScene(other, c);
  EXPECT_NE(ReadTextFile(a.out_dir + "/curve.csv"), ReadTextFile(c.out_dir + "/curve.csv"));
}

TEST(Experiment, IllustrativeSceneLearns) {
  const Scene scene = Shipped("illustrative", {});
  RunOptions o = Options("illustrative");
  o.plots = false;
  const RunResult r = RunScene(scene, o);
  // 200 tasks: the mean |Y| over the held-out set drops by more than 5 (7.4 measured;
  // the papers' 40 is on the maximum and is not reached, see the README).
  EXPECT_GT(r.checkpoints.back().reduction, 5.0);
  EXPECT_FALSE(std::filesystem::exists(o.out_dir + "/test_motion_learned.csv"));  // arm only
}

TEST(Experiment, ModelBasedScenesRunOnAFewNodes) {
  for (const char* name : {"fixed_interpolation", "sensitivity_wrong_model"}) {
    std::vector<std::string> settings = kSmallOffline;
    if (std::string(name) == "sensitivity_wrong_model") {
      settings = {"learner.options.nodes=[2,2,2]", "learner.options.width=2.0",
                  "learner.options.offline.max_iterations=2"};
    }
    settings.push_back("tasks.count=5");
    settings.push_back("heldout.count=4");
    const Scene scene = Shipped(name, settings);
    RunOptions o = Options(name);
    o.plots = false;
    const RunResult r = RunScene(scene, o);
    EXPECT_GT(r.checkpoints.back().reduction, 1.0) << name;
  }
}

TEST(Experiment, SingleTaskScene) {
  const Scene scene = Shipped("single_task", {"tasks.count=4", "heldout.count=3", "heldout.at=[]"});
  RunOptions o = Options("single_task");
  o.plots = false;
  const RunResult r = RunScene(scene, o);
  ASSERT_EQ(r.online_norm_y.size(), 4u);
  EXPECT_LT(r.online_norm_y.back(), 0.1 * r.online_norm_y.front());
}

TEST(Experiment, PairsAreEveryPairUpToSixLearnersElseEachWithTheBaseline) {
  using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;
  EXPECT_EQ(ComparedPairs(3, 0), (Pairs{{1, 0}, {2, 0}, {2, 1}}));
  EXPECT_EQ(ComparedPairs(3, 2), (Pairs{{1, 0}, {2, 0}, {2, 1}}));  // all pairs: no baseline
  EXPECT_EQ(ComparedPairs(6, 0).size(), 15u);
  EXPECT_EQ(ComparedPairs(8, 7), (Pairs{{0, 7}, {1, 7}, {2, 7}, {3, 7}, {4, 7}, {5, 7}, {6, 7}}));
  EXPECT_EQ(ComparedPairs(7, 0).size(), 6u);
  EXPECT_TRUE(ComparedPairs(1, 0).empty());
}

TEST(Experiment, CompareBaselineIsALabelOfTheComparedLearners) {
  const Scene scene =
      Shipped("ablation_illustrative", {R"(compare.baseline="rls_model+ce_control")"});
  EXPECT_EQ(scene.compare_learners[scene.compare_baseline].label, "rls_model+ce_control");
  try {
    Shipped("ablation_illustrative", {R"(compare.baseline="rls_model+ce_contrl")"});
    FAIL() << "an unknown baseline was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'rls_model+ce_control'?"), std::string::npos)
        << e.what();
  }
}

TEST(Experiment, ACompareThatGainsALearnerReusesItsDoneCells) {
  const std::vector<std::string> base = {"tasks.count=4", "heldout.count=2", "heldout.at=[2]",
                                         "compare.seeds=[1]", "compare.table_at=[]"};
  std::vector<std::string> one = base, two = base;
  one.push_back(R"(compare.learners=[{"name":"zero"},{"label":"z","name":"zero"}])");
  two.push_back(R"(compare.learners=[{"name":"zero"},{"label":"z","name":"zero"},)"
                R"({"label":"adaptive","name":"adaptive_affine"}])");
  two.push_back(R"(compare.baseline="adaptive")");
  two.push_back("compare.table_at=[2]");
  const std::string out = testing_util::FreshTempDir("taskff_compare_grows");
  RunComparison(Shipped("compare", one), out, 1, "");
  const std::string zero = out + "/cells/zero_seed=1/summary.json";
  const auto written = std::filesystem::last_write_time(zero);
  const std::string before = ReadTextFile(zero);
  const Json table = RunComparison(Shipped("compare", two), out, 1, "");
  ASSERT_EQ(table.size(), 3u);
  EXPECT_EQ(std::filesystem::last_write_time(zero), written);  // not run again
  EXPECT_EQ(ReadTextFile(zero), before);
  EXPECT_TRUE(std::filesystem::exists(out + "/cells/adaptive_seed=1/summary.json"));
  // But a change that does change the runs is refused, naming the folder.
  std::vector<std::string> other = two;
  other.push_back("tasks.count=5");
  EXPECT_THROW(RunComparison(Shipped("compare", other), out, 1, ""), std::exception);
}

TEST(Experiment, CompareGivesTheRefinementsRjWithIntervals) {
  const Scene scene = Shipped(
      "fig5_probe",
      {"tasks.count=3", "heldout.count=3", "heldout.at=[]", "heldout.refine=3",
       "compare.seeds=[1,2]",
       R"(compare.learners=[{"name":"zero"},{"label":"probed","name":"probed_gauss_newton","options":{"nodes":[2,2,2],"width":4.0}}])"});
  const std::string out = testing_util::FreshTempDir("taskff_compare_refine");
  const Json table = RunComparison(scene, out, 2, "");
  ASSERT_EQ(table[1]["refinement"].size(), 3u);
  const double r3 = table[1]["refinement"][2].get<double>();  // the median over seeds of R_3
  ASSERT_GT(r3, table[1]["refinement"][0].get<double>());     // refining helps
  const auto md = Lines(ReadTextFile(out + "/comparison.md"));
  std::size_t header = md.size();
  for (std::size_t i = 0; i < md.size(); ++i)
    if (md[i].rfind("| learner |", 0) == 0) header = i;
  ASSERT_LT(header + 3, md.size());
  const std::vector<std::string> names = SplitAt(md[header], '|'),
                                 probed = SplitAt(md[header + 3], '|');
  const auto column = std::find(names.begin(), names.end(), " R_3 (refined) [95 %] ");
  ASSERT_NE(column, names.end()) << md[header];
  const std::string cell = probed[static_cast<std::size_t>(column - names.begin())];
  // The point of the interval is the median over seeds of R_3, and the interval holds it.
  EXPECT_EQ(cell.rfind(" " + FormatSignificant(r3, 3) + " [", 0), 0u) << cell;
}

TEST(Experiment, CompareWritesTheTable) {
  const Scene scene = Shipped(
      "compare",
      {"tasks.count=6", "heldout.count=3", "heldout.at=[3]", "compare.seeds=[1,2]",
       "compare.table_at=[3]",
       R"(compare.learners=[{"name":"zero"},{"label":"adaptive","name":"adaptive_affine","options":{"c":10}}])"});
  const std::string out = testing_util::FreshTempDir("taskff_compare");
  const Json table = RunComparison(scene, out, 2, "");
  ASSERT_EQ(table.size(), 2u);
  EXPECT_EQ(table[0]["label"], "zero");
  EXPECT_EQ(table[0]["reduction_median"], 1.0);  // zero against zero
  const auto md = Lines(ReadTextFile(out + "/comparison.md"));
  const auto line = [&](const std::string& prefix) {  // the index of the first line with it
    for (std::size_t i = 0; i < md.size(); ++i)
      if (md[i].rfind(prefix, 0) == 0) return i;
    ADD_FAILURE() << "no line begins with '" << prefix << "'";
    return md.size();
  };
  EXPECT_NE(md[0].find("2 seeds: fewer than five; every interval here is unreliable"),
            std::string::npos)
      << md[0];
  const std::size_t header =
      line("| learner | R at 3 [95 %] | R [95 %] | R min–max | learning runs (median) |");
  ASSERT_LT(header + 2, md.size());
  EXPECT_EQ(md[header + 2].rfind("| zero | 1 [1, 1] | 1 [1, 1] | 1–1 | 6 |", 0), 0u)
      << md[header + 2];  // 6 tasks; zero against zero, on every resample
  // Then R within budgets of learning runs: 100 holds every run here.
  const std::size_t budgets = line("| learning runs at most | R zero | R adaptive |");
  ASSERT_LT(budgets + 2, md.size());
  EXPECT_EQ(md[budgets + 2].rfind("| 100 | 1 [1, 1] | ", 0), 0u) << md[budgets + 2];
  // And the pair, at the last checkpoint and within the budget.
  line("| adaptive | zero | last checkpoint | ");
  // (within 100 runs both had spent all they spend: the table leaves that row out, the CSV
  // file has it)
  const std::string pairs = ReadTextFile(out + "/comparison_pairs.csv");
  EXPECT_EQ(pairs.rfind("a,b,at,ratio,ratio_lo,ratio_hi,p_improvement,p_lo,p_hi,resolved,note\n"
                        "adaptive,zero,last checkpoint,",
                        0),
            0u)
      << pairs;
  EXPECT_NE(pairs.find("\nadaptive,zero,within 100 learning runs,"), std::string::npos) << pairs;
  EXPECT_EQ(md.end(), std::find_if(md.begin(), md.end(), [](const std::string& l) {
              return l.rfind("| adaptive | zero | within 100 learning runs |", 0) == 0;
            }));
  EXPECT_EQ(table[1]["learning_runs"], 6);
  // No learner here runs a model: the table has no column for its cost, the CSV file's is 0.
  EXPECT_EQ(md[header].find("model runs"), std::string::npos) << md[header];
  EXPECT_EQ(table[1]["model_per_plant_run"], 0);
  EXPECT_TRUE(std::filesystem::exists(out + "/comparison_runs.csv"));
  // The held-out R at every checkpoint (0 is not one here; 3 and the last, 6), per learner.
  const auto heldout = Lines(ReadTextFile(out + "/comparison_heldout.csv"));
  ASSERT_EQ(heldout.size(), 3u);
  EXPECT_EQ(
      heldout[0],
      "tasks,zero_r_median,zero_r_min,zero_r_max,zero_r_lo,zero_r_hi,adaptive_r_median,adaptive_r_"
      "min,adaptive_r_max,adaptive_r_lo,adaptive_r_hi");
  EXPECT_EQ(heldout[1].rfind("3,1,1,1,1,1,", 0), 0u) << heldout[1];
  EXPECT_TRUE(std::filesystem::exists(out + "/comparison_heldout.png"));
  // Labels are printed literally: gnuplot's enhanced text would lower what follows "_".
  EXPECT_NE(ReadTextFile(out + "/comparison_heldout.gp").find("set terminal pngcairo noenhanced"),
            std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out + "/cells/adaptive_seed=2/curve.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/comparison_curves.png"));
  // The same comparison with one job at a time: identical results.
  const std::string serial = testing_util::FreshTempDir("taskff_compare_serial");
  RunComparison(scene, serial, 1, "");
  for (const char* f : {"comparison.csv", "comparison_curves.csv", "comparison_heldout.csv",
                        "cells/adaptive_seed=2/curve.csv", "cells/adaptive_seed=2/summary.json",
                        "cells/adaptive_seed=1/learner_state.json"}) {
    EXPECT_TRUE(ReadTextFile(out + "/" + f) == ReadTextFile(serial + "/" + f)) << f;
  }
}

TEST(Experiment, CompareShowsTheModelsRunsPerPlantRunWhereALearnerHasAModel) {
  const Scene scene = Shipped(
      "fig5_identified",
      {"tasks.count=3", "heldout.count=2", "heldout.at=[3]", "heldout.refine=1",
       "compare.seeds=[1]", "compare.table_at=[3]",
       R"(compare.learners=[{"name":"zero"},{"label":"identified","name":"identified_model",)"
       R"("options":{"max_iterations":2,"identify_iterations":2,"identify_starts":1}}])"});
  const std::string out = testing_util::FreshTempDir("taskff_compare_model");
  const Json table = RunComparison(scene, out, 2, "");
  ASSERT_EQ(table.size(), 2u);
  const RunResult run = LoadRunResult(out + "/cells/identified_seed=1");
  ASSERT_GT(run.plant_runs.learning.model, 0);
  EXPECT_EQ(table[0]["model_per_plant_run"], 0);
  EXPECT_DOUBLE_EQ(table[1]["model_per_plant_run"].get<double>(),
                   run.plant_runs.model_per_plant_run());
  const std::string md = ReadTextFile(out + "/comparison.md");
  EXPECT_NE(md.find("| learning runs (median) | model runs per plant run (median) | tasks to"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find(" | " + FormatSignificant(run.plant_runs.model_per_plant_run(), 3) + " | "),
            std::string::npos)
      << md;
  EXPECT_NE(ReadTextFile(out + "/comparison.csv").find(",learning_runs,model_per_plant_run"),
            std::string::npos);
}

TEST(Experiment, UnwritableOutputFolderFailsBeforeAnyWork) {
  const Scene scene = Shipped("fig5", {"tasks.count=3", "heldout.at=[1]"});
  RunOptions o = Options("unwritable");
  o.out_dir = "/proc/taskff_cannot_write_here";
  try {
    RunScene(scene, o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "output folder '/proc/taskff_cannot_write_here' cannot be written"),
              std::string::npos)
        << e.what();
  }
}

// gnuplot's enhanced text would print "best_fit" as "best" with "fit" as a subscript:
// every plot turns it off, so names come out as written.
TEST(Plot, NamesWithUnderscoresArePrintedLiterally) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot is not installed";
  const std::string dir = testing_util::FreshTempDir("taskff_plot_underscore");
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(Plot(dir, "legend", "plot x title 'best_fit and rls_model+ce_control'"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/legend.png"));
  const std::string gp = ReadTextFile(dir + "/legend.gp");
  const std::size_t terminal = gp.find("set terminal pngcairo noenhanced");
  ASSERT_NE(terminal, std::string::npos) << gp;
  EXPECT_LT(terminal, gp.find("plot x"));  // set before the plot that uses it
  EXPECT_EQ(gp.find(" enhanced"), std::string::npos) << gp;
}

// The test motion's CSV reads back to the same values (the motion strip draws from it).
TEST(Experiment, AnOraclesRunsOnTheHeldOutWorkersAreInTheTotalNotAtItsCheckpoints) {
  // The ceiling solves each held-out task while it is evaluated: those runs are what it
  // cost in all (summary.plant_runs.offline), none of them spent at a checkpoint.
  const Scene scene =
      Shipped("fig5", {"learner={\"name\": \"ceiling\", \"options\": {\"max_iterations\": 2}}",
                       "tasks.count=2", "heldout.count=2", "heldout.at=[]"});
  RunOptions o = Options("oracle");
  o.cache_dir = "";  // solved here, not read from a cache of another test
  RunScene(scene, o);
  const Json summary = Json::parse(ReadTextFile(o.out_dir + "/summary.json"));
  EXPECT_GT(summary["plant_runs"]["offline"].get<long>(), 2 * 12) << summary["plant_runs"];
  for (const Json& cp : summary["heldout"]["checkpoints"])
    EXPECT_EQ(cp["plant_runs"]["offline"], 0) << cp;
}

TEST(Trajectory, CsvRoundTripsExactly) {
  ArmPlant plant;
  Trajectory t;
  plant.Run(plant.TestMotion(), Eigen::VectorXd::Constant(plant.nu(), 0.7), &t);
  const std::string path = ::testing::TempDir() + "taskff_trajectory.csv";
  WriteTrajectoryCsv(t, path);
  const Trajectory back = ReadTrajectoryCsv(path);
  EXPECT_EQ(back.columns, t.columns);
  EXPECT_EQ(back.values, t.values);  // bit for bit
  std::ofstream(path, std::ios::app) << "1,2\n";
  EXPECT_THROW(ReadTrajectoryCsv(path), std::invalid_argument);  // a row of another width
  EXPECT_THROW(ReadTrajectoryCsv(path + ".missing"), std::runtime_error);
}

// A scene event changes the plant exactly at its task: the Y of task 5 on is that of a
// plant built with the new option, the Y before it that of the scene's plant; the
// held-out baseline follows the plant, and the learning curve marks the event.
TEST(SceneEvents, ThePlantChangesExactlyAtTheEventsTask) {
  const Scene scene = LoadScene(
      std::string(TASKFF_SOURCE_DIR) + "/scenes/fig5.json",
      {"learner.name=zero", "learner.options={}", "tasks.count=8", "heldout.count=4",
       "heldout.at=[0,4,5]",
       "events=[{\"at\":5,\"set\":{\"plant.stiffness\":[160,200],\"plant.drive_damping\":0.5}}]"});
  ASSERT_EQ(scene.events.size(), 1u);
  RunOptions o = Options("events");
  const RunResult r = RunScene(scene, o);
  const std::unique_ptr<Plant> before = MakePlant(scene.plant, 0),
                               after = MakePlant(scene.events[0].plant, 0);
  EXPECT_EQ(dynamic_cast<const ArmPlant&>(*after).physical()[ArmValue::kStiffness],
            (std::vector<double>{160, 200}));
  const std::vector<Eigen::VectorXd> tasks = SceneTasks(scene, before->task_box());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(before->nu());
  ASSERT_EQ(r.online_norm_y.size(), 8u);
  for (int k = 1; k <= 8; ++k) {
    const double y_before = before->Run(tasks[k - 1], zero).y.norm(),
                 y_after = after->Run(tasks[k - 1], zero).y.norm();
    EXPECT_NE(y_before, y_after);
    EXPECT_EQ(r.online_norm_y[k - 1], k < 5 ? y_before : y_after) << "task " << k;
  }
  // Held-out: U = 0 on the plant of the task just learned (checkpoints 0 and 4: before).
  double y0_before = 0, y0_after = 0;
  const std::vector<Eigen::VectorXd> heldout = HeldoutTasks(scene, before->task_box());
  for (const Eigen::VectorXd& p : heldout) {
    y0_before += before->Run(p, zero).y.norm() / heldout.size();
    y0_after += after->Run(p, zero).y.norm() / heldout.size();
  }
  ASSERT_EQ(r.checkpoints.size(), 4u);  // 0, 4, 5, 8
  EXPECT_DOUBLE_EQ(r.checkpoints[1].mean_y0, y0_before);
  EXPECT_DOUBLE_EQ(r.checkpoints[2].mean_y0, y0_after);
  EXPECT_DOUBLE_EQ(r.checkpoints[3].mean_y0, y0_after);
  ASSERT_TRUE(r.summary.contains("events"));
  EXPECT_EQ(r.summary["events"][0]["at"], 5);
  EXPECT_EQ(r.summary["events"][0]["set"]["plant.drive_damping"], 0.5);
  EXPECT_NE(ReadTextFile(o.out_dir + "/fig5_learning_curve.gp")
                .find("set arrow from 5, graph 0 to 5, graph 1"),
            std::string::npos);
  EXPECT_NE(
      Lines(ReadTextFile(o.out_dir + "/heldout.csv"))[0].find("norm_y0,norm_y0_event1,norm_y_k0"),
      std::string::npos);
}

TEST(PayloadScene, TheFourParameterBoxAndGridRoundTripThroughTheSavedState) {
  // The shipped scene with a per-axis width (narrow on μ), on few tasks.
  const Scene scene =
      Shipped("payload", {"tasks.count=8", "heldout.count=6", "heldout.at=[4]",
                          "learner.options.width=[3.14,3.14,3.14,0.25]", "compare.table_at=[]"});
  RunOptions o = Options("payload");
  const RunResult r = RunScene(scene, o);
  const SavedLearner saved = LoadSavedLearner(o.out_dir + "/learner_state.json", o.cache_dir);
  const TaskBox& box = saved.plant->task_box();
  ASSERT_EQ(box.dim(), 4);
  EXPECT_EQ(box.upper()[3], 0.5);
  EXPECT_EQ(box.name(3), "p4 (payload)");
  EXPECT_EQ(saved.learner->options()["nodes"], Json({3, 3, 5, 2}));
  EXPECT_EQ(saved.learner->options()["width"], Json({3.14, 3.14, 3.14, 0.25}));
  // μ is drawn per task, in the box, for the learning sequence and the held-out set.
  const std::vector<Eigen::VectorXd> tasks = SceneTasks(scene, box),
                                     heldout = HeldoutTasks(scene, box);
  for (const std::vector<Eigen::VectorXd>* set : {&tasks, &heldout}) {
    double lo = 1, hi = 0;
    for (const Eigen::VectorXd& p : *set) {
      ASSERT_EQ(p.size(), 4);
      lo = std::min(lo, p[3]);
      hi = std::max(hi, p[3]);
    }
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 0.5);
    EXPECT_GT(hi - lo, 0.1);
  }
  // The reloaded learner on the reloaded plant gives the run's final held-out figure.
  double mean_y = 0;
  for (const Eigen::VectorXd& p : heldout) {
    mean_y += saved.plant->Run(p, saved.learner->Predict(p)).y.norm() / heldout.size();
  }
  ASSERT_EQ(r.checkpoints.back().tasks, 8);
  EXPECT_DOUBLE_EQ(mean_y, r.checkpoints.back().mean_y);
  EXPECT_NE(mean_y,
            r.checkpoints.back().mean_y0);  // K is no longer 0 (after 8 tasks, not better yet)
}

}  // namespace
}  // namespace experiment_test
}  // namespace taskff
