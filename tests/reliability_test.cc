// Reliability: a run killed for real (SIGKILL) and resumed gives the files of an
// uninterrupted run; corrupted and truncated state files are refused; a diverging task
// is recorded and the run goes on.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <thread>

#include "src/experiments/experiment.h"
#include "src/experiments/scene_settings.h"
#include "src/io/files.h"
#include "src/numerics/random.h"
#include "tests/test_util.h"

namespace taskff {
namespace reliability_test {
namespace {

int CountLines(const std::string& path) {
  const std::string text = ReadTextFile(path);
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

std::pair<int, std::string> Taskff(const std::string& args) {
  return testing_util::RunTaskffTool(args);
}

std::string Dir(const std::string& name) {
  return testing_util::FreshTempDir("taskff_reliability_" + name);
}

const std::vector<std::string> kSets = {"tasks.count=80", "heldout.count=8",
                                        "heldout.at=[0,20,40,60]", "output.checkpoint_every=10",
                                        "plant.noise=1e-4"};

std::vector<std::string> RunArgs(const std::string& out, const std::vector<std::string>& extra = {},
                                 const std::string& scene = "fig5") {
  std::vector<std::string> args = {
      TASKFF_TOOL, "run", TASKFF_SOURCE_DIR "/scenes/" + scene + ".json",
      "--out",     out,   "--no-plots",
      "--threads", "2"};
  std::vector<std::string> sets = kSets;
  sets.insert(sets.end(), extra.begin(), extra.end());
  for (const std::string& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return args;
}

std::string Join(const std::vector<std::string>& args) {
  std::string s;
  for (std::size_t i = 1; i < args.size(); ++i) s += " '" + args[i] + "'";
  return s;
}

// The kill point of a test: drawn from a seed that the test prints, so that a failure can
// be replayed (TASKFF_KILL_SEED=<seed> sets it).
int KillPoint(const std::string& name, int first, int count) {
  const char* given = std::getenv("TASKFF_KILL_SEED");
  const std::uint64_t seed =
      given != nullptr ? std::strtoull(given, nullptr, 10) : DeriveSeed(1, name) % 1000;
  std::mt19937_64 rng(seed);
  const int at = first + static_cast<int>(rng() % static_cast<std::uint64_t>(count));
  std::printf("%s: kill point %d from seed %llu (TASKFF_KILL_SEED replays it)\n", name.c_str(), at,
              static_cast<unsigned long long>(seed));
  return at;
}

// Runs a scene (fig5 unless given, with `extra` settings) once through, and once stopped
// for real at a seeded task by `signals` (SIGKILL; SIGINT or SIGTERM, which stop it after
// the task with its checkpoint, exit 130 or 143; or two of them, the second stopping it at
// once) and resumed; every result file must be identical.
void KillAndResume(const std::string& name, const std::vector<std::string>& extra,
                   const std::string& scene = "fig5", const std::vector<int>& signals = {SIGKILL}) {
  const std::string ref = Dir(name + "_ref"), killed = Dir(name + "_killed");
  auto r = Taskff(Join(RunArgs(ref, extra, scene)));
  ASSERT_EQ(r.first, 0) << r.second;

  // The same run, killed for real at a task between 12 and 75.
  const int kill_at = KillPoint(name, 12, 64);
  const pid_t pid = testing_util::SpawnQuietly(RunArgs(killed, extra, scene));
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         (!std::filesystem::exists(killed + "/curve.csv") ||
          CountLines(killed + "/curve.csv") < kill_at + 1)) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  for (const int signal : signals) kill(pid, signal);
  int status = 0;
  waitpid(pid, &status, 0);
  if (signals.front() == SIGKILL) {
    ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  } else {  // stopped by the program itself, with 128 + the first signal
    ASSERT_TRUE(WIFEXITED(status)) << "status " << status;
    ASSERT_EQ(WEXITSTATUS(status), 128 + signals.front());
  }
  const int rows = CountLines(killed + "/curve.csv") - 1;
  std::printf("stopped at task %d (target %d); the curve is readable up to it\n", rows, kill_at);
  if (signals.size() == 1 && signals.front() != SIGKILL) {  // the checkpoint of that task
    EXPECT_EQ(OpenCheckpoint(killed).at("tasks_done"), rows);
  }
  EXPECT_LT(rows, 80);
  EXPECT_FALSE(std::filesystem::exists(killed + "/summary.json"));

  r = Taskff("run --resume '" + killed + "' --no-plots");
  ASSERT_EQ(r.first, 0) << r.second;
  // Every result file (timing.* and checkpoint.json hold wall-clock times).
  for (const char* f : {"curve.csv", "heldout.csv", "heldout_curve.csv", "summary.json",
                        "learner_state.json", "test_motion_learned.csv", "test_motion_zero.csv"}) {
    EXPECT_TRUE(ReadTextFile(ref + "/" + f) == ReadTextFile(killed + "/" + f))
        << f << " differs after resuming at task " << rows;
  }
  EXPECT_EQ(std::filesystem::exists(ref + "/probes.csv"),
            std::filesystem::exists(killed + "/probes.csv"));
  if (std::filesystem::exists(ref + "/probes.csv")) {
    EXPECT_TRUE(ReadTextFile(ref + "/probes.csv") == ReadTextFile(killed + "/probes.csv"))
        << "probes.csv differs after resuming at task " << rows;
  }
  // Resuming a finished run rewrites the same results.
  r = Taskff("run --resume '" + killed + "' --no-plots");
  ASSERT_EQ(r.first, 0) << r.second;
  EXPECT_EQ(ReadTextFile(ref + "/summary.json"), ReadTextFile(killed + "/summary.json"));
}

TEST(Resume, RunKilledWithSigkillResumesToIdenticalFiles) { KillAndResume("papers", {}); }

TEST(Resume, SigintAndSigtermStopAfterTheTaskWithItsCheckpointAndResumeToIdenticalFiles) {
  KillAndResume("sigint", {}, "fig5", {SIGINT});
  KillAndResume("sigterm", {}, "fig5", {SIGTERM});
}

TEST(Resume, ASecondSignalStopsAtOnceAndTheLastCheckpointResumesToIdenticalFiles) {
  KillAndResume("sigint_twice", {}, "fig5", {SIGINT, SIGINT});
  KillAndResume("sigterm_twice", {}, "fig5", {SIGTERM, SIGTERM});
}

TEST(Resume, LeastSquaresLearnersResumeToIdenticalFilesToo) {
  // The RLS covariances and the certainty-equivalent set of tasks seen are in the state.
  KillAndResume("rls_ce", {"learner.options.model_update=\"rls\"",
                           "learner.options.control_update=\"certainty_equivalent\"",
                           "learner.options.ce_every=7"});
  KillAndResume("rls_rls",
                {"learner.options.model_update=\"rls\"", "learner.options.forgetting=0.99",
                 "learner.options.control_update=\"rls\""});
}

TEST(Resume, AProbingRunKilledAmidItsProbesResumesToIdenticalFiles) {
  // 13 runs a task: the kill lands among a task's probes as often as not, and probes.csv
  // then holds rows past the checkpoint that the resume drops and makes again.
  KillAndResume("probing", {"heldout.refine=3", "heldout.at=[0,20,40,60]"}, "fig5_probe");
}

TEST(Resume, AnIdentifyingLearnerResumesToIdenticalFiles) {
  // Its runs kept, its values, the schedule of its identifications and the plans its warm
  // starts begin from are in the state (short plans and identifications: the test is of the
  // state, not of the plans).
  KillAndResume("identified",
                {"learner.options.max_iterations=1", "learner.options.warm_iterations=1",
                 "learner.options.warm_heldout_iterations=1", "learner.options.warm_fresh=false",
                 "learner.options.window=3", "learner.options.identify=[\"stiffness\"]",
                 "learner.options.identify_iterations=3", "heldout.refine=2"},
                "fig5_identified");
}

TEST(Resume, RunsWithSceneEventsResumeToIdenticalFiles) {
  // The plant changes at 25 (stiffness), 31 (noise) and 51 (payload, the task after a
  // checkpoint): a run resumed after an event has the changed plant and its noise stream.
  const std::string events =
      "events=[{\"at\":25,\"set\":{\"plant.stiffness\":[160,200]}},{\"at\":31,\"set\":{\"plant."
      "noise\":3e-4}},"
      "{\"at\":51,\"set\":{\"plant.payload\":0.3}}]";
  KillAndResume("events_a", {events});
  KillAndResume("events_b", {events});  // another random task
}

TEST(Resume, RefusesAnotherSceneAndAMissingCheckpoint) {
  const std::string dir = Dir("other");
  auto r = Taskff(Join(RunArgs(dir)) + " --set tasks.count=20 --set 'heldout.at=[10]'");
  ASSERT_EQ(r.first, 0) << r.second;
  const Scene other =
      LoadScene(TASKFF_SOURCE_DIR "/scenes/fig5.json", {"tasks.count=20", "heldout.at=[10]"});
  RunOptions o;
  o.out_dir = dir;
  o.resume = true;
  o.progress = false;
  try {
    RunScene(other, o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is of another scene or seed"), std::string::npos)
        << e.what();
  }
  r = Taskff("run --resume '" + Dir("empty") + "'");
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("no checkpoint in"), std::string::npos) << r.second;
}

TEST(StateFiles, TruncatedOrCorruptedStateIsRefused) {
  const std::string dir = Dir("state");
  auto r = Taskff(Join(RunArgs(dir)) + " --set tasks.count=6 --set 'heldout.at=[]'");
  ASSERT_EQ(r.first, 0) << r.second;
  const std::string state = ReadTextFile(dir + "/learner_state.json");
  r = Taskff("eval '" + dir + "/learner_state.json' --tasks '1,1,0'");
  EXPECT_EQ(r.first, 0) << r.second;

  std::ofstream(dir + "/truncated.json") << state.substr(0, state.size() / 2);
  r = Taskff("eval '" + dir + "/truncated.json'");
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("is truncated or corrupt"), std::string::npos) << r.second;

  std::string corrupt = state;
  const std::size_t k = corrupt.find("\"K\"");
  const std::size_t digit = corrupt.find_first_of("123456789", k + 40);
  corrupt[digit] = corrupt[digit] == '9' ? '8' : static_cast<char>(corrupt[digit] + 1);
  std::ofstream(dir + "/corrupt.json") << corrupt;
  r = Taskff("eval '" + dir + "/corrupt.json'");
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("checksum does not match"), std::string::npos) << r.second;

  std::string other_version = state;
  other_version.replace(other_version.find("\"version\":2"), 11, "\"version\":9");
  std::ofstream(dir + "/version.json") << other_version;
  r = Taskff("eval '" + dir + "/version.json'");
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("has format version 9"), std::string::npos) << r.second;

  std::string checkpoint = ReadTextFile(dir + "/checkpoint.json");
  std::ofstream(dir + "/checkpoint.json") << checkpoint.substr(0, checkpoint.size() - 20);
  r = Taskff("run --resume '" + dir + "'");
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("is truncated or corrupt"), std::string::npos) << r.second;
}

// Every scene field, tried systematically through the program: a wrong type, a value out
// of range, an unknown key in every object, and the required fields missing. Each must
// exit with 2, name the file, the field and the value, and write nothing.
struct FieldCase {
  const char* set;    // a --set style assignment on the fig5 scene (or "-key" to remove it)
  const char* field;  // the field the message must name
  const char* value;  // the value the message must show
};

const FieldCase kFieldCases[] = {
    {"name=5", "name", "5"},
    {"description=[1]", "description", "[1]"},
    {"comment=2", "comment", "2"},
    {"seed=\"x\"", "seed", "\"x\""},
    {"seed=-1", "seed", "-1"},
    {"seed=1.5", "seed", "1.5"},
    {"frobnicate=1", "frobnicate", "1"},
    {"plant=[]", "plant", "[]"},
    {"plant.type=5", "plant.type", "5"},
    {"plant.type=\"crane\"", "plant.type", "\"crane\""},
    {"plant.noise=\"x\"", "plant.noise", "\"x\""},
    {"plant.noise=-1", "plant.noise", "-1"},
    {"plant.allow_extrapolation=1", "plant.allow_extrapolation", "1"},
    {"plant.model_path=5", "plant.model_path", "5"},
    {"plant.model_path=\"/nonexistent.xml\"", "plant.model_path", "/nonexistent.xml"},
    {"plant.stiffness=\"x\"", "plant.stiffness", "\"x\""},
    {"plant.stiffness=[1,2,3]", "plant.stiffness", "[1,2,3]"},
    {"plant.stiffness=-5", "plant", "-5"},
    {"plant.rotor_inertia=0", "plant", "0"},
    {"plant.drive_damping=-1", "plant", "-1"},
    {"plant.kp=-1", "plant", "-1"},
    {"plant.kd=[1,-1]", "plant", "-1"},
    {"plant.payload=-0.5", "plant.payload", "-0.5"},
    {"plant.payload_is_task_parameter=3", "plant.payload_is_task_parameter", "3"},
    {"plant.payload_max=0", "plant.payload_max", "0"},
    {"plant.spline_degree=1.5", "plant.spline_degree", "1.5"},
    {"plant.spline_degree=7", "plant", "7"},
    {"plant.max_timestep=0", "plant.max_timestep", "0"},
    {"plant.integrator=\"RK5\"", "plant", "RK5"},
    {"plant.foo=1", "plant.foo", "1"},
    {"model.stiffness=-1", "model", "-1"},
    {"model.foo=1", "model.foo", "1"},
    {"tasks=1", "tasks", "1"},
    {"tasks.generator=5", "tasks.generator", "5"},
    {"tasks.generator=\"random\"", "tasks.generator", "\"random\""},
    {"tasks.count=\"x\"", "tasks.count", "\"x\""},
    {"tasks.count=0", "tasks.count", "0"},
    {"tasks.list=\"x\"", "tasks.list", "\"x\""},
    {"tasks.list=[[1,1]]", "tasks.list[0]", "2 components"},
    {"tasks.generator=\"list\"", "tasks.list", "null"},
    {"tasks.foo=1", "tasks.foo", "1"},
    {"learner=\"x\"", "learner", "\"x\""},
    {"-learner.name", "learner.name", "null"},
    {"learner.name=5", "learner.name", "5"},
    {"learner.label=5", "learner.label", "5"},
    {"learner.options=[]", "learner.options", "[]"},
    {"learner.model=\"other\"", "learner.model", "\"other\""},
    {"learner.foo=1", "learner.foo", "1"},
    {"learner.options.rho=-1", "rho", "-1"},
    {"learner.options.rh0=1", "rh0", "1"},
    {"learner.options.model_update=\"lms\"", "model_update", "lms"},
    {"learner.options.forgetting=0.9", "forgetting", "0.9"},
    {"learner.options.control_update=\"ce\"", "control_update", "ce"},
    {"learner.options.ce_every=0", "ce_every", "0"},
    {"learner.options.control_delta=1", "control_delta", "1"},
    {"learner={\"name\":\"adaptive_affine\",\"options\":{\"model_update\":\"rls\",\"delta\":0}}",
     "delta", "0"},
    {"learner={\"name\":\"adaptive_affine\",\"options\":{\"model_update\":\"rls\",\"forgetting\":1."
     "5}}",
     "forgetting", "1.5"},
    {"learner={\"name\":\"adaptive_affine\",\"options\":{\"control_update\":\"rls\",\"control_"
     "forgetting\":0}}",
     "control_forgetting", "0"},
    {"learner={\"name\":\"adaptive_affine\",\"options\":{\"control_update\":\"certainty_"
     "equivalent\",\"ce_ridge\":-1}}",
     "ce_ridge", "-1"},
    {"learner={\"name\":\"best_fit\",\"options\":{\"training\":0}}", "training", "0"},
    {"learner={\"name\":\"best_fit\",\"options\":{\"max_iterations\":0}}", "max_iterations", "0"},
    {"learner={\"name\":\"best_fit\",\"options\":{\"tolerance\":-1}}", "tolerance", "-1"},
    {"learner={\"name\":\"best_fit\",\"options\":{\"traning\":10}}", "traning", "10"},
    {"heldout.count=\"x\"", "heldout.count", "\"x\""},
    {"heldout.count=0", "heldout.count", "0"},
    {"heldout.seed=-1", "heldout.seed", "-1"},
    {"heldout.at=\"x\"", "heldout.at", "\"x\""},
    {"heldout.at=[-1]", "heldout.at", "[-1]"},
    {"heldout.at=[9999]", "heldout.at", "[9999]"},
    {"heldout.foo=1", "heldout.foo", "1"},
    {"output.plots=1", "output.plots", "1"},
    {"output.checkpoint_every=-1", "output.checkpoint_every", "-1"},
    {"output.foo=1", "output.foo", "1"},
    {"compare.learners=\"x\"", "compare.learners", "\"x\""},
    {"compare.learners=[]", "compare.learners", "[]"},
    {"compare.learners=[{\"label\":\"a\"}]", "compare.learners[0].name", "null"},
    {"compare.seeds=[-1]", "compare.seeds", "[-1]"},
    {"compare.foo=1", "compare.foo", "1"},
    {"compare.table_at=[123]", "compare.table_at", "[123]"},
    {"compare.table_at=\"x\"", "compare.table_at", "\"x\""},
    {"compare.baseline=\"zeroo\"", "compare.baseline", "zeroo"},
    {"events=5", "events", "5"},
    {"events=[7]", "events[0]", "7"},
    {"events=[{\"set\":{\"plant.payload\":0.1}}]", "events[0].at", "null"},
    {"events=[{\"at\":0,\"set\":{\"plant.payload\":0.1}}]", "events[0].at", "0"},
    {"events=[{\"at\":501,\"set\":{\"plant.payload\":0.1}}]", "events[0].at", "501"},
    {"events=[{\"at\":10}]", "events[0].set", "null"},
    {"events=[{\"at\":10,\"set\":{}}]", "events[0].set", "{}"},
    {"events=[{\"at\":10,\"set\":{\"plant.payload\":0.1},\"when\":1}]", "events[0].when", "1"},
    {"events=[{\"at\":10,\"set\":{\"plant.stiffnes\":100}}]", "events[0].set.plant.stiffnes",
     "100"},
    {"events=[{\"at\":10,\"set\":{\"plant.payload\":-1}}]", "events[0].set.plant.payload", "-1"},
    {"events=[{\"at\":10,\"set\":{\"plant.stiffness\":\"soft\"}}]", "events[0].set.plant.stiffness",
     "soft"},
    {"events=[{\"at\":10,\"set\":{\"plant.type\":\"analytic\"}}]", "events[0].set.plant.type",
     "plant.<option>"},
    {"events=[{\"at\":10,\"set\":{\"learner.rho\":1}}]", "events[0].set.learner.rho",
     "plant.<option>"},
    {"events=[{\"at\":10,\"set\":{\"plant.spline_degree\":3}}]", "events[0].set", "sizes of U"},
    {"events=[{\"at\":10,\"set\":{\"plant.payload\":0.1}},{\"at\":10,\"set\":{\"plant.payload\":0."
     "2}}]",
     "events[1].at", "10"},
};

TEST(BadScenes, EveryFieldMalformedExitsTwoNamesItAndWritesNothing) {
  const Json base =
      Json::parse(ReadTextFile(TASKFF_SOURCE_DIR "/scenes/fig5.json"), nullptr, true, true);
  int index = 0;
  for (const FieldCase& c : kFieldCases) {
    Json scene = base;
    const std::string set = c.set;
    if (set[0] == '-') {
      const std::string path = set.substr(1);
      scene[path.substr(0, path.find('.'))].erase(path.substr(path.find('.') + 1));
    } else {
      ApplySetting(&scene, set);
    }
    const std::string file =
        ::testing::TempDir() + "bad_field_" + std::to_string(index++) + ".json";
    std::ofstream(file) << scene.dump();
    const std::string out = Dir("bad_field_out");
    const auto r = Taskff("run '" + file + "' --out '" + out + "' --no-plots");
    EXPECT_EQ(r.first, 2) << set << ": " << r.second;
    EXPECT_NE(r.second.find(file), std::string::npos) << set << ": no file in: " << r.second;
    EXPECT_NE(r.second.find("'" + std::string(c.field)), std::string::npos)
        << set << ": no field in: " << r.second;
    EXPECT_NE(r.second.find(c.value), std::string::npos) << set << ": no value in: " << r.second;
    EXPECT_FALSE(std::filesystem::exists(out)) << set << ": the output folder was written";
  }
}

TEST(Divergence, ADivergingTaskIsRecordedAndTheRunGoesOn) {
  // A single-task learner with an absurd self-excitation (1e300) makes every task
  // diverge for real (MuJoCo's BADCTRL). Each is recorded as diverged, with ‖Y‖ = inf
  // written explicitly; the learner takes no update (its U stays 0) and the run goes
  // on to the end and writes every result.
  const std::string dir = Dir("diverge");
  auto r = Taskff("run " TASKFF_SOURCE_DIR "/scenes/single_task.json --out '" + dir +
                  "' --no-plots --set tasks.count=6 --set 'heldout.at=[3]' --set heldout.count=2"
                  " --set learner.options.excitation=1e300");
  ASSERT_EQ(r.first, 0) << r.second;
  const std::string curve = ReadTextFile(dir + "/curve.csv");
  EXPECT_EQ(std::count(curve.begin(), curve.end(), '\n'), 7) << curve;
  EXPECT_NE(curve.find(",inf,"), std::string::npos) << curve;  // ‖Y‖ written as inf, not null
  const Json summary = Json::parse(ReadTextFile(dir + "/summary.json"));
  EXPECT_EQ(summary["online"]["outcomes"]["diverged"].get<int>(), 6);
  EXPECT_TRUE(summary["reduction"].is_number());  // the frozen learner (U = 0) is finite
  const std::string state = ReadTextFile(dir + "/learner_state.json");
  EXPECT_EQ(state.find("nan"), std::string::npos);
  EXPECT_EQ(state.find("inf"), std::string::npos);
  EXPECT_NE(
      state.find("\"u\":{\"cols\":1,\"data\":[0.0,0.0,0.0,0.0,0.0,0.0,0.0,0.0,0.0,0.0,0.0,0.0]"),
      std::string::npos);
}

}  // namespace
}  // namespace reliability_test
}  // namespace taskff
