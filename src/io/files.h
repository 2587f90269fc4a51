// Files: read whole, written durably (a crash leaves the old file or the new one, never a
// half) and never through a link planted under their name, and folders locked by what
// they are, not by how their path is spelled. Part of the io layer (src/io/).
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace taskff {

/// The lock file of a folder, inside it (so that every path to the folder names one lock).
inline constexpr char kLockFileName[] = ".taskff.lock";
/// The marker that makes a folder taskff's output (output_folder.h).
inline constexpr char kMarkerFileName[] = ".taskff";

/// An exclusive lock on a folder, held while this object lives: flock(2) on DIR/.taskff.lock,
/// inside the folder, so that two paths to one folder (a symbolic link, "a/../a") lock the
/// same file, and the kernel releases it when the holder dies (a lock a killed process left
/// is free again, with nothing to clean up). The folder is created if it is missing (its
/// parents too); a path that is a file, and a link planted under the lock's name, are
/// refused, never followed. The holder's process id and command line are written in the
/// lock file, so that a refusal names it. Two locks of one process exclude each other too
/// (two threads, or a run started inside a run).
class FolderLock {
 public:
  enum class Mode {
    kWait,    // wait for the holder to finish (sweep cells: a second sweep runs each cell once)
    kRefuse,  // throw std::runtime_error naming the holder (one writer per folder)
  };
  /// Throws std::invalid_argument for a path that is not a folder or a planted link,
  /// std::runtime_error for a folder that cannot be written or is held (kRefuse).
  FolderLock(const std::string& dir, Mode mode);
  /// Removes the lock file (a waiter holding it tries again on the new one) and releases
  /// the lock; a folder this lock created and that holds nothing now is removed again.
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  /// True if this lock created the folder (it did not exist before).
  bool created() const { return created_; }

 private:
  int fd_ = -1;
  bool created_ = false;
  std::string dir_;
};

/// The whole text of a file. Throws std::runtime_error naming it if it cannot be read.
std::string ReadTextFile(const std::string& path);

/// The whole text of a file of at most max_bytes, `what` naming it in messages: throws
/// std::runtime_error "<what> cannot be opened" if it cannot be read, and
/// std::invalid_argument if it is larger (checked before it is read).
std::string ReadTextFileAtMost(const std::string& path, std::size_t max_bytes,
                               const std::string& what);

/// Creates the folder (and parents) and checks that a file can be written in it (a file
/// of this process's own, created exclusively and removed). Throws std::runtime_error
/// naming the folder.
void EnsureWritableDir(const std::string& dir);

/// Writes a whole file so that a crash leaves either the old file or the new one: a
/// temporary in the same folder (of this process and thread), created exclusively (a link
/// planted under its name is removed, never followed), flushed and fsync'ed, renamed onto
/// the name (which replaces a link there rather than writing through it), and the folder
/// fsync'ed. Throws std::runtime_error naming the file.
void WriteFileDurably(const std::string& path, const std::string& text);

/// A new file opened for writing ("wb"): created exclusively and never through a link (an
/// entry already under the name, a stale temporary or a planted link, is removed first).
/// Throws std::runtime_error naming it (or `shown`: the file a temporary is written for).
std::FILE* OpenNewFile(const std::string& path, const std::string& shown = "");
/// A file opened for appending, never through a link; created if `create`. Throws
/// std::runtime_error naming it (a link under its name: refused).
std::FILE* OpenForAppend(const std::string& path, bool create);

/// The path with every link and "." or ".." resolved, as far as it exists (the rest
/// appended as written): what two spellings of one folder have in common.
std::string ResolvedPath(const std::string& path);
/// True if `inner` is `outer` or lies inside it (by their resolved paths).
bool PathWithin(const std::string& inner, const std::string& outer);
/// A writer's output folder must not be, contain or lie inside one of its inputs (files or
/// folders): throws std::invalid_argument "<who>: output folder 'out' is … input 'x'".
void RefuseOutputOverInputs(const std::string& who, const std::string& out,
                            const std::vector<std::string>& inputs);

}  // namespace taskff
