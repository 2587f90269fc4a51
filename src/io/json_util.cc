#include "src/io/json_util.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "src/io/text.h"

namespace taskff {

std::string Fnv1a64Hex(const std::string& text) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

namespace {

// The byte-order marks of the encodings JSON may not be read in.
bool StartsWithWideBom(const std::string& text) {
  static const std::string kBoms[] = {std::string("\x00\x00\xFE\xFF", 4),
                                      std::string("\xFF\xFE\x00\x00", 4), "\xFE\xFF", "\xFF\xFE"};
  for (const std::string& bom : kBoms)
    if (text.compare(0, bom.size(), bom) == 0) return true;
  return false;
}

// The structure seen so far while parsing: per open container, its keys (objects) and the
// key the parser is in, so that a duplicate is named by its path.
class StructureGuard {
 public:
  StructureGuard(const std::string& what, int max_depth) : what_(what), max_depth_(max_depth) {}

  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        if (static_cast<int>(open_.size()) >= max_depth_) {
          throw JsonStructureError(what_ + " nests arrays and objects deeper than " +
                                   std::to_string(max_depth_) + " (at " + Path() + ")");
        }
        open_.push_back({event == Json::parse_event_t::object_start, {}, ""});
        break;
      case Json::parse_event_t::key: {
        Open& o = open_.back();
        o.current = parsed.get<std::string>();
        if (!o.keys.insert(o.current).second)
          throw JsonStructureError(what_ + ": field '" + Path() + "' is given twice");
        break;
      }
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        open_.pop_back();
        break;
      case Json::parse_event_t::value:
        break;
    }
    return true;
  }

 private:
  struct Open {
    bool object;
    std::set<std::string> keys;
    std::string current;
  };
  std::string Path() const {
    std::string path;
    for (const Open& o : open_) {
      if (!o.object)
        path += "[]";
      else if (!o.current.empty())
        path += (path.empty() ? "" : ".") + o.current;
    }
    return path.empty() ? "the top" : path;
  }

  const std::string& what_;
  const int max_depth_;
  std::vector<Open> open_;
};

}  // namespace

Json ParseJson(const std::string& text, const std::string& what, const JsonLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw JsonStructureError(what + " has " + std::to_string(text.size()) +
                             " bytes, more than the limit of " + std::to_string(limits.max_bytes));
  }
  if (StartsWithWideBom(text)) {
    throw JsonStructureError(what +
                             " is UTF-16 or UTF-32 (it starts with a byte-order mark); JSON "
                             "is read as UTF-8");
  }
  StructureGuard guard(what, limits.max_depth);
  try {
    return Json::parse(text, std::ref(guard), /*allow_exceptions=*/true, limits.comments);
  } catch (const Json::exception& e) {  // syntax, invalid UTF-8, numbers beyond double range
    throw std::invalid_argument(what + " is not valid JSON: " + e.what());
  }
}

long long IntegerIn(const Json& j, const std::string& what, long long lo, long long hi) {
  bool ok = false;
  long long v = 0;
  if (j.is_number_unsigned()) {
    const auto u = j.get<unsigned long long>();
    ok = u <= static_cast<unsigned long long>(std::numeric_limits<long long>::max());
    v = ok ? static_cast<long long>(u) : 0;
  } else if (j.is_number_integer()) {
    ok = true;
    v = j.get<long long>();
  }
  if (!ok || v < lo || v > hi) {
    throw std::invalid_argument(what + " = " + j.dump() + ": expected an integer in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

std::string SealJson(const std::string& format, int version, const Json& payload) {
  const std::string text = payload.dump();
  // The payload is written as the exact text that was checksummed.
  return "{\"format\":" + Json(format).dump() + ",\"version\":" + std::to_string(version) +
         ",\"checksum\":\"" + Fnv1a64Hex(text) + "\",\"payload\":" + text + "}\n";
}

Json OpenSealedJson(const std::string& text, const std::string& format, int version,
                    const std::string& what, std::string* checksum) {
  Json j;
  try {
    j = ParseJson(text, what);
  } catch (const JsonStructureError&) {  // size, depth, keys, encoding: named as they are
    throw;
  } catch (const std::invalid_argument&) {  // parse errors, numbers out of range (1e777)
    throw std::invalid_argument(what + " is truncated or corrupt (not valid JSON)");
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != format) {
    throw std::invalid_argument(what + " is not a " + format + " file");
  }
  if (!j.contains("version") || j["version"] != version) {
    throw std::invalid_argument(what + " has format version " + j.value("version", Json()).dump() +
                                "; this taskff reads version " + std::to_string(version));
  }
  if (!j.contains("payload") || !j.contains("checksum") || !j["checksum"].is_string()) {
    throw std::invalid_argument(what + " is truncated or corrupt (no payload or checksum)");
  }
  // The payload's text in the file, exactly as written.
  const std::size_t start = text.find("\"payload\":");
  const std::size_t end = text.find_last_of('}');
  const std::string payload =
      start == std::string::npos || end == std::string::npos || end <= start + 10
          ? std::string()
          : text.substr(start + 10, end - start - 10);
  if (Fnv1a64Hex(payload) != j["checksum"].get<std::string>()) {
    throw std::invalid_argument(what + " is corrupt: its checksum does not match its contents");
  }
  if (checksum != nullptr) *checksum = j["checksum"].get<std::string>();
  return j["payload"];
}

bool Positive(double x) { return x > 0 && std::isfinite(x); }
bool NonNegative(double x) { return x >= 0 && std::isfinite(x); }

Json MatrixToJson(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& what) {
  Json data = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(r, c))) {
        std::ostringstream os;
        os << what << "(" << r << ", " << c << ") = " << m(r, c) << " is not finite";
        throw std::invalid_argument(os.str());
      }
      data.push_back(m(r, c));
    }
  }
  return Json{{"rows", m.rows()}, {"cols", m.cols()}, {"data", std::move(data)}};
}

Eigen::MatrixXd MatrixFromJson(const Json& j, const std::string& what, Eigen::Index rows,
                               Eigen::Index cols) {
  auto fail = [&](const std::string& why) { throw std::invalid_argument(what + ": " + why); };
  if (!j.is_object() || !j.contains("rows") || !j.contains("cols") || !j.contains("data") ||
      !j["rows"].is_number_integer() || !j["cols"].is_number_integer() || !j["data"].is_array()) {
    fail("expected {\"rows\", \"cols\", \"data\"}");
  }
  const auto n = static_cast<long long>(j["data"].size());  // bounds rows and cols: no overflow
  const Eigen::Index r = IntegerIn(j["rows"], what + ": rows", 0, n == 0 ? 1000000 : n);
  const Eigen::Index c = IntegerIn(j["cols"], what + ": cols", 0, n == 0 ? 1000000 : n);
  if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols)) {
    std::ostringstream os;
    os << "expected shape " << rows << " × " << cols << ", got " << r << " × " << c;
    fail(os.str());
  }
  if (r < 0 || c < 0 || static_cast<Eigen::Index>(j["data"].size()) != r * c) {
    fail("data has " + std::to_string(j["data"].size()) + " values, expected rows × cols");
  }
  Eigen::MatrixXd m(r, c);
  Eigen::Index k = 0;
  for (const Json& v : j["data"]) {
    if (!v.is_number()) fail("data[" + std::to_string(k) + "] is not a number");
    m(k / c, k % c) = v.get<double>();
    ++k;
  }
  return m;
}

OptionReader::OptionReader(const Json& options, std::string context, std::string kind,
                           std::string prefix)
    : options_(options.is_null() ? Json::object() : options),
      context_(std::move(context)),
      kind_(std::move(kind)),
      prefix_(std::move(prefix)) {
  if (!options_.is_object()) {
    const std::string where =
        prefix_.empty() ? kind_ + "s" : kind_ + " '" + prefix_.substr(0, prefix_.size() - 1) + "'";
    throw std::invalid_argument(context_ + ": " + where + " must be an object, got " +
                                options_.dump());
  }
}

void OptionReader::Fail(const std::string& key, const Json& value, const std::string& why) const {
  throw std::invalid_argument(context_ + ": " + kind_ + " '" + prefix_ + key +
                              "' = " + value.dump() + ": " + why);
}

void OptionReader::FailAll(const std::string& why) const {
  const std::string name =
      !prefix_.empty() && prefix_.back() == '.' ? prefix_.substr(0, prefix_.size() - 1) : prefix_;
  throw std::invalid_argument(context_ + ": " + kind_ + " '" + name + "': " + why);
}

const Json* OptionReader::Find(const std::string& key) {
  read_.insert(key);
  auto it = options_.find(key);
  return it == options_.end() ? nullptr : &*it;
}

double OptionReader::Number(const std::string& key, double fallback, const char* condition,
                            bool (*ok)(double)) {
  const Json* v = Find(key);
  double x = fallback;
  if (v != nullptr) {
    if (!v->is_number()) Fail(key, *v, "must be a number");
    x = v->get<double>();
  }
  if (ok != nullptr && !ok(x)) Fail(key, x, std::string("must be ") + condition);
  resolved_[key] = x;
  return x;
}

bool IntegerInRange(const Json& j, long long lo, long long hi, long long* out) {
  if (j.is_number_unsigned()) {
    const unsigned long long u = j.get<unsigned long long>();
    if (hi < 0 || u > static_cast<unsigned long long>(hi) ||
        (lo > 0 && u < static_cast<unsigned long long>(lo)))
      return false;
    *out = static_cast<long long>(u);
    return true;
  }
  if (!j.is_number_integer()) return false;
  const long long s = j.get<long long>();
  if (s < lo || s > hi) return false;
  *out = s;
  return true;
}

std::string IntegerRule(long long lo, long long hi, long long type_max) {
  if (hi >= type_max) return "must be an integer ≥ " + std::to_string(lo);
  return "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

int OptionReader::Integer(const std::string& key, int fallback, int min_value, int max_value) {
  const Json* v = Find(key);
  long long x = fallback;
  if (v != nullptr) {
    if (!v->is_number_integer()) Fail(key, *v, "must be an integer");
    if (!IntegerInRange(*v, min_value, max_value, &x)) {
      const bool low = v->is_number_unsigned()
                           ? min_value > 0 && v->get<unsigned long long>() <
                                                  static_cast<unsigned long long>(min_value)
                           : v->get<long long>() < min_value;
      Fail(key, *v,
           low ? "must be ≥ " + std::to_string(min_value)
               : "must be ≤ " + std::to_string(max_value));
    }
  }
  resolved_[key] = x;
  return static_cast<int>(x);
}

bool OptionReader::Bool(const std::string& key, bool fallback) {
  const Json* v = Find(key);
  bool x = fallback;
  if (v != nullptr) {
    if (!v->is_boolean()) Fail(key, *v, "must be true or false");
    x = v->get<bool>();
  }
  resolved_[key] = x;
  return x;
}

std::string OptionReader::String(const std::string& key, const std::string& fallback) {
  const Json* v = Find(key);
  std::string x = fallback;
  if (v != nullptr) {
    if (!v->is_string()) Fail(key, *v, "must be a string");
    x = v->get<std::string>();
  }
  resolved_[key] = x;
  return x;
}

std::vector<int> OptionReader::IntVector(const std::string& key, const std::vector<int>& fallback,
                                         int min_value, bool allow_empty, int max_value) {
  const Json* v = Find(key);
  std::vector<int> x = fallback;
  if (v != nullptr) {
    if (!v->is_array() || (v->empty() && !allow_empty)) {
      Fail(key, *v,
           allow_empty ? "must be an array of integers" : "must be a non-empty array of integers");
    }
    x.clear();
    for (const Json& e : *v) {
      long long entry = 0;
      if (!IntegerInRange(e, min_value, max_value, &entry)) {
        Fail(key, *v, "every entry " + IntegerRule(min_value, max_value, kMaxInt));
      }
      x.push_back(static_cast<int>(entry));
    }
  }
  resolved_[key] = x;
  return x;
}

std::vector<double> OptionReader::NumberVector(const std::string& key,
                                               const std::vector<double>& fallback) {
  const Json* v = Find(key);
  std::vector<double> x = fallback;
  if (v != nullptr) {
    if (!v->is_array()) Fail(key, *v, "must be an array of numbers");
    x.clear();
    for (const Json& e : *v) {
      if (!e.is_number() || !std::isfinite(e.get<double>())) {
        Fail(key, *v, "every entry must be a finite number");
      }
      x.push_back(e.get<double>());
    }
  }
  resolved_[key] = x;
  return x;
}

std::vector<double> OptionReader::NumberOrVector(const std::string& key,
                                                 const std::vector<double>& fallback, std::size_t n,
                                                 const std::string& shape, const char* condition,
                                                 bool (*ok)(double)) {
  const Json* v = Find(key);
  std::vector<double> x = fallback;
  Json written = fallback.size() == 1 ? Json(fallback[0]) : Json(fallback);
  if (v != nullptr) {
    if (v->is_number()) {
      x = {v->get<double>()};
    } else {
      x = NumberVector(key, {});
      if (x.size() != n) Fail(key, *v, "must be a number or " + shape);
    }
    written = x.size() == 1 ? Json(x[0]) : Json(x);
  }
  const bool one = x.size() == 1;
  if (one) x.assign(n, x[0]);
  for (double e : x) {
    if (!std::isfinite(e) || (ok != nullptr && !ok(e))) {
      Fail(key, written,
           std::string(one ? "must be " : "every entry must be ") +
               (condition ? condition : "finite"));
    }
  }
  resolved_[key] = written;
  return x;
}

const Json* OptionReader::Object(const std::string& key) {
  const Json* v = Find(key);
  if (v != nullptr && !v->is_object()) Fail(key, *v, "must be an object");
  return v;
}

std::vector<double> OptionReader::NumberOrList(const std::string& key,
                                               const std::vector<double>& fallback,
                                               std::size_t max_entries, const char* condition,
                                               bool (*ok)(double)) {
  const Json* v = Find(key);
  if (v == nullptr) {
    if (!fallback.empty())
      resolved_[key] = fallback.size() == 1 ? Json(fallback[0]) : Json(fallback);
    return fallback;
  }
  const std::string shape =
      "a number or an array of 1 to " + std::to_string(max_entries) + " numbers (one per joint)";
  std::vector<double> x;
  if (v->is_number()) {
    x = {v->get<double>()};
  } else if (v->is_array() && !v->empty() && v->size() <= max_entries) {
    for (const Json& e : *v) {
      if (!e.is_number()) Fail(key, *v, "must be " + shape);
      x.push_back(e.get<double>());
    }
  } else {
    Fail(key, *v, "must be " + shape);
  }
  for (const double e : x) {
    if (!std::isfinite(e) || (ok != nullptr && !ok(e)))
      Fail(key, *v,
           std::string(x.size() == 1 ? "must be " : "every entry must be ") +
               (condition ? condition : "finite"));
  }
  resolved_[key] = *v;
  return x;
}

const Json* OptionReader::Raw(const std::string& key) {
  const Json* v = Find(key);
  if (v != nullptr) resolved_[key] = *v;
  return v;
}

Json JsonNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

Json NumbersToJson(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(JsonNumber(x));
  return a;
}

std::vector<double> NormsFromJson(const Json& j) {
  std::vector<double> v;
  for (const Json& x : j) v.push_back(x.is_number() ? x.get<double>() : INFINITY);
  return v;
}

Json OptionReader::Finish() {
  for (auto it = options_.begin(); it != options_.end(); ++it) {
    if (read_.count(it.key()) == 0) {
      const std::vector<std::string> valid(read_.begin(), read_.end());
      const std::string hint = Suggestion(it.key(), valid);
      Fail(it.key(), it.value(), "unknown " + kind_ + (hint.empty() ? "" : " (" + hint + ")"));
    }
  }
  return resolved_;
}

}  // namespace taskff
