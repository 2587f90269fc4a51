// Files: read whole, written durably (a crash leaves the old file or the new one, never a
// half), and folders checked writable before any work. Part of the io layer (src/io/).
#pragma once

#include <cstddef>
#include <string>

namespace taskff {

/// An exclusive lock on a folder, held while this object lives: flock(2) on DIR.lock
/// beside the folder, so the kernel releases it when the holder dies (a lock a killed
/// process left is free again, with nothing to clean up). The holder's process id and
/// command line are written in the lock file, so that a refusal names it. Two locks of one
/// process exclude each other too (two threads, or a run started inside a run).
class FolderLock {
 public:
  enum class Mode {
    kWait,    // wait for the holder to finish (sweep cells: a second sweep runs each cell once)
    kRefuse,  // throw std::runtime_error naming the holder (one writer per folder)
  };
  FolderLock(const std::string& dir, Mode mode);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// The whole text of a file. Throws std::runtime_error naming it if it cannot be read.
std::string ReadTextFile(const std::string& path);

/// The whole text of a file of at most max_bytes, `what` naming it in messages: throws
/// std::runtime_error "<what> cannot be opened" if it cannot be read, and
/// std::invalid_argument if it is larger (checked before it is read).
std::string ReadTextFileAtMost(const std::string& path, std::size_t max_bytes,
                               const std::string& what);

/// Creates the folder (and parents) and checks that a file can be written in it.
/// Throws std::runtime_error naming the folder.
void EnsureWritableDir(const std::string& dir);

/// Writes a whole file so that a crash leaves either the old file or the new one: a
/// temporary in the same folder (of this process and thread), flushed and fsync'ed,
/// renamed, and the folder fsync'ed.
/// Throws std::runtime_error naming the file.
void WriteFileDurably(const std::string& path, const std::string& text);

}  // namespace taskff
