#include "src/io/option_reader.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "src/io/text.h"

namespace taskff {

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
