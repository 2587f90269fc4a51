#include "src/io/cache.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "src/io/files.h"
#include "src/io/output_folder.h"

namespace taskff {

namespace {

// Cache entries are small (node optima with their Jacobians: a few MB).
constexpr std::size_t kMaxEntryBytes = std::size_t{1} << 30;

bool IsHex16(const std::string& s, std::size_t at) {
  if (s.size() < at + 16) return false;
  for (std::size_t i = at; i < at + 16; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
  return true;
}

}  // namespace

bool IsCacheEntryName(const std::string& name) {
  // PREFIX_<16 hex>.json, PREFIX of lower-case letters and '_', and its temporaries.
  const std::size_t json = name.find(".json");
  if (json == std::string::npos || json < 18 || name[json - 17] != '_' || !IsHex16(name, json - 16))
    return false;
  for (std::size_t i = 0; i + 17 < json; ++i)
    if (!std::islower(static_cast<unsigned char>(name[i])) && name[i] != '_') return false;
  return json + 5 == name.size() || name.compare(json + 5, 5, ".tmp.") == 0;
}

OfflineCache::OfflineCache(std::string dir) : dir_(std::move(dir)) {}

std::string OfflineCache::File(const std::string& prefix, const Json& key) const {
  if (!enabled()) return "";
  return dir_ + "/" + prefix + "_" + Fnv1a64Hex(key.dump()) + ".json";
}

bool OfflineCache::Read(const std::string& prefix, const Json& key, const std::string& what,
                        const std::function<void(const Json&)>& decode) const {
  const std::string file = File(prefix, key);
  if (file.empty() || !std::filesystem::exists(file)) return false;
  std::string checksum;
  try {
    const std::string entry = "the " + what + " cache entry '" + file + "'";
    const Json j = OpenSealedJson(ReadTextFileAtMost(file, kMaxEntryBytes, entry), kCacheFormat,
                                  kCacheVersion, entry, &checksum);
    if (!j.is_object() || !j.contains("key") || j["key"] != key || !j.contains("payload"))
      throw std::invalid_argument(entry + " was made for another key");
    decode(j["payload"]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "taskff: %s: recomputing\n", e.what());
    return false;
  }
  Record(file, checksum, what);
  return true;
}

void OfflineCache::Write(const std::string& prefix, const Json& key, const Json& payload,
                         const std::string& what) const {
  const std::string file = File(prefix, key);
  if (file.empty()) return;
  const Json entry{{"key", key}, {"payload", payload}};
  Record(file, Fnv1a64Hex(entry.dump()), what);  // the checksum SealJson writes
  try {
    ClaimCacheFolder(dir_, &IsCacheEntryName);
    WriteFileDurably(file, SealJson(kCacheFormat, kCacheVersion, entry));
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "warning: cannot write the %s cache (%s); the results are kept in memory\n",
                 what.c_str(), e.what());
  }
}

void OfflineCache::Record(const std::string& file, const std::string& checksum,
                          const std::string& what) const {
  const std::string name = std::filesystem::path(file).filename().string();
  std::lock_guard<std::mutex> lock(log_->mutex);
  const auto expected = log_->expected.find(name);
  if (expected != log_->expected.end() && expected->second != checksum) {
    throw std::invalid_argument("the " + what + " cache entry '" + file +
                                "' is not the one this run used before it was interrupted "
                                "(checksum " +
                                checksum + ", was " + expected->second +
                                "): the resumed run would not be the run it continues; start it "
                                "again (another --out)");
  }
  log_->used[name] = checksum;
}

std::map<std::string, std::string> OfflineCache::Used() const {
  std::lock_guard<std::mutex> lock(log_->mutex);
  return log_->used;
}

void OfflineCache::Expect(const std::map<std::string, std::string>& entries) const {
  std::lock_guard<std::mutex> lock(log_->mutex);
  log_->expected = entries;
}

}  // namespace taskff
