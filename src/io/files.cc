#include "src/io/files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace taskff {

namespace {

// This process's command line, its arguments separated by spaces, at most 300 characters.
std::string OwnCommand() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : cmd)
    if (c == '\0' || static_cast<unsigned char>(c) < 0x20) c = ' ';
  while (!cmd.empty() && cmd.back() == ' ') cmd.pop_back();
  return cmd.substr(0, 300);
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, Mode mode) {
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::absolute(dir, ec).lexically_normal();
  std::string lock = (ec ? std::filesystem::path(dir) : folder).string();
  while (lock.size() > 1 && lock.back() == '/') lock.pop_back();
  lock += ".lock";
  const std::filesystem::path parent = std::filesystem::path(lock).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  fd_ = open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd_ < 0) {  // the folder's parent cannot be written: neither can the folder
    throw std::runtime_error("output folder '" + dir + "' cannot be written (its lock '" + lock +
                             "': " + std::strerror(errno) + ")");
  }
  if (flock(fd_, mode == Mode::kWait ? LOCK_EX : LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    std::ifstream in(lock);
    std::string holder((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      const bool mine = holder.rfind("pid " + std::to_string(getpid()) + ":", 0) == 0;
      throw std::runtime_error("folder '" + dir + "' is being written by " +
                               (mine ? "this process, by another writer" : "another process") +
                               " (" + (holder.empty() ? "unknown" : holder) +
                               "): one writer per folder; wait for it or use another folder");
    }
    throw std::runtime_error("cannot lock '" + dir + "': " + std::strerror(error));
  }
  const std::string me = "pid " + std::to_string(getpid()) + ": " + OwnCommand() + "\n";
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // the lock holds all the same; only the name of its holder is missing
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) close(fd_);  // releases the flock
}

void EnsureWritableDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string probe = dir + "/.taskff_write_test";
  std::ofstream out(probe);
  if (ec || !out) {
    throw std::runtime_error("output folder '" + dir + "' cannot be written" +
                             (ec ? ": " + ec.message() : std::string()));
  }
  out.close();
  std::remove(probe.c_str());
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string ReadTextFileAtMost(const std::string& path, std::size_t max_bytes,
                               const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(what + " cannot be opened");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size > static_cast<std::streamoff>(max_bytes)) {
    throw std::invalid_argument(what + " has " + std::to_string(size) +
                                " bytes, more than the limit of " + std::to_string(max_bytes));
  }
  in.seekg(0);
  std::string text(size > 0 ? static_cast<std::size_t>(size) : 0, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!in && !text.empty()) throw std::runtime_error(what + " cannot be read");
  return text;
}

void WriteFileDurably(const std::string& path, const std::string& text) {
  // A temporary of this machine, process and thread: several runs, threads and machines
  // sharing a folder may write one file (the last rename wins; no file is ever torn).
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  std::ostringstream tmp_name;
  tmp_name << path << ".tmp." << host << "." << getpid() << "." << std::this_thread::get_id();
  const std::string tmp = tmp_name.str();
  auto fail = [&](const char* what) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "' (" + what + "): " + why);
  };
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (file == nullptr) fail("open");
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const bool flushed = std::fflush(file) == 0 && fsync(fileno(file)) == 0;
  if (std::fclose(file) != 0 || !written || !flushed) fail("write");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename");
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    fsync(fd);  // the rename itself is durable only once the folder is
    close(fd);
  }
}

}  // namespace taskff
