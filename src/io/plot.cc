#include "src/io/plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "src/io/files.h"

extern char** environ;

namespace taskff {

std::string GnuplotQuote(const std::string& text) {
  std::string q = "'";
  for (const char c : text) {
    if (c == '\'')
      q += "''";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      q += ' ';  // a newline would end the command
    else
      q += c;
  }
  return q + "'";
}

namespace {

// Runs gnuplot with `args` in dir, its stdout to /dev/null and its stderr into log (or
// /dev/null); no shell is involved, so no name reaches one. Returns gnuplot's exit
// status (−1 if it could not be started).
int RunGnuplot(const std::string& dir, std::vector<std::string> args, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW, 0644);
  args.insert(args.begin(), "gnuplot");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int started = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

bool GnuplotAvailable() {
  static const bool available = RunGnuplot(".", {"--version"}, "/dev/null") == 0;
  return available;
}

bool Plot(const std::string& dir, const std::string& name, const std::string& script, int width,
          int height) {
  if (!GnuplotAvailable()) {
    std::fprintf(stderr, "taskff: gnuplot not found: %s.png not drawn (install gnuplot-nox)\n",
                 name.c_str());
    return false;
  }
  const std::string gp = dir + "/" + name + ".gp";
  namespace fs = std::filesystem;
  const fs::path folder(dir);
  std::error_code ec;
  try {
    // noenhanced: names such as best_fit are printed as they are, not with subscripts.
    WriteFileDurably(gp, "set terminal pngcairo noenhanced size " + std::to_string(width) + "," +
                             std::to_string(height) + " font 'Sans,11'\nset output " +
                             GnuplotQuote(name + ".png.tmp") + "\nset datafile separator ','\n" +
                             script + "\nunset output\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "taskff: %s\n", e.what());
    return false;
  }
  // gnuplot opens its output itself: whatever is under that name (a planted link) goes
  // first, so that it writes a file of its own; the log is opened with O_NOFOLLOW.
  fs::remove(folder / (name + ".png.tmp"), ec);
  if (RunGnuplot(dir, {name + ".gp"}, name + ".gp.log") != 0) {
    std::fprintf(stderr, "taskff: gnuplot failed on %s (see %s.gp.log)\n", gp.c_str(),
                 name.c_str());
    return false;
  }
  fs::rename(folder / (name + ".png.tmp"), folder / (name + ".png"), ec);
  if (ec) {
    std::fprintf(stderr, "taskff: %s.png not written: %s\n", name.c_str(), ec.message().c_str());
    return false;
  }
  fs::remove(folder / (name + ".gp.log"), ec);
  return true;
}

std::vector<std::string> PlotFiles(const std::string& name) {
  return {name + ".png", name + ".gp", name + ".gp.log"};
}

std::string SeriesColor(std::size_t i) {
  static const char* const kColors[] = {"#7f7f7f", "#1b9e77", "#1f78b4", "#e6ab02",
                                        "#a6761d", "#e7298a", "#66a61e", "#d95f02",
                                        "#7570b3", "#e31a1c", "#000000", "#17becf"};
  return std::string("rgb '") + kColors[i % 12] + "'";
}

}  // namespace taskff
