#include "src/numerics/change_detector.h"

#include <cmath>
#include <stdexcept>

namespace taskff {

bool CusumOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& what) {
    *why = what;
    return false;
  };
  if (!(threshold > 0) || !std::isfinite(threshold))
    return fail("detector threshold must be positive");
  if (!(drift >= 0) || !std::isfinite(drift)) return fail("detector drift must be ≥ 0");
  if (!(memory >= 1) || !std::isfinite(memory)) return fail("detector memory must be ≥ 1");
  if (warmup < 1) return fail("detector warmup must be ≥ 1");
  return true;
}

CusumDetector::CusumDetector(const CusumOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument(why);
}

bool CusumDetector::Step(double x) {
  if (!(x > 0) || !std::isfinite(x)) return false;
  const double lx = std::log(x);
  if (steps_ == 0) level_ = lx;
  const double alpha = steps_ < options_.memory ? 1.0 / (steps_ + 1) : 1.0 / options_.memory;
  const double r = lx - level_;
  level_ += alpha * (lx - level_);  // a plain mean until `memory` steps, then exponential
  ++steps_;
  if (steps_ <= options_.warmup) return false;
  s_ = std::max(0.0, s_ + r - options_.drift);
  if (s_ <= options_.threshold) return false;
  s_ = 0;
  steps_ = 0;  // the level restarts from the next step
  return true;
}

Json CusumDetector::State() const { return Json{{"S", s_}, {"level", level_}, {"steps", steps_}}; }

void CusumDetector::SetState(const Json& state, const std::string& what) {
  try {
    s_ = state.at("S").get<double>();
    level_ = state.at("level").get<double>();
    steps_ = IntegerAs<long>(state.at("steps"), "steps");
  } catch (const Json::exception& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
  if (!(s_ >= 0) || !std::isfinite(level_) || steps_ < 0)
    throw std::invalid_argument(what + ": out of range");
}

}  // namespace taskff
