// The cache of offline results (node optima, best_fit's fits, the ceiling's optima), shared
// by runs: read back only when whole and made for the key asked, written whole, and a log
// of the entries a run used, which its checkpoint keeps and its resume checks. Part of
// the io layer (src/io/).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "src/io/json_util.h"

namespace taskff {

inline constexpr char kCacheFormat[] = "taskff-cache";
inline constexpr int kCacheVersion = 1;

/// A folder of offline results. Each entry is a file DIR/PREFIX_<FNV-1a 64 of its key>.json,
/// sealed (SealJson: format "taskff-cache", a checksum of its content) and holding the key
/// it was made for; the folder is marked as a cache (output_folder.h). An entry that is
/// damaged (its checksum), of another format or made for another key is recomputed with a
/// one-line notice, never used. Copies share the log of the entries used (a learner's
/// clones on the held-out workers); every method is safe to call from any thread.
class OfflineCache {
 public:
  OfflineCache() = default;  // no cache: every result is computed
  explicit OfflineCache(std::string dir);

  bool enabled() const { return !dir_.empty(); }
  const std::string& dir() const { return dir_; }
  /// The entry's file, "" without a cache.
  std::string File(const std::string& prefix, const Json& key) const;

  /// Reads the entry of `key`: if it is there, whole and made for this key, calls
  /// decode(its payload) and returns true. An entry that is not (or whose decode throws)
  /// costs a notice on stderr naming `what` and counts as absent. Throws
  /// std::invalid_argument if the entry is whole but not the one this run used before
  /// (Expect).
  bool Read(const std::string& prefix, const Json& key, const std::string& what,
            const std::function<void(const Json&)>& decode) const;
  /// Writes the entry of `key`, durably. A cache that cannot be written costs a warning,
  /// never the results. Throws like Read if the entry differs from the one used before.
  void Write(const std::string& prefix, const Json& key, const Json& payload,
             const std::string& what) const;

  /// The entries used so far (read or written): file name → checksum.
  std::map<std::string, std::string> Used() const;
  /// The entries a run used before it was interrupted: an entry of one of these names that
  /// is read or written with another checksum is refused (a resume must not go on with
  /// other offline results than it began with).
  void Expect(const std::map<std::string, std::string>& entries) const;

 private:
  struct Log {
    std::mutex mutex;
    std::map<std::string, std::string> used, expected;
  };
  void Record(const std::string& file, const std::string& checksum, const std::string& what) const;

  std::string dir_;
  std::shared_ptr<Log> log_ = std::make_shared<Log>();
};

/// Whether a file name is one a cache folder holds (an entry, or an entry's temporary).
bool IsCacheEntryName(const std::string& name);

}  // namespace taskff
