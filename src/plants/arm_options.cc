#include "src/plants/arm_options.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace taskff {

namespace {

std::string& DefaultModel() {
  static std::string path = TASKFF_DEFAULT_MODEL;
  return path;
}

}  // namespace

std::string DefaultArmModelPath() {
  if (const char* env = std::getenv("TASKFF_MODEL")) return env;
  return DefaultModel();
}

void SetDefaultArmModelPath(const std::string& path) { DefaultModel() = path; }

std::vector<double> Expanded(const JointValues& values, int n, const char* option) {
  if (values.size() == 1) return std::vector<double>(static_cast<std::size_t>(n), values[0]);
  if (static_cast<int>(values.size()) == n) return values;
  std::ostringstream os;
  os << "option '" << option << "' = [";
  for (std::size_t i = 0; i < values.size(); ++i) os << (i ? ", " : "") << values[i];
  os << "]: needs one value for every joint or one per joint (the model's arm has " << n
     << " links)";
  throw std::invalid_argument(os.str());
}

double ArmOptions::delay() const {
  const std::vector<double>& v = physical[ArmValue::kDelay];
  return v.empty() ? RowOf(ArmValue::kDelay).fallback : v[0];
}

double ArmOptions::friction_velocity() const {
  const std::vector<double>& v = physical[ArmValue::kFrictionVelocity];
  return v.empty() ? RowOf(ArmValue::kFrictionVelocity).fallback : v[0];
}

namespace {

// The check of one entry of a row's range, as the reader takes it.
bool (*Predicate(ArmRange range))(double) {
  switch (range) {
    case ArmRange::kPositive:
    case ArmRange::kLimit:
      return Positive;
    case ArmRange::kNonNegative:
      return NonNegative;
    case ArmRange::kDelay:
      return [](double x) { return InRange(ArmRange::kDelay, x); };
  }
  return Positive;
}

}  // namespace

void ReadArmValues(OptionReader* r, ArmValues* values) {
  for (const ArmValueRow& row : kArmValueTable) {
    if (!row.settable) continue;
    std::vector<double>& v = (*values)[row.id];
    const char* rule = RangeRule(row.range);
    if (row.per_joint) {  // absent: not recorded (the file's, or the row's fallback)
      v = r->NumberOrList(row.name, v, kMaxArmLinks, rule, Predicate(row.range));
    } else if (row.element == ArmElement::kPlant) {  // the plant's own: recorded with its value
      const bool given = r->Raw(row.name) != nullptr;
      const double x =
          r->Number(row.name, v.empty() ? row.fallback : v[0], rule, Predicate(row.range));
      if (given) v = {x};
    } else if (r->Raw(row.name) != nullptr) {  // the file's unless given
      v = {r->Number(row.name, 0.0, rule, Predicate(row.range))};
    }
  }
}

ArmOptions ReadArmOptions(OptionReader* r) {
  ArmOptions a;
  constexpr std::size_t n = kMaxArmLinks;
  a.model_path = r->String("model_path", a.model_path);
  ReadArmValues(r, &a.physical);
  a.kp = r->NumberOrList("kp", a.kp, n, "≥ 0", NonNegative);
  a.kd = r->NumberOrList("kd", a.kd, n, "≥ 0", NonNegative);
  a.nominal = r->Bool("nominal", a.nominal);
  a.payload_is_task_parameter = r->Bool("payload_is_task_parameter", a.payload_is_task_parameter);
  a.payload_max = r->Number("payload_max", a.payload_max, "positive", Positive);
  // The windows and grids: recorded only when given (a scene that leaves them has the
  // papers' and the identity it had before they were settable).
  if (r->Raw("motion_time") != nullptr)
    a.motion_time = r->Number("motion_time", a.motion_time, "in [0.1, 10] s",
                              [](double x) { return x >= 0.1 && x <= 10; });
  if (r->Raw("observe_time") != nullptr)
    a.observe_time = r->Number("observe_time", a.observe_time, "in [0.01, 10] s",
                               [](double x) { return x >= 0.01 && x <= 10; });
  if (r->Raw("samples") != nullptr)
    a.samples = r->Integer("samples", a.samples, 1, ArmOptions::kMaxSamples);
  if (r->Raw("spline_intervals") != nullptr)
    a.spline_intervals =
        r->Integer("spline_intervals", a.spline_intervals, 2, ArmOptions::kMaxSplineIntervals);
  a.spline_degree = r->Integer("spline_degree", a.spline_degree, 0);
  a.max_timestep = r->Number("max_timestep", a.max_timestep, "positive", Positive);
  a.integrator = r->String("integrator", a.integrator);
  std::string why;
  if (!a.IsValid(&why)) r->FailAll(why);
  return a;
}

bool ArmOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  for (const ArmValueRow& row : kArmValueTable) {
    if (os.tellp() > 0) break;
    if (!physical[row.id].empty() && !row.settable)
      os << row.name << " is the model file's (not an option)";
    else
      os << CheckOptionValues(row, physical[row.id]);
  }
  if (os.tellp() == 0) os << CheckNumerics();
  if (why != nullptr) *why = os.str();
  return os.str().empty();
}

std::string ArmOptions::CheckNumerics() const {
  std::ostringstream os;
  const double max_step = std::min(KnotSpacing(), SampleSpacing());
  const auto gains = [](const JointValues& v) {
    return !v.empty() && std::all_of(v.begin(), v.end(), NonNegative);
  };
  const auto list = [](const JointValues& v) {
    std::ostringstream s;
    s << "[";
    for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
    return s.str() + "]";
  };
  if (!gains(kp))
    os << "kp must be ≥ 0, got " << list(kp);
  else if (!gains(kd))
    os << "kd must be ≥ 0, got " << list(kd);
  else if (!std::isfinite(payload_max) || !(payload_max > 0))
    os << "payload_max must be positive, got " << payload_max;
  else if (!(motion_time >= 0.1 && motion_time <= 10))
    os << "motion_time must be in [0.1, 10] s, got " << motion_time;
  else if (!(observe_time >= 0.01 && observe_time <= 10))
    os << "observe_time must be in [0.01, 10] s, got " << observe_time;
  else if (samples < 1 || samples > kMaxSamples)
    os << "samples must be in [1, " << kMaxSamples << "], got " << samples;
  else if (spline_degree < 0 || spline_degree > 3)
    os << "spline_degree must be 0, 1, 2 or 3, got " << spline_degree;
  else if (spline_intervals < 2 || spline_intervals > kMaxSplineIntervals)
    os << "spline_intervals must be in [2, " << kMaxSplineIntervals << "], got "
       << spline_intervals;
  else if (!std::isfinite(max_timestep) || !(max_timestep >= kMinTimestep) ||
           max_timestep > max_step)
    os << "max_timestep must be in [" << kMinTimestep << ", " << max_step
       << "] s (from a step that keeps a task under 2 million steps to the spacing of the knots "
          "and the samples), got "
       << max_timestep;
  else if (integrator != "RK4" && integrator != "Euler" && integrator != "implicit")
    os << "integrator must be RK4, Euler or implicit, got '" << integrator << "'";
  return os.str();
}

}  // namespace taskff
