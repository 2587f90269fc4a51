// Numbers in JSON, checked both ways: integers narrowed only when they fit, non-finite
// doubles as the strings "nan", "inf", "-inf", matrices with their shapes, and the two
// predicates of every range check (positive, ≥ 0).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "src/io/json_parse.h"

namespace taskff {

/// {"rows": r, "cols": c, "data": [row-major values]}. Doubles are written with
/// round-trip precision, so a save and load is bit-identical. Non-finite entries are
/// refused (JSON has no NaN): throws std::invalid_argument naming `what`.
Json MatrixToJson(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& what);
/// Throws std::invalid_argument naming `what` if malformed or of another shape
/// (rows/cols < 0 mean "any").
Eigen::MatrixXd MatrixFromJson(const Json& j, const std::string& what, Eigen::Index rows = -1,
                               Eigen::Index cols = -1);

/// j as an integer in [lo, hi]; anything else (a double, a string, out of range) is
/// std::invalid_argument naming `what`, never a cast that wraps or is undefined.
long long IntegerIn(const Json& j, const std::string& what, long long lo, long long hi);
template <class T>
T IntegerAs(const Json& j, const std::string& what) {
  return static_cast<T>(IntegerIn(j, what, std::numeric_limits<T>::min(),
                                  static_cast<long long>(std::numeric_limits<T>::max())));
}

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
