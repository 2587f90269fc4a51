#include "src/io/cache.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "src/io/files.h"

namespace taskff {

bool ReadJsonCache(const std::string& file, const Json& key, const std::string& what,
                   const std::function<void(const Json&)>& decode) {
  std::ifstream in(file);
  if (!in) return false;
  try {
    Json j;
    in >> j;
    if (j.at("key") != key) return false;
    decode(j);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s cache '%s' is unreadable (%s): recomputing\n", what.c_str(),
                 file.c_str(), e.what());
    return false;
  }
  return true;
}

void WriteJsonCache(const std::string& file, const Json& key, Json payload,
                    const std::string& what) {
  try {
    EnsureWritableDir(std::filesystem::path(file).parent_path().string());
    payload["key"] = key;
    WriteFileDurably(file, payload.dump());
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "warning: cannot write the %s cache (%s); the results are kept in memory\n",
                 what.c_str(), e.what());
  }
}

}  // namespace taskff
