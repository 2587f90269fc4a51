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

namespace {

bool AllFinite(const Eigen::Vector2d& v) { return v.allFinite(); }

std::string Vec2(const Eigen::Vector2d& v) {
  std::ostringstream os;
  os << "[" << v[0] << ", " << v[1] << "]";
  return os.str();
}

// Reads a pair option: a number (both joints) or [joint1, joint2].
Eigen::Vector2d ReadPair(OptionReader* r, const std::string& key, const Eigen::Vector2d& fallback) {
  const std::vector<double> x =
      r->NumberOrVector(key, {fallback[0], fallback[1]}, 2, "[joint1, joint2]");
  return Eigen::Vector2d(x[0], x[1]);
}

}  // namespace

ArmOptions ReadArmOptions(OptionReader* r) {
  ArmOptions a;
  a.model_path = r->String("model_path", a.model_path);
  a.stiffness = ReadPair(r, "stiffness", a.stiffness);
  a.rotor_inertia = ReadPair(r, "rotor_inertia", a.rotor_inertia);
  a.drive_damping = ReadPair(r, "drive_damping", a.drive_damping);
  a.kp = ReadPair(r, "kp", a.kp);
  a.kd = ReadPair(r, "kd", a.kd);
  a.payload = r->Number("payload", a.payload, "≥ 0", NonNegative);
  a.payload_is_task_parameter = r->Bool("payload_is_task_parameter", a.payload_is_task_parameter);
  a.payload_max = r->Number("payload_max", a.payload_max, "positive", Positive);
  a.spline_degree = r->Integer("spline_degree", a.spline_degree, 0);
  a.max_timestep = r->Number("max_timestep", a.max_timestep, "positive", Positive);
  a.integrator = r->String("integrator", a.integrator);
  std::string why;
  if (!a.IsValid(&why)) r->FailAll(why);
  return a;
}

bool ArmOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  const double max_step = std::min(KnotSpacing(), SampleSpacing());
  if (!AllFinite(stiffness) || !(stiffness.array() > 0).all())
    os << "stiffness must be positive, got " << Vec2(stiffness);
  else if (!AllFinite(rotor_inertia) || !(rotor_inertia.array() > 0).all())
    os << "rotor_inertia must be positive, got " << Vec2(rotor_inertia);
  else if (!AllFinite(drive_damping) || !(drive_damping.array() >= 0).all())
    os << "drive_damping must be ≥ 0, got " << Vec2(drive_damping);
  else if (!AllFinite(kp) || !(kp.array() >= 0).all())
    os << "kp must be ≥ 0, got " << Vec2(kp);
  else if (!AllFinite(kd) || !(kd.array() >= 0).all())
    os << "kd must be ≥ 0, got " << Vec2(kd);
  else if (!std::isfinite(payload) || payload < 0)
    os << "payload must be ≥ 0, got " << payload;
  else if (!std::isfinite(payload_max) || !(payload_max > 0))
    os << "payload_max must be positive, got " << payload_max;
  else if (!std::isfinite(motion_time) || !(motion_time > 0))
    os << "motion_time must be positive, got " << motion_time;
  else if (!std::isfinite(observe_time) || !(observe_time > 0))
    os << "observe_time must be positive, got " << observe_time;
  else if (samples < 1)
    os << "samples must be ≥ 1, got " << samples;
  else if (spline_degree < 0 || spline_degree > 3)
    os << "spline_degree must be 0, 1, 2 or 3, got " << spline_degree;
  else if (spline_intervals < 2)
    os << "spline_intervals must be ≥ 2, got " << spline_intervals;
  else if (!std::isfinite(max_timestep) || !(max_timestep >= kMinTimestep) ||
           max_timestep > max_step)
    os << "max_timestep must be in [" << kMinTimestep << ", " << max_step
       << "] s (from a step that keeps a task under 2 million steps to the spacing of the knots "
          "and the samples), got "
       << max_timestep;
  else if (integrator != "RK4" && integrator != "Euler" && integrator != "implicit")
    os << "integrator must be RK4, Euler or implicit, got '" << integrator << "'";
  if (why != nullptr) *why = os.str();
  return os.str().empty();
}

}  // namespace taskff
