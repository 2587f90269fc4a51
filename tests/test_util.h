// Helpers shared by the tests.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>

namespace taskff {
namespace testing_util {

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

/// Runs a shell command: its exit code and what it printed on both streams.
inline std::pair<int, std::string> RunShell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  return {WEXITSTATUS(pclose(pipe)), out};
}

#ifdef TASKFF_TOOL
/// Runs the taskff program with `args` (a shell word list): its exit code and what it
/// printed on both streams.
inline std::pair<int, std::string> RunTaskffTool(const std::string& args) {
  return RunShell(std::string(TASKFF_TOOL) + " " + args);
}
#endif

}  // namespace testing_util
}  // namespace taskff
