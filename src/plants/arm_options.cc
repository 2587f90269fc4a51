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

ArmOptions ReadArmOptions(OptionReader* r) {
  ArmOptions a;
  constexpr std::size_t n = kMaxArmLinks;
  a.model_path = r->String("model_path", a.model_path);
  a.stiffness = r->NumberOrList("stiffness", a.stiffness, n, "positive", Positive);
  a.rotor_inertia = r->NumberOrList("rotor_inertia", a.rotor_inertia, n, "positive", Positive);
  a.drive_damping = r->NumberOrList("drive_damping", a.drive_damping, n, "≥ 0", NonNegative);
  a.kp = r->NumberOrList("kp", a.kp, n, "≥ 0", NonNegative);
  a.kd = r->NumberOrList("kd", a.kd, n, "≥ 0", NonNegative);
  if (r->Raw("payload") != nullptr) a.payload = r->Number("payload", 0.0, "≥ 0", NonNegative);
  a.link_damping = r->NumberOrList("link_damping", a.link_damping, n, "≥ 0", NonNegative);
  a.link_friction = r->NumberOrList("link_friction", a.link_friction, n, "≥ 0", NonNegative);
  a.rotor_friction = r->NumberOrList("rotor_friction", a.rotor_friction, n, "≥ 0", NonNegative);
  a.torque_limit = r->NumberOrList("torque_limit", a.torque_limit, n, "positive", Positive);
  a.stiffening = r->NumberOrList("stiffening", a.stiffening, n, "≥ 0", NonNegative);
  a.delay = r->Number("delay", a.delay, "≥ 0", NonNegative);
  a.friction_velocity = r->Number("friction_velocity", a.friction_velocity, "positive", Positive);
  a.nominal = r->Bool("nominal", a.nominal);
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
  auto positive = [](const JointValues& v, bool zero_ok) {
    for (const double x : v)
      if (!std::isfinite(x) || x < 0 || (!zero_ok && x == 0)) return false;
    return true;
  };
  auto list = [](const JointValues& v) {
    std::ostringstream s;
    s << "[";
    for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
    return s.str() + "]";
  };
  if (!positive(stiffness, false))
    os << "stiffness must be positive, got " << list(stiffness);
  else if (!positive(rotor_inertia, false))
    os << "rotor_inertia must be positive, got " << list(rotor_inertia);
  else if (!positive(drive_damping, true))
    os << "drive_damping must be ≥ 0, got " << list(drive_damping);
  else if (kp.empty() || !positive(kp, true))
    os << "kp must be ≥ 0, got " << list(kp);
  else if (kd.empty() || !positive(kd, true))
    os << "kd must be ≥ 0, got " << list(kd);
  else if (payload && (!std::isfinite(*payload) || *payload < 0))
    os << "payload must be ≥ 0, got " << *payload;
  else if (!positive(link_damping, true))
    os << "link_damping must be ≥ 0, got " << list(link_damping);
  else if (!positive(link_friction, true))
    os << "link_friction must be ≥ 0, got " << list(link_friction);
  else if (!positive(rotor_friction, true))
    os << "rotor_friction must be ≥ 0, got " << list(rotor_friction);
  else if (!positive(torque_limit, false))
    os << "torque_limit must be positive, got " << list(torque_limit);
  else if (!positive(stiffening, true))
    os << "stiffening must be ≥ 0, got " << list(stiffening);
  else if (!std::isfinite(delay) || delay < 0 || delay > kMaxDelay)
    os << "delay must be in [0, " << kMaxDelay << "] s, got " << delay;
  else if (!std::isfinite(friction_velocity) || !(friction_velocity > 0))
    os << "friction_velocity must be positive, got " << friction_velocity;
  else if (nominal && (!link_friction.empty() || !rotor_friction.empty() || !torque_limit.empty() ||
                       !stiffening.empty() || delay > 0))
    os << "a nominal arm has no Coulomb friction, limits, stiffening or delay of the scene's";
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
