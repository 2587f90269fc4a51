#include "src/io/files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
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

namespace fs = std::filesystem;

// This process's command line, its arguments separated by spaces, at most 300 characters.
std::string OwnCommand() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : cmd)
    if (c == '\0' || static_cast<unsigned char>(c) < 0x20) c = ' ';
  while (!cmd.empty() && cmd.back() == ' ') cmd.pop_back();
  return cmd.substr(0, 300);
}

// A name of this machine, process and thread, for temporaries: several runs, threads and
// machines sharing a folder may write one file (the last rename wins; none is torn).
std::string TemporarySuffix() {
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  std::ostringstream s;
  s << ".tmp." << host << "." << getpid() << "." << std::this_thread::get_id();
  return s.str();
}

// The folder's path if it exists as one (or as a link to one), created if it is missing;
// *created tells which. A file, or a link to nothing, is refused.
void MakeFolder(const std::string& dir, bool* created) {
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);  // a link to a folder is the user's choice
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      throw std::invalid_argument("output folder '" + dir + "' is a file, not a folder");
    return;
  }
  if (fs::is_symlink(fs::symlink_status(dir, ec)))
    throw std::invalid_argument("output folder '" + dir + "' is a link to nothing");
  fs::create_directories(dir, ec);
  if (ec) {
    throw std::runtime_error("output folder '" + dir +
                             "' cannot be written: it cannot be created (" + ec.message() + ")");
  }
  *created = true;
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, Mode mode) : dir_(dir) {
  const std::string lock = dir + "/" + kLockFileName;
  for (int attempt = 0;; ++attempt) {
    MakeFolder(dir, &created_);
    // O_NOFOLLOW: a link planted under the lock's name is refused, its target untouched.
    fd_ = open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
    if (fd_ < 0 && errno == ELOOP) {
      throw std::invalid_argument("'" + lock +
                                  "' is a symbolic link: refused (taskff never writes through a "
                                  "link; remove it)");
    }
    if (fd_ < 0) {
      throw std::runtime_error("output folder '" + dir + "' cannot be written (its lock '" + lock +
                               "': " + std::strerror(errno) + ")");
    }
    struct stat held {};
    if (fstat(fd_, &held) != 0 || !S_ISREG(held.st_mode)) {
      close(fd_);
      fd_ = -1;
      throw std::invalid_argument("'" + lock + "' is not a regular file: refused");
    }
    if (flock(fd_, mode == Mode::kWait ? LOCK_EX : LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      std::string holder(512, '\0');
      const ssize_t got = pread(fd_, holder.data(), holder.size(), 0);
      holder.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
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
    // The lock is the file under the name now: a holder that has let go
    // (the destructor removes its lock file) leaves a waiter holding a file of no name,
    // which tries again.
    struct stat named {};
    if (lstat(lock.c_str(), &named) == 0 && named.st_dev == held.st_dev &&
        named.st_ino == held.st_ino)
      break;
    close(fd_);
    fd_ = -1;
    if (attempt >= 100) throw std::runtime_error("cannot lock '" + dir + "': it keeps changing");
  }
  const std::string me = "pid " + std::to_string(getpid()) + ": " + OwnCommand() + "\n";
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // the lock holds all the same; only the name of its holder is missing
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  unlink((dir_ + "/" + kLockFileName).c_str());  // while held: nobody else holds this name
  close(fd_);                                    // releases the flock
  if (created_) rmdir(dir_.c_str());             // only if it is empty
}

void EnsureWritableDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const std::string probe = dir + "/.taskff_write_test" + TemporarySuffix();
  const int fd = open(probe.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (ec || fd < 0) {
    throw std::runtime_error("output folder '" + dir + "' cannot be written: " +
                             (ec ? ec.message() : std::string(std::strerror(errno))));
  }
  close(fd);
  unlink(probe.c_str());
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

std::FILE* OpenNewFile(const std::string& path, const std::string& shown) {
  const int flags = O_CREAT | O_EXCL | O_WRONLY | O_TRUNC | O_NOFOLLOW | O_CLOEXEC;
  int fd = open(path.c_str(), flags, 0644);
  if (fd < 0 && errno == EEXIST) {  // a stale temporary or a planted link: the name, not its target
    unlink(path.c_str());
    fd = open(path.c_str(), flags, 0644);
  }
  std::FILE* file = fd < 0 ? nullptr : fdopen(fd, "wb");
  if (file == nullptr) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) close(fd);
    throw std::runtime_error("cannot write '" + (shown.empty() ? path : shown) + "': " + why);
  }
  return file;
}

std::FILE* OpenForAppend(const std::string& path, bool create) {
  const int fd = open(path.c_str(),
                      O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC | (create ? O_CREAT : 0), 0644);
  std::FILE* file = fd < 0 ? nullptr : fdopen(fd, "ab");
  if (file == nullptr) {
    const int error = errno;
    if (fd >= 0) close(fd);
    throw std::runtime_error(
        "cannot write '" + path + "': " +
        (error == ELOOP ? "it is a symbolic link (refused)" : std::string(std::strerror(error))));
  }
  return file;
}

void WriteFileDurably(const std::string& path, const std::string& text) {
  const std::string tmp = path + TemporarySuffix();
  auto fail = [&](const char* what) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "' (" + what + "): " + why);
  };
  std::FILE* file = OpenNewFile(tmp, path);
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const bool flushed = std::fflush(file) == 0 && fsync(fileno(file)) == 0;
  if (std::fclose(file) != 0 || !written || !flushed) fail("write");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename");
  std::string dir = fs::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    fsync(fd);  // the rename itself is durable only once the folder is
    close(fd);
  }
}

std::string ResolvedPath(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  const fs::path resolved = fs::weakly_canonical(ec ? fs::path(path) : absolute, ec);
  std::string s = (ec ? absolute.lexically_normal() : resolved).string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

bool PathWithin(const std::string& inner, const std::string& outer) {
  const std::string a = ResolvedPath(inner), b = ResolvedPath(outer);
  return a == b || (a.size() > b.size() && a.compare(0, b.size(), b) == 0 &&
                    (b == "/" || a[b.size()] == '/'));
}

void RefuseOutputOverInputs(const std::string& who, const std::string& out,
                            const std::vector<std::string>& inputs) {
  for (const std::string& in : inputs) {
    const char* how = PathWithin(out, in)
                          ? (ResolvedPath(out) == ResolvedPath(in) ? "is" : "lies inside")
                      : PathWithin(in, out) ? "contains"
                                            : nullptr;
    if (how != nullptr) {
      throw std::invalid_argument(who + ": the output folder '" + out + "' " + how +
                                  " its input '" + in +
                                  "': a writer never writes over what it reads; choose another "
                                  "--out");
    }
  }
}

}  // namespace taskff
