// The arm's options (SPEC §1): the joint springs, rotor inertias, drive damping and servo
// gains of [S 8–10], the payload, the motion and output windows T and Tf − T, the
// B-spline feedforward [T 88] and the integrator; how a scene's plant object sets them
// and what values they may take.
#pragma once

#include <Eigen/Core>
#include <string>

#include "src/io/json_util.h"

namespace taskff {

/// The arm's model file when a scene names none: $TASKFF_MODEL if set, else the one
/// SetDefaultArmModelPath gave (the installed Python package's copy), else
/// models/flexible_arm.xml of the source tree taskff was built from.
std::string DefaultArmModelPath();
/// Sets the default of DefaultArmModelPath (before any plant is built; not thread-safe).
void SetDefaultArmModelPath(const std::string& path);

/// The smallest max_timestep: a task of Tf = 2 s then takes 2 million steps (about 15 s).
inline constexpr double kMinTimestep = 1e-6;

struct ArmOptions {
  std::string model_path = DefaultArmModelPath();
  Eigen::Vector2d stiffness{200, 200};     // K: joint springs on q − γ
  Eigen::Vector2d rotor_inertia{2, 2};     // J: rotor inertia (joint armature)
  Eigen::Vector2d drive_damping{0, 0};     // B: viscous drive damping on γ'
  Eigen::Vector2d kp{100, 100};            // K*: servo gain on q_d − γ
  Eigen::Vector2d kd{40, 40};              // B*: servo gain on q_d' − γ'
  double payload = 0.0;                    // μ: tip point mass, when not a task parameter
  bool payload_is_task_parameter = false;  // p = [p1, p2, p3, μ], μ ∈ [0, payload_max]
  double payload_max = 1.0;
  double motion_time = 1.5;         // T: reference and feedforward duration
  double observe_time = 0.5;        // Tf − T: the output window after T
  int samples = 14;                 // L: output samples t_1 = T … t_L = Tf
  int spline_intervals = 7;         // n: equal subintervals of [0, T]
  int spline_degree = 1;            // 0, 1 (the papers') or 3
  double max_timestep = 1.0 / 364;  // h ≤ this, the largest that lands on the grids;
                                    // in [kMinTimestep, the knot and sample spacings]
  std::string integrator = "RK4";   // RK4 | Euler | implicit (MuJoCo's)

  /// The knot spacing T/n and the sample spacing (Tf − T)/(L − 1) (the knot spacing when
  /// L = 1): the fixed time step divides both.
  double KnotSpacing() const { return motion_time / spline_intervals; }
  double SampleSpacing() const {
    return samples > 1 ? observe_time / (samples - 1) : KnotSpacing();
  }

  /// False, with the offending option and value in *why, if an option is invalid.
  bool IsValid(std::string* why) const;
};

/// The ArmOptions keys of a scene's plant object (a pair option is a number for both
/// joints or [joint1, joint2]); a key that is out of range fails through the reader.
ArmOptions ReadArmOptions(OptionReader* reader);

}  // namespace taskff
