#include "src/rendering/video_pipe.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace taskff {

bool FfmpegAvailable() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/ffmpeg";
    if (access(candidate.c_str(), X_OK) == 0) return true;
  }
  return false;
}

namespace {

std::string FpsText(double fps) {
  std::ostringstream s;
  s.precision(17);
  s << fps;
  return s.str();
}

std::string TemporaryBeside(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string name = "." + p.filename().string() + ".partial-" + std::to_string(getpid());
  return (p.parent_path().empty() ? std::filesystem::path(name) : p.parent_path() / name).string();
}

}  // namespace

VideoPipe::VideoPipe(const std::string& path, int width, int height, double fps)
    : path_(path),
      temporary_(TemporaryBeside(path)),
      frame_bytes_(static_cast<std::size_t>(width) * height * 3) {
  if (width % 2 != 0 || height % 2 != 0) {
    throw std::invalid_argument("a video needs an even width and height (yuv420p), got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  std::remove(temporary_.c_str());  // ffmpeg opens it itself: never through a planted link
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw std::runtime_error("video: pipe() failed");
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::vector<std::string> args = {
      "ffmpeg",     "-nostdin",  "-loglevel",  "error", "-y",    "-f",
      "rawvideo",   "-pix_fmt",  "rgb24",      "-s",    size,    "-framerate",
      FpsText(fps), "-i",        "pipe:0",     "-vf",   "vflip", "-c:v",
      "libx264",    "-preset",   "veryfast",   "-crf",  "18",    "-pix_fmt",
      "yuv420p",    "-movflags", "+faststart", "-f",    "mp4",   temporary_};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  const int rc = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[0]);
  if (rc != 0) {
    close(pipe_fds[1]);
    pid_ = -1;
    throw std::runtime_error(std::string("video: cannot start ffmpeg: ") + std::strerror(rc));
  }
  fd_ = pipe_fds[1];
  fcntl(fd_, F_SETFD, FD_CLOEXEC);
}

VideoPipe::~VideoPipe() { Abort(); }

void VideoPipe::Write(const unsigned char* rgb) {
  // SIGPIPE (ffmpeg gone) would end the program: ignored, so that write() reports EPIPE.
  static const bool ignored = [] {
    signal(SIGPIPE, SIG_IGN);
    return true;
  }();
  (void)ignored;
  std::size_t done = 0;
  while (done < frame_bytes_) {
    const ssize_t n = write(fd_, rgb + done, frame_bytes_ - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      Abort();
      throw std::runtime_error("video: ffmpeg stopped reading frames (" +
                               std::string(std::strerror(errno)) + "); no " + path_ + " written");
    }
    done += static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoPipe::Finish() {
  close(fd_);
  fd_ = -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::remove(temporary_.c_str());
    throw std::runtime_error("video: ffmpeg failed (exit status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                             "); no " + path_ + " written");
  }
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    std::remove(temporary_.c_str());
    throw std::runtime_error("video: cannot rename the finished video to '" + path_ + "'");
  }
}

void VideoPipe::Abort() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    int status;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    std::remove(temporary_.c_str());
  }
}

}  // namespace taskff
