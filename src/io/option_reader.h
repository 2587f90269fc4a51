// Options read once: every key named, typed, range-checked and defaulted where it is read,
// every key not read refused by name (with the closest known one).
#pragma once

#include <set>
#include <string>
#include <vector>

#include "src/io/json_numbers.h"
#include "src/io/json_parse.h"

namespace taskff {

/// Reads options from a JSON object: each Get names its key, checks the type and a
/// condition, and fills the default when the key is absent; Finish() rejects keys
/// that no Get asked for. Errors are std::invalid_argument of the form
/// "<context>: <kind> '<prefix><key>' = <value>: <why>".
class OptionReader {
 public:
  static constexpr int kMaxInt = 2147483647;

  /// kind: the word for a key in messages ("option", or "field" for scenes); prefix:
  /// prepended to keys in messages ("tasks." gives 'tasks.count').
  OptionReader(const Json& options, std::string context, std::string kind = "option",
               std::string prefix = "");

  double Number(const std::string& key, double fallback, const char* condition = nullptr,
                bool (*ok)(double) = nullptr);
  /// An integer in [min_value, max_value]. Anything else is refused with the value as
  /// written: a non-integer, one below or above the range, and one that does not fit an
  /// int (4294967297 is not read as 1).
  int Integer(const std::string& key, int fallback, int min_value, int max_value = kMaxInt);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  /// Every entry as Integer reads one.
  std::vector<int> IntVector(const std::string& key, const std::vector<int>& fallback,
                             int min_value, bool allow_empty = false, int max_value = kMaxInt);
  std::vector<double> NumberVector(const std::string& key, const std::vector<double>& fallback);
  /// A number (the same for all n entries) or an array of n numbers, recorded as written;
  /// absent, the fallback (n entries, or 1 for all), recorded as given. shape names the
  /// array form in messages ("[joint1, joint2]"); every entry must pass ok.
  std::vector<double> NumberOrVector(const std::string& key, const std::vector<double>& fallback,
                                     std::size_t n, const std::string& shape,
                                     const char* condition = nullptr, bool (*ok)(double) = nullptr);
  /// A number or an array of 1 to max_entries numbers, recorded as written; absent, the
  /// fallback (not recorded when it is empty: "the default of another source"). Every
  /// entry must be finite and pass ok.
  std::vector<double> NumberOrList(const std::string& key, const std::vector<double>& fallback,
                                   std::size_t max_entries, const char* condition = nullptr,
                                   bool (*ok)(double) = nullptr);
  const Json* Object(const std::string& key);
  /// Any value (or null if absent), for the caller to check; marks the key as read.
  const Json* Raw(const std::string& key);
  /// Throws if a key was not read. Returns the options with defaults filled in.
  Json Finish();

  [[noreturn]] void Fail(const std::string& key, const Json& value, const std::string& why) const;
  /// A failure of the options as a whole (a combination of values), named by the prefix.
  [[noreturn]] void FailAll(const std::string& why) const;

 private:
  const Json* Find(const std::string& key);
  Json options_;
  std::string context_;
  std::string kind_;
  std::string prefix_;
  std::set<std::string> read_;
  Json resolved_ = Json::object();
};

}  // namespace taskff
