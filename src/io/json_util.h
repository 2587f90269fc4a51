// JSON helpers: matrices with their shapes, and a reader that validates options once.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace taskff {

using Json = nlohmann::json;

/// {"rows": r, "cols": c, "data": [row-major values]}. Doubles are written with
/// round-trip precision, so a save and load is bit-identical. Non-finite entries are
/// refused (JSON has no NaN): throws std::invalid_argument naming `what`.
Json MatrixToJson(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& what);
/// Throws std::invalid_argument naming `what` if malformed or of another shape
/// (rows/cols < 0 mean "any").
Eigen::MatrixXd MatrixFromJson(const Json& j, const std::string& what, Eigen::Index rows = -1,
                               Eigen::Index cols = -1);

/// What a JSON text the program reads may be (docs/reliability.md: the limits): its size in
/// bytes and the nesting of its arrays and objects. The program's own files nest 6 deep.
struct JsonLimits {
  std::size_t max_bytes = std::size_t{2} << 30;  // state and checkpoint files: 2 GiB
  int max_depth = 64;
  bool comments = false;  // `//` and `/* */` comments (scene files)
};
/// A scene file's limits: 64 MiB (a million listed tasks) and comments.
inline constexpr JsonLimits kSceneJsonLimits{std::size_t{64} << 20, 64, true};

/// A JSON text refused for its structure (size, depth, a duplicate key, its encoding),
/// not its syntax.
struct JsonStructureError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Parses a JSON text within `limits`, refusing with std::invalid_argument naming `what`:
/// a text larger than max_bytes, nesting deeper than max_depth (before it is built: deep
/// JSON would exhaust the stack later), a key given twice in one object (named by its
/// path), a UTF-16 or UTF-32 text (by its byte-order mark; a UTF-8 one is skipped),
/// invalid UTF-8, numbers beyond the range of a double, and any other syntax error. The
/// structural refusals are JsonStructureError.
Json ParseJson(const std::string& text, const std::string& what, const JsonLimits& limits = {});

/// j as an integer in [lo, hi]; anything else (a double, a string, out of range) is
/// std::invalid_argument naming `what`, never a cast that wraps or is undefined.
long long IntegerIn(const Json& j, const std::string& what, long long lo, long long hi);
template <class T>
T IntegerAs(const Json& j, const std::string& what) {
  return static_cast<T>(IntegerIn(j, what, std::numeric_limits<T>::min(),
                                  static_cast<long long>(std::numeric_limits<T>::max())));
}

/// A state file's envelope: {"format", "version", "checksum", "payload"}, the checksum
/// being FNV-1a 64 of the payload's compact text. Open() refuses another format, another
/// version, a truncated file and a checksum mismatch, each with a message naming `what`.
/// FNV-1a 64 of a text, as 16 hex digits (checksums, cache keys).
std::string Fnv1a64Hex(const std::string& text);

std::string SealJson(const std::string& format, int version, const Json& payload);
/// The payload of a sealed text; *checksum (if given) receives its checksum.
Json OpenSealedJson(const std::string& text, const std::string& format, int version,
                    const std::string& what, std::string* checksum = nullptr);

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

/// A finite number as a JSON number; NaN and ±∞ as the strings "nan", "inf", "-inf".
Json JsonNumber(double x);
/// Numbers as a JSON array, each as JsonNumber writes it.
Json NumbersToJson(const std::vector<double>& v);
/// The inverse of NumbersToJson for norms: "inf" and "nan" read back as ∞ (a diverged task).
std::vector<double> NormsFromJson(const Json& j);

bool Positive(double x);
bool NonNegative(double x);

/// *out = j if j is a JSON integer in [lo, hi] (compared exactly, signed or unsigned);
/// false otherwise, *out untouched. The one place a user's integer is narrowed.
bool IntegerInRange(const Json& j, long long lo, long long hi, long long* out);
/// "must be an integer in [lo, hi]", or "… ≥ lo" when hi is the type's limit: the rule
/// IntegerInRange checks, for messages.
std::string IntegerRule(long long lo, long long hi, long long type_max);

}  // namespace taskff
