// What taskff refuses, through the program: every input that once gave a silent wrong
// result, a crash, a hang or a command run from a scene now gets exit 2 (or 3 for a run
// that is not a result) and a message that names the field or the argument, and writes
// nothing under a final name.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "src/io/files.h"
#include "tests/test_util.h"

namespace taskff {
namespace refusal_test {
namespace {

namespace fs = std::filesystem;
using testing_util::RunShell;
using testing_util::RunTaskffTool;

const std::string kScenes = std::string(TASKFF_SOURCE_DIR) + "/scenes/";
const std::string kSmall =
    " --set tasks.count=3 --set heldout.count=2 --set 'heldout.at=[]' --no-plots";

std::string Dir(const std::string& name) {
  return testing_util::FreshTempDir("taskff_refusal_" + name);
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Runs taskff; expects the exit code and a message holding `says`.
void ExpectRefused(const std::string& args, int code, const std::string& says) {
  const auto [rc, out] = RunTaskffTool(args);
  EXPECT_EQ(rc, code) << args << "\n" << out;
  EXPECT_NE(out.find(says), std::string::npos) << args << "\n" << out;
}

// One refusal: what follows the command's common part, and what the message must hold.
struct Refused {
  std::string args;
  std::string says;
};

// Runs `common + args` of each, every one refused with exit 2 and its message.
void ExpectAllRefused(const std::string& common, const std::vector<Refused>& cases) {
  for (const auto& c : cases) ExpectRefused(common + c.args, 2, c.says);
}

// A name the program does not know gets the closest it does, or the list of them.
TEST(Refusal, UnknownNamesGetTheClosestKnownOne) {
  const std::string fig5 = "run " + kScenes + "fig5.json --out " + Dir("names") + kSmall;
  ExpectAllRefused(
      fig5,
      {{" --set tasks.cout=3", "'tasks.cout' = 3: unknown field (did you mean 'count'?)"},
       {" --set learner.options.rhoo=1", "option 'rhoo' = 1: unknown option (did you mean 'rho'?)"},
       {" --set learner.options.zzzzzz=1", "unknown option (valid: c, "},
       {" --set learner.name=adaptive_afine",
        "unknown learner 'adaptive_afine' (did you mean 'adaptive_affine'?"},
       {" --set plant.type=armm", "must be arm or analytic (did you mean 'arm'?)"},
       {" --set tasks.generator=chaned", "(did you mean 'chained'?)"},
       {" --sed 2", "taskff run: '--sed': did you mean '--seed' or '--set'?"}});
  ExpectRefused("runn", 2, "unknown subcommand 'runn' (did you mean 'run'?; known: simulate");
}

TEST(Refusal, IntegersThatWouldWrapAroundAreNamed) {
  const std::string d = Dir("wrap");
  const std::string run = "run " + kScenes + "fig5.json --out " + d + " --no-plots --set ";
  ExpectAllRefused(
      run, {{"tasks.count=4294967297", "'tasks.count' = 4294967297: must be ≤ 1000000"},
            {"heldout.count=4294967297", "'heldout.count' = 4294967297: must be ≤ 100000"},
            {"'heldout.at=[4294967297]'",
             "'heldout.at' = [4294967297]: every entry must be an integer in"},
            {"'events=[{\"at\": 4294967297, \"set\": {\"plant.payload\": 0.1}}]'",
             "'events[0].at' = 4294967297: must be ≤"},
            {"'learner.options.nodes=[3,3,4294967301]'", "'nodes' = [3,3,4294967301]: every entry"},
            {"'learner.options.nodes=[30,30,30]'", "at most 1000 nodes in all"},
            {"tasks.count=1e9", "'tasks.count' = 1000000000.0: must be an integer"},
            {"heldout.count=1e9", "'heldout.count' = 1000000000.0: must be an integer"}});
  ExpectRefused("run " + kScenes + "fig5.json --out " + d + " --seed 18446744073709551615", 2,
                "--seed 18446744073709551615: must be an integer in [0, 9000000000000000]");
  ExpectRefused("run " + kScenes + "fig5.json --out " + d + " --threads 100000", 2, "--threads");
  ExpectRefused("compare " + kScenes + "compare.json --out " + d + " --jobs 100000", 2, "--jobs");
  EXPECT_FALSE(fs::exists(d));
}

TEST(Refusal, CommandLineListsAreParsedWhole) {
  const std::string d = Dir("lists");
  ASSERT_EQ(RunTaskffTool("run " + kScenes + "fig5.json --out " + d + kSmall).first, 0);
  const std::string eval = "eval " + d + "/learner_state.json";
  ExpectRefused(eval + " --tasks '1,2,0.5x'", 2,
                "--tasks: task 1: entry 3 '0.5x' is not a finite number");
  ExpectRefused(eval + " --tasks ''", 2, "--tasks is empty");
  ExpectRefused(eval + " --tasks ';'", 2, "--tasks: task 1 is empty");
  ExpectRefused(eval + " --tasks '1,2,1e400'", 2, "entry 3 '1e400' is not a finite number");
  ExpectRefused(eval + " --tasks '1.5,1.8'", 2,
                "task 1 '1.5,1.8' has 2 values, the learner expects 3");
  ExpectRefused(eval + " --heldout 0", 2, "--heldout");
  ExpectRefused("simulate --u 1,2,x", 2, "--u");
  const std::pair<const char*, const char*> seeds[] = {
      {"18446744073709551615", "'18446744073709551615' is not a seed"},
      {"0-20000", "more than 10000 seeds"},
      {"1,2,1", "the seed 1 is given twice"},
      // A leading zero reached a JSON parser, whose exception aborted the program (fuzz_cli).
      {"01,1", "the seed 1 is given twice"},
      {"1-0x5", "'0x5' is not a seed"}};
  for (const auto& [list, message] : seeds) {
    ExpectRefused("sweep " + kScenes + "fig5.json --seeds " + list + " --plan --out " + d + "_s", 2,
                  message);
  }
  EXPECT_FALSE(fs::exists(d + "_s"));
  ExpectRefused("frobnicate", 2, "unknown subcommand 'frobnicate' (known: simulate, run,");
}

TEST(Refusal, TheTimeStepIsRefusedByValue) {
  ExpectRefused("simulate --max-timestep 1e-12", 2, "max_timestep must be in [1e-06, 0.0384615] s");
  ExpectRefused("simulate --max-timestep 1e-9", 2, "got 1e-09");  // it hung: 2e9 steps
  ExpectRefused("simulate --max-timestep 0.05", 2, "got 0.05");
  EXPECT_EQ(RunTaskffTool("simulate --max-timestep 0.01").first, 0);  // lands on 1/182
}

// A label or a grid value with quotes and gnuplot's system() must stay text: the plot is
// drawn, and nothing runs.
TEST(Refusal, NoStringFromASceneRunsAsAPlotCommand) {
  const std::string d = Dir("inject"), marker = d + "_pwned";
  const std::string evil = "x' . system('touch " + marker + "') . '";
  const std::string scene = d + "_scene.json";
  Write(scene, "{\"name\": \"inject`touch " + marker +
                   "`\", \"plant\": {\"type\": \"analytic\"},"
                   " \"tasks\": {\"count\": 4}, \"heldout\": {\"count\": 3},"
                   " \"compare\": {\"learners\": [{\"label\": \"" +
                   evil + "\", \"name\": \"zero\"}], \"seeds\": [1]}}");
  const auto [rc, out] = RunTaskffTool("compare " + scene + " --out " + d + " --jobs 1");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_FALSE(fs::exists(marker)) << "a command ran from the scene";
  if (RunShell("gnuplot --version").first == 0) {
    EXPECT_TRUE(fs::exists(d + "/comparison_heldout.png"));
  }
  const auto [rc2, out2] =
      RunTaskffTool("sweep " + scene + " --grid \"name=a'b,c\" --seeds 1 --out " +
                    Dir("inject_sweep") + " --jobs 1");
  EXPECT_EQ(rc2, 0) << out2;
  EXPECT_FALSE(fs::exists(marker));
  fs::remove(scene);
}

TEST(Refusal, SweepsMeanWhatTheySay) {
  const std::string d = Dir("sweep");
  // The grid wins over a compare learner's own options: c = 3 and c = 7 run as asked.
  const std::string scene = d + "_scene.json";
  Write(scene,
        "{\"plant\": {\"type\": \"analytic\"}, \"tasks\": {\"count\": 4}, \"heldout\": {\"count\": "
        "3},"
        " \"compare\": {\"learners\": [{\"label\": \"a\", \"name\": \"adaptive_affine\", "
        "\"options\": {\"c\": 1}}],"
        " \"seeds\": [1]}}");
  const auto [rc, out] =
      RunTaskffTool("sweep " + scene + " --grid learner.options.c=3,7 --out " + d + " --jobs 1");
  ASSERT_EQ(rc, 0) << out;
  for (const char* c : {"3", "7"}) {
    const std::string summary =
        ReadTextFile(d + "/cells/c=" + std::string(c) + "_seed=1/summary.json");
    EXPECT_NE(summary.find("\"c\": " + std::string(c)), std::string::npos) << c << "\n" << summary;
  }
  ExpectRefused("sweep " + scene + " --grid seed=1,2 --out " + d + "_2", 2,
                "--grid 'seed=1,2': the seeds are swept by the seed list, not as a grid field");
  ExpectRefused("sweep " + scene + " --grid learner.options.c=3,3 --out " + d + "_2", 2,
                "the value '3' is given twice");
  ExpectRefused("sweep " + scene + " --grid 'name=a/b,a b' --out " + d + "_2", 2,
                "would share the folder");
  const std::string labels = d + "_labels.json";
  Write(labels,
        "{\"plant\": {\"type\": \"analytic\"}, \"compare\": {\"learners\": [{\"label\": \"a/b\", "
        "\"name\": \"zero\"},"
        " {\"label\": \"a b\", \"name\": \"zero\"}]}}");
  ExpectRefused("compare " + labels + " --out " + d + "_2", 2, "labels must differ");
  fs::remove(labels);
  EXPECT_FALSE(fs::exists(d + "_2"));
  // A damaged plan or cell is named, exit 2.
  const std::string plan = ReadTextFile(d + "/sweep.json");
  Write(d + "/sweep.json", plan.substr(0, plan.size() / 2));
  ExpectRefused("collect " + d, 2, "sweep plan '" + d + "/sweep.json' is damaged");
  ExpectRefused("sweep --resume " + d, 2, "is damaged");
  Write(d + "/sweep.json", plan);
  const std::string cell = d + "/cells/c=3_seed=1";
  const std::string timing = ReadTextFile(cell + "/timing.json");
  Write(cell + "/timing.json", timing.substr(0, timing.size() / 2));
  ExpectRefused("collect " + d, 2, "sweep cell 'c=3_seed=1'");
  Write(cell + "/timing.json", timing);
  std::string summary = ReadTextFile(cell + "/summary.json");
  summary.replace(summary.find("\"online\": {"), 11,
                  "\"online\": 5, \"was_online\": {");  // a wrong shape
  Write(cell + "/summary.json", summary);
  ExpectRefused("collect " + d, 2,
                "sweep cell 'c=3_seed=1': '" + cell +
                    "/summary.json' has changed since taskff "
                    "wrote it");
  fs::remove(scene);
}

TEST(Refusal, RunsDoNotMix) {
  const std::string a = Dir("mix_a"), b = Dir("mix_b");
  ASSERT_EQ(RunTaskffTool("run " + kScenes + "fig5.json --out " + a + kSmall).first, 0);
  ExpectRefused("run " + kScenes + "illustrative.json --resume " + a, 2, "give no scene file");
  // A checkpoint resumed in another run's folder: refused, that folder's curve untouched.
  ASSERT_EQ(RunTaskffTool("run " + kScenes + "illustrative.json --out " + b + kSmall).first, 0);
  const std::string curve = ReadTextFile(b + "/curve.csv");
  fs::copy_file(a + "/checkpoint.json", b + "/checkpoint.json",
                fs::copy_options::overwrite_existing);
  ExpectRefused("run --resume " + b, 2, "is not the run of its checkpoint");
  EXPECT_EQ(ReadTextFile(b + "/curve.csv"), curve);
  // A new run into an old folder: nothing of the old run is left beside the new results.
  Write(a + "/fig5_learning_curve.png", "old");
  Write(a + "/checkpoint.json.tmp.host.1.2", "half");
  const auto [rc, out] = RunTaskffTool("run " + kScenes + "fig5.json --out " + a + kSmall);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("held an earlier run's results"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(a + "/fig5_learning_curve.png"));
  EXPECT_FALSE(fs::exists(a + "/checkpoint.json.tmp.host.1.2"));
  // The folder of a scene's name stays under out/.
  const std::string cwd = Dir("cwd");
  fs::create_directories(cwd);
  const auto [rc2, out2] = RunShell("cd " + cwd + " && " + std::string(TASKFF_TOOL) + " run " +
                                    kScenes + "fig5.json --set 'name=\"../../escaped\"'" + kSmall);
  ASSERT_EQ(rc2, 0) << out2;
  EXPECT_TRUE(fs::exists(cwd + "/out/..-..-escaped/summary.json"));
}

TEST(Refusal, PhysicsLimitsAreInputErrorsOrDivergedTasks) {
  const std::string d = Dir("physics");
  // An event that would change the task parameters fails on load, before any file.
  ExpectRefused(
      "run " + kScenes + "fig5.json --out " + d +
          " --set 'events=[{\"at\": 2, \"set\": {\"plant.payload_is_task_parameter\": true}}]'" +
          kSmall,
      2, "'events[0].set': the changed plant must keep the sizes");
  EXPECT_FALSE(fs::exists(d));
  // A noise so large that ‖Y‖ overflows: the tasks diverge, the learner takes no update.
  ASSERT_EQ(
      RunTaskffTool("run " + kScenes + "fig5.json --out " + d + " --set plant.noise=1e200" + kSmall)
          .first,
      0);
  const std::string curve = ReadTextFile(d + "/curve.csv");
  EXPECT_EQ(curve.find("updated"), std::string::npos) << curve;
  EXPECT_NE(curve.find("diverged"), std::string::npos) << curve;
  // A payload that makes every held-out task diverge: R is not a number, exit 3.
  ExpectRefused("run " + kScenes + "fig5.json --out " + d +
                    " --set 'events=[{\"at\": 2, \"set\": {\"plant.payload\": 1e308}}]'" + kSmall,
                3, "the run's held-out R diverged");
}

// A model file's value out of its range, or one the plant does not model, is refused when
// the model loads, through every command that builds the arm: exit 2, the element and the
// attribute named, no output folder made.
TEST(Refusal, AModelFilesValuesAreCheckedAsAScenesAre) {
  const std::string d = Dir("model_values");
  fs::create_directories(d);
  std::string arm = ReadTextFile(std::string(TASKFF_SOURCE_DIR) + "/models/flexible_arm.xml");
  const std::string gamma1 = "armature=\"2\" damping=\"0\"/>";
  arm.replace(arm.find(gamma1), gamma1.size(), "armature=\"-1\" damping=\"0\"/>");
  Write(d + "/bad.xml", arm);
  const std::string says = "joint 'gamma1' armature = -1: must be positive (rotor_inertia)";
  ExpectRefused("run " + kScenes + "fig5.json --out " + d + "/run --set plant.model_path=" + d +
                    "/bad.xml" + kSmall,
                2, says);
  EXPECT_FALSE(fs::exists(d + "/run"));
  ExpectRefused("simulate --model " + d + "/bad.xml", 2, says);
  ExpectRefused("compare " + kScenes + "compare.json --out " + d + "/cmp --set plant.model_path=" +
                    d + "/bad.xml --set tasks.count=3 --set heldout.count=2",
                2, says);
  EXPECT_FALSE(fs::exists(d + "/cmp"));
  std::string spring = ReadTextFile(std::string(TASKFF_SOURCE_DIR) + "/models/flexible_arm.xml");
  const std::string q1 = "<joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\"/>";
  spring.replace(spring.find(q1), q1.size(),
                 "<joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\" stiffness=\"5\"/>");
  Write(d + "/spring.xml", spring);
  ExpectRefused("simulate --model " + d + "/spring.xml", 2,
                "joint 'q1' stiffness = 5: a spring on a joint's own angle is not part");
}

// Every attribute the plant reads, out of its range in the model file, through the program:
// exit 2 naming the element and attribute (or MuJoCo's own refusal naming the body), and a
// run given that file writes nothing.
TEST(Refusal, EveryModelFileValueOutOfRangeIsRefusedNamingIt) {
  const std::string d = Dir("model_attributes");
  fs::create_directories(d);
  const std::string arm = ReadTextFile(std::string(TASKFF_SOURCE_DIR) + "/models/flexible_arm.xml");
  const std::string rotor1 = "armature=\"2\" damping=\"0\"/>\n      <inertial pos=\"0 0 0\" mass";
  const std::string link1 =
      "mass=\"1\" diaginertia=\"1e-4 0.0833333333333333 0.0833333333333333\"/>\n      <geom "
      "name=\"link1\"";
  const std::string q1 = "<joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\"/>";
  struct Case {
    std::string old_text, new_text, says;
  };
  const std::vector<Case> cases = {
      {"name=\"spring1\" stiffness=\"200\"", "name=\"spring1\" stiffness=\"-200\"",
       "tendon 'spring1' stiffness = -200: must be positive (stiffness)"},
      {"name=\"spring1\" stiffness=\"200\"", "name=\"spring1\" stiffness=\"0\"",
       "tendon 'spring1' stiffness = 0: must be positive (stiffness)"},
      {rotor1, "armature=\"2\" damping=\"-1\"/>\n      <inertial pos=\"0 0 0\" mass",
       "joint 'gamma1' damping = -1: must be ≥ 0 (drive_damping)"},
      {rotor1, "armature=\"nan\" damping=\"0\"/>\n      <inertial pos=\"0 0 0\" mass",
       "joint 'gamma1' armature = nan: must be positive (rotor_inertia)"},
      {q1, "<joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\" frictionloss=\"-0.1\"/>",
       "joint 'q1' frictionloss = -0.1: must be ≥ 0 (link_friction)"},
      {q1, "<joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\" damping=\"-0.1\"/>",
       "joint 'q1' damping = -0.1: must be ≥ 0 (link_damping)"},
      {"name=\"spring2\" stiffness=\"200\" damping=\"0\"",
       "name=\"spring2\" stiffness=\"200\" damping=\"-3\"",
       "tendon 'spring2' damping = -3: damping on a spring is not modelled"},
      {link1,
       "mass=\"0\" diaginertia=\"1e-4 0.0833333333333333 0.0833333333333333\"/>\n      <geom "
       "name=\"link1\"",
       "mass and inertia of moving bodies must be larger than mjMINVAL\nObject name = link1"},
      {link1, "mass=\"1\" diaginertia=\"0 0 0\"/>\n      <geom name=\"link1\"",
       "Object name = link1"},
      {link1,
       "mass=\"1\" diaginertia=\"1e-4 -0.0833333333333333 0.0833333333333333\"/>\n      <geom "
       "name=\"link1\"",
       "Object name = link1"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    std::string xml = arm;
    ASSERT_NE(xml.find(c.old_text), std::string::npos) << c.old_text;
    xml.replace(xml.find(c.old_text), c.old_text.size(), c.new_text);
    const std::string file = d + "/case" + std::to_string(k) + ".xml";
    Write(file, xml);
    ExpectRefused("simulate --model " + file, 2, c.says);
  }
  ExpectRefused("run " + kScenes + "fig5.json --out " + d + "/run --set plant.model_path=" + d +
                    "/case0.xml" + kSmall,
                2, cases[0].says);
  EXPECT_FALSE(fs::exists(d + "/run"));
}

}  // namespace
}  // namespace refusal_test
}  // namespace taskff
