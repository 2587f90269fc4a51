// The taskff program from outside: what a script sees (stdout, exit codes, files).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "src/io/files.h"
#include "src/io/json_util.h"
#include "src/plants/arm_plant.h"
#include "tests/test_util.h"

namespace taskff_cli_test {
namespace {

struct Output {
  int code;
  std::string out;
};

Output RunTaskff(const std::string& args) {
  const std::string cmd = taskff::testing_util::TaskffTool() + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) out += buffer.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

TEST(TaskffList, NamesEveryLearnerPlantAndSceneWithALineOnEach) {
  const Output learners = RunTaskff("list learners");
  EXPECT_EQ(learners.code, 0) << learners.out;
  EXPECT_NE(learners.out.find("zero                   U = 0: the baseline"), std::string::npos)
      << learners.out;
  for (const char* name : {"adaptive_affine", "probed_gauss_newton", "identified_model", "ceiling"})
    EXPECT_NE(("\n" + learners.out).find(std::string("\n") + name + " "), std::string::npos)
        << name;
  const Output plants = RunTaskff("list plants");
  EXPECT_NE(plants.out.find("arm                    the elastic-joint arm"), std::string::npos)
      << plants.out;
  const Output scenes = RunTaskff("list scenes");
  EXPECT_EQ(scenes.code, 0);
  EXPECT_NE(scenes.out.find("fig5.json "), std::string::npos) << scenes.out;
  EXPECT_EQ(scenes.out.find("does not load"), std::string::npos) << scenes.out;
  const Output bad = RunTaskff("list learner");
  EXPECT_EQ(bad.code, 2) << bad.out;
}

TEST(TaskffSimulate, PrintsYAtFullPrecision) {
  const Output o =
      RunTaskff("simulate --task 1.0471975511965976,1.8325957145940461,1.2217304763960306");
  ASSERT_EQ(o.code, 0) << o.out;
  std::istringstream in(o.out);
  std::string label;
  in >> label;
  ASSERT_EQ(label, "Y:");
  Eigen::VectorXd y(56);
  for (int i = 0; i < 56; ++i) in >> y[i];
  double norm = 0;
  in >> label >> norm;
  EXPECT_EQ(label, "norm_Y:");
  taskff::ArmPlant plant;
  const Eigen::VectorXd expected = plant.Run(plant.TestMotion(), Eigen::VectorXd::Zero(12)).y;
  EXPECT_EQ(y, expected);  // bit-identical: printed with round-trip precision
  EXPECT_EQ(norm, expected.norm());
  // The task it ran, and U, said back.
  EXPECT_NE(o.out.find("task: 1.0471975511965976 1.8325957145940461 1.2217304763960306 (--task); "
                       "U of 12 weights, norm 0\n"),
            std::string::npos)
      << o.out;
}

// The number after "norm_Y:" in what simulate printed.
std::string NormY(const Output& o) {
  const std::size_t at = o.out.find("norm_Y: ");
  return at == std::string::npos ? "" : o.out.substr(at + 8, o.out.find('\n', at) - at - 8);
}

TEST(TaskffSimulate, AModelFilesOwnStiffnessIsThePlantsAndItsParametersArePrinted) {
  // The papers' arm with its springs edited to 150 in the file: its Y is the stock arm's
  // with --stiffness 150, not the stock arm's (the plant wrote its default over the file's).
  std::string xml = taskff::ReadTextFile(TASKFF_SOURCE_DIR "/models/flexible_arm.xml");
  for (std::size_t at = xml.find("stiffness=\"200\""); at != std::string::npos;
       at = xml.find("stiffness=\"200\""))
    xml.replace(at, 15, "stiffness=\"150\"");
  const std::string file = ::testing::TempDir() + "arm_k150.xml";
  std::ofstream(file) << xml;
  const Output edited = RunTaskff("simulate --model " + file);
  const Output overridden = RunTaskff("simulate --stiffness 150");
  const Output stock = RunTaskff("simulate");
  ASSERT_EQ(edited.code, 0) << edited.out;
  EXPECT_EQ(NormY(edited), NormY(overridden));
  EXPECT_NE(NormY(edited), NormY(stock));
  EXPECT_NE(edited.out.find("\"stiffness\":[150.0,150.0]"), std::string::npos) << edited.out;
  EXPECT_NE(edited.out.find("\"overridden\":[]"), std::string::npos) << edited.out;
  EXPECT_NE(overridden.out.find("\"overridden\":[\"stiffness\"]"), std::string::npos);
}

TEST(TaskffSimulate, WritesTheTrajectory) {
  const std::string file = ::testing::TempDir() + "traj.csv";
  std::remove(file.c_str());
  const Output o =
      RunTaskff("simulate --u 1,2,3,4,5,6,7,8,9,10,11,12 --payload 0.2 --trajectory " + file);
  ASSERT_EQ(o.code, 0) << o.out;
  std::ifstream in(file);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,q1,q2,gamma1,gamma2,qd1,qd2,u1,u2,tau1,tau2");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 729);
}

TEST(TaskffSimulate, BadInputExitCodes) {
  Output o = RunTaskff("simulate --task 1,2");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.out.find("expected 3 values, got 2"), std::string::npos) << o.out;
  o = RunTaskff("simulate --task 0.1,1,1");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.out.find("p1 (elbow start) = 0.1"), std::string::npos) << o.out;
  o = RunTaskff("simulate --u 1,2,3");
  EXPECT_EQ(o.code, 2);
  o = RunTaskff("simulate --model /nonexistent.xml");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.out.find("/nonexistent.xml"), std::string::npos);
  o = RunTaskff("simulate --trajectory /nonexistent/dir/t.csv");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.out.find("cannot write '/nonexistent/dir/t.csv'"), std::string::npos) << o.out;
  o = RunTaskff(
      "simulate --u 1e300,1e300,1e300,1e300,1e300,1e300,1e300,1e300,1e300,1e300,1e300,1e300");
  EXPECT_EQ(o.code, 3);
  EXPECT_NE(o.out.find("task failed"), std::string::npos) << o.out;
  o = RunTaskff("frobnicate");
  EXPECT_EQ(o.code, 2);
}

TEST(TaskffRun, RunThenEvalTheSavedState) {
  const std::string out = taskff::testing_util::FreshTempDir("cli_run");
  const Output o =
      RunTaskff("run " TASKFF_SOURCE_DIR "/scenes/fig5.json --out " + out +
                " --no-plots --set tasks.count=5 --set heldout.count=3 --set 'heldout.at=[2]'");
  ASSERT_EQ(o.code, 0) << o.out;
  EXPECT_NE(o.out.find("after    5 tasks (5 learning runs): held-out mean |Y|"), std::string::npos)
      << o.out;
  const Output e =
      RunTaskff("eval " + out + "/learner_state.json --tasks '1.0,2.0,0.5;1.5,1.5,-1'");
  ASSERT_EQ(e.code, 0) << e.out;
  EXPECT_NE(e.out.find("R = mean|Y(U=0)| / mean|Y| = "), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("over 2 tasks"), std::string::npos) << e.out;
}

TEST(TaskffRun, AShortenedRunKeepsTheReachableCheckpointsWithANotice) {
  const std::string out = taskff::testing_util::FreshTempDir("cli_short");
  const Output o = RunTaskff("run " TASKFF_SOURCE_DIR "/scenes/fig5.json --out " + out +
                             " --no-plots --set tasks.count=60 --set heldout.count=3");
  ASSERT_EQ(o.code, 0) << o.out;
  EXPECT_NE(o.out.find("taskff: note: heldout.at 100, 200, 300, 400 dropped: beyond tasks.count "
                       "= 60 (set)"),
            std::string::npos)
      << o.out;
  std::ifstream in(out + "/summary.json");
  std::vector<int> at;
  const taskff::Json summary = taskff::Json::parse(in);
  for (const taskff::Json& c : summary["heldout"]["checkpoints"]) at.push_back(c["tasks"]);
  EXPECT_EQ(at, (std::vector<int>{0, 50, 60}));
}

TEST(TaskffRun, BadSceneAndBadStateExitWithTwo) {
  Output o = RunTaskff("run /nonexistent/scene.json");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.out.find("scene '/nonexistent/scene.json' cannot be opened"), std::string::npos)
      << o.out;
  o = RunTaskff("run " TASKFF_SOURCE_DIR "/scenes/fig5.json --set tasks.count=-3");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.out.find("field 'tasks.count' = -3: must be ≥ 1"), std::string::npos) << o.out;
  o = RunTaskff("run " TASKFF_SOURCE_DIR
                "/scenes/fig5.json --out /proc/cannot --set tasks.count=2 --set 'heldout.at=[]'");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.out.find("output folder '/proc/cannot' cannot be written"), std::string::npos)
      << o.out;
  o = RunTaskff("eval " TASKFF_SOURCE_DIR "/scenes/fig5.json");  // a scene, with comments
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.out.find("is truncated or corrupt (not valid JSON)"), std::string::npos) << o.out;
  const std::string other = ::testing::TempDir() + "not_a_state.json";
  std::ofstream(other) << "{\"format\": \"something else\"}";
  o = RunTaskff("eval " + other);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.out.find("is not a taskff-learner-state file"), std::string::npos) << o.out;
  o = RunTaskff("run --help");
  EXPECT_EQ(o.code, 0);
  EXPECT_NE(o.out.find("--set"), std::string::npos);
}

}  // namespace
}  // namespace taskff_cli_test
