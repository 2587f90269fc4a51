// One writer per folder, for every writer: a second writer of a folder another process
// holds is refused with exit 2 naming the holder's PID and command, before it writes; a
// lock a killed process held is free again; two locks of one process exclude each other.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "src/io/files.h"
#include "src/io/json_util.h"
#include "tests/test_util.h"

namespace taskff {
namespace folder_lock_test {
namespace {

namespace fs = std::filesystem;
using testing_util::RunShell;
using testing_util::RunTaskffTool;

const std::string kSets = " --set tasks.count=3 --set heldout.count=2 --set 'heldout.at=[]'";
const std::string kSmall = kSets + " --no-plots";

std::string Dir(const std::string& name) {
  return testing_util::FreshTempDir("taskff_lock_" + name);
}

// What a refusal must say: that the folder is busy, and this test process as its holder.
void ExpectRefusedWhileHeld(const std::string& dir, const std::string& args) {
  const FolderLock held(dir, FolderLock::Mode::kRefuse);
  const auto [rc, out] = RunTaskffTool(args);
  EXPECT_EQ(rc, 2) << args << "\n" << out;
  EXPECT_NE(out.find("folder '" + dir + "' is being written by another process (pid " +
                     std::to_string(getpid()) + ": "),
            std::string::npos)
      << args << "\n"
      << out;
  EXPECT_NE(out.find("program_tests"), std::string::npos) << "the holder's command: " << out;
}

TEST(FolderLock, EveryWriterIsRefusedWhileAnotherHoldsTheFolder) {
  const std::string scenes = TASKFF_SOURCE_DIR "/scenes/";
  const std::string run = Dir("run");
  ExpectRefusedWhileHeld(run, "run " + scenes + "fig5.json --out " + run + kSmall);
  EXPECT_FALSE(fs::exists(run + "/curve.csv"));  // refused before it wrote
  const std::string compare = Dir("compare");
  ExpectRefusedWhileHeld(compare, "compare " + scenes + "compare.json --out " + compare + kSets);
  const std::string sweep = Dir("sweep");
  ExpectRefusedWhileHeld(sweep, "sweep " + scenes + "fig5.json --grid learner.options.rho=1e-6 " +
                                    "--seeds 1 --out " + sweep + kSets);
  EXPECT_FALSE(fs::exists(sweep + "/sweep.json"));
  // A finished run (not held now) to report and resume from.
  ASSERT_EQ(RunTaskffTool("run " + scenes + "fig5.json --out " + run + kSmall).first, 0);
  ExpectRefusedWhileHeld(run, "run --resume " + run + " --no-plots");
  const std::string report = Dir("report");
  ExpectRefusedWhileHeld(report, "report --out " + report + " a=" + run + " b=" + run);
  const std::string render = Dir("render");
  ExpectRefusedWhileHeld(render, "render --out " + render + " --fps 2");
  EXPECT_FALSE(fs::exists(render + "/frame_00000.png"));
  // Free again, each writes.
  EXPECT_EQ(RunTaskffTool("report --out " + report + " a=" + run + " b=" + run).first, 0);
  EXPECT_EQ(RunTaskffTool("render --out " + render + " --fps 2").first, 0);
}

TEST(FolderLock, ASecondRunIntoABusyFolderIsRefusedAndTheFirstsFilesAreItsOwn) {
  const std::string dir = Dir("busy");
  const std::string scene = TASKFF_SOURCE_DIR "/scenes/fig5.json";
  const std::string first = std::string(TASKFF_TOOL) + " run " + scene + " --out " + dir +
                            " --no-plots --set tasks.count=400 --set heldout.count=20 --seed 1";
  const auto [rc, out] = RunShell(
      "(" + first + " > " + dir + ".first 2>&1 & pid=$!; " + "while [ ! -s " + dir +
      "/curve.csv ]; do sleep 0.05; done; " + TASKFF_TOOL + " run " + scene + " --out " + dir +
      " --no-plots --seed 2; echo \"second $? first $pid\"; wait $pid; echo \"first exit $?\")");
  EXPECT_NE(out.find("second 2 first "), std::string::npos) << out;
  const std::string pid =
      out.substr(out.find("second 2 first ") + 15,
                 out.find('\n', out.find("second 2 first ")) - out.find("second 2 first ") - 15);
  EXPECT_NE(out.find("is being written by another process (pid " + pid + ": " + TASKFF_TOOL +
                     " run " + scene),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("first exit 0"), std::string::npos) << out;
  const Json summary = Json::parse(ReadTextFile(dir + "/summary.json"));
  EXPECT_EQ(summary["scene"]["seed"], 1) << "the first run's own results";
}

TEST(FolderLock, ALockAKilledProcessHeldIsFreeAgain) {
  const std::string dir = Dir("stale");
  const pid_t child =
      testing_util::SpawnQuietly({TASKFF_TOOL, "run", TASKFF_SOURCE_DIR "/scenes/fig5.json",
                                  "--out", dir, "--no-plots", "--set", "tasks.count=2000"});
  ASSERT_GT(child, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fs::exists(dir + "/curve.csv") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // The run holds it (a refusal names it), then is killed: the lock file stays behind,
  // the lock does not, and the next writer takes the folder.
  try {
    const FolderLock probe(dir, FolderLock::Mode::kRefuse);
    ADD_FAILURE() << "the running taskff did not hold its folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(child) + ": " + TASKFF_TOOL),
              std::string::npos)
        << e.what();
  }
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_TRUE(fs::exists(dir + "/" + kLockFileName));  // inside the folder
  const auto [rc, out] =
      RunTaskffTool("run " TASKFF_SOURCE_DIR "/scenes/fig5.json --out " + dir + kSmall);
  EXPECT_EQ(rc, 0) << out;
}

TEST(FolderLock, TwoLocksOfOneProcessExcludeEachOther) {
  // Another thread, or a writer started inside a writer (a Python learner's nested run):
  // refused, and named as this process.
  const std::string dir = Dir("same_process");
  {
    const FolderLock outer(dir, FolderLock::Mode::kRefuse);
    try {
      const FolderLock inner(dir + "/", FolderLock::Mode::kRefuse);  // the same folder
      ADD_FAILURE() << "a second lock of one folder was taken";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("is being written by this process, by another writer"),
                std::string::npos)
          << e.what();
    }
    bool refused = false;
    std::thread([&] {
      try {
        const FolderLock other(dir, FolderLock::Mode::kRefuse);
      } catch (const std::runtime_error&) {
        refused = true;
      }
    }).join();
    EXPECT_TRUE(refused);
  }
  EXPECT_NO_THROW(FolderLock(dir, FolderLock::Mode::kRefuse));  // released with the outer
}

}  // namespace
}  // namespace folder_lock_test
}  // namespace taskff
