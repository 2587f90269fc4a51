#include "src/io/json_numbers.h"

#include <cmath>
#include <stdexcept>

namespace taskff {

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

}  // namespace taskff
