#include "src/experiments/run_result.h"

#include <cmath>
#include <numeric>

namespace taskff {

double RankedR(double r) { return std::isfinite(r) && r > 0 ? r : kDivergedR; }

std::string RCell(double r, int digits, std::string (*format)(double, int)) {
  if (r == kDivergedR) return "diverged";
  return format(r, digits);  // NaN: "—"
}

std::string RField(double r) {
  if (r == kDivergedR) return "diverged";
  return std::isnan(r) ? "" : FormatDouble(r);
}

Json RJson(double r) {
  if (r == kDivergedR) return "diverged";
  return std::isnan(r) ? Json() : Json(r);
}

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

}  // namespace taskff
