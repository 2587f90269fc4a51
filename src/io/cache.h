// The JSON caches of offline results (node optima, best_fit, the ceiling's optima): read
// back when their key matches, written whole. Part of the io layer (src/io/).
#pragma once

#include <functional>
#include <string>

#include "src/io/json_util.h"

namespace taskff {

/// Offline results cached in a JSON file {"key": key, …}. If the file exists, parses and
/// holds `key`, calls decode(the whole object) and returns true. A file that does not
/// parse or decode is reported on stderr (naming `what`) and counts as absent.
bool ReadJsonCache(const std::string& file, const Json& key, const std::string& what,
                   const std::function<void(const Json&)>& decode);

/// Writes payload with "key" added, durably (WriteFileDurably; the folder is created).
/// A cache that cannot be written costs a warning on stderr, never the results.
void WriteJsonCache(const std::string& file, const Json& key, Json payload,
                    const std::string& what);

}  // namespace taskff
