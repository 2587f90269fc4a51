// Helpers shared by the tests.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "src/numerics/task_box.h"

extern char** environ;

namespace taskff {
namespace testing_util {

/// The arm's task box [T VI-B]: p1, p2 in [π/4, 3π/4], p3 in [−π/2, π/2].
inline TaskBox ArmTaskBox() {
  return TaskBox(Eigen::Vector3d(M_PI / 4, M_PI / 4, -M_PI / 2),
                 Eigen::Vector3d(3 * M_PI / 4, 3 * M_PI / 4, M_PI / 2), {"p1", "p2", "p3"});
}

/// Starts a program (args[0], a path) with its stderr sent to /dev/null; its process id,
/// or 0 if it could not be started.
inline pid_t SpawnQuietly(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const int error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : 0;
}

/// The message of the exception f() throws, or "(no error)".
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

/// A path in GoogleTest's temporary folder named `name`, removed with all it holds: each
/// test starts from no such file or folder.
inline std::string FreshTempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + name;
  std::filesystem::remove_all(dir);
  return dir;
}

/// The files of a folder but its taskff marker (.taskff) and lock: a cache's entries.
inline std::vector<std::string> EntriesOf(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name != ".taskff" && name != ".taskff.lock") names.push_back(name);
  }
  return names;
}

/// Runs a shell command: its exit code and what it printed on both streams.
inline std::pair<int, std::string> RunShell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  return {WEXITSTATUS(pclose(pipe)), out};
}

#ifdef TASKFF_TOOL
/// The taskff program the tests run: this build's, or TASKFF_TOOL_UNDER_TEST's (to run the
/// program's tests against another build of it, an older one say).
inline std::string TaskffTool() {
  const char* other = std::getenv("TASKFF_TOOL_UNDER_TEST");
  return other != nullptr && *other != '\0' ? other : TASKFF_TOOL;
}
/// Runs the taskff program with `args` (a shell word list): its exit code and what it
/// printed on both streams.
inline std::pair<int, std::string> RunTaskffTool(const std::string& args) {
  return RunShell(TaskffTool() + " " + args);
}
#endif

}  // namespace testing_util
}  // namespace taskff
