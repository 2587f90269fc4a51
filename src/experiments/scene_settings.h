// Settings on a scene's JSON: "key.path=value" assignments (the program's --set, Python's
// set=) and the rule that a run shortened by one keeps the task indices it can reach.
#pragma once

#include <string>
#include <vector>

#include "src/io/json_util.h"

namespace taskff {

/// Applies "a.b.c=value" (value as JSON, else as a string) to a scene's JSON.
/// Throws std::invalid_argument naming the assignment if malformed.
void ApplySetting(Json* scene, const std::string& assignment);

/// A run shortened by a setting keeps what it can reach: when `settings` set tasks.count
/// below the file's own, every task index the file names beyond the new count (heldout.at,
/// compare.table_at, events' at) is dropped, unless a setting names that field itself.
/// Entries beyond the file's own count stay, so the file's own mistakes are refused as
/// before. `file_count` is the file's tasks.count as written (TaskCountOf, taken before
/// the settings; null if absent). Returns one notice per trimmed field ("heldout.at 300,
/// 400 dropped: …").
std::vector<std::string> ShortenToTaskCount(Json* scene, const Json& file_count,
                                            const std::vector<std::string>& settings);
/// A scene's tasks.count as written, or null.
Json TaskCountOf(const Json& scene);

}  // namespace taskff
