// The arm's options (SPEC §1, §10): what a scene may set on top of the model file — the
// servo gains of [S 10], overrides of the file's joint springs, rotor inertias and drive
// damping (given, they are the plant's values, and the run's summary lists them), the
// payload, the motion and output windows T and Tf − T, the B-spline feedforward [T 88] and
// the integrator; how a scene's plant object sets them and what values they may take.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/io/json_util.h"
#include "src/plants/arm_parameters.h"

namespace taskff {

/// The arm's model file when a scene names none: $TASKFF_MODEL if set, else the one
/// SetDefaultArmModelPath gave (the installed Python package's copy), else
/// models/flexible_arm.xml of the source tree taskff was built from.
std::string DefaultArmModelPath();
/// Sets the default of DefaultArmModelPath (before any plant is built; not thread-safe).
void SetDefaultArmModelPath(const std::string& path);

/// The most links an arm may have (ArmStructure).
inline constexpr int kMaxArmLinks = 8;

/// The smallest max_timestep: a task of Tf = 2 s then takes 2 million steps (about 15 s).
inline constexpr double kMinTimestep = 1e-6;

/// A per-joint value: one entry for every joint, or one per joint (N, the model's links).
/// Empty: the model file's own value (for the physical ones).
using JointValues = std::vector<double>;

/// A value of the options that does not fit the model (a per-joint option of another
/// length, a payload for a model with no payload body): named by the option.
struct ArmOptionError : std::invalid_argument {
  ArmOptionError(std::string name, Json given, std::string reason)
      : std::invalid_argument("option '" + name + "' = " + given.dump() + ": " + reason),
        option(std::move(name)),
        value(std::move(given)),
        why(std::move(reason)) {}
  std::string option;
  Json value;
  std::string why;
};

struct ArmOptions {
  std::string model_path = DefaultArmModelPath();
  // The physical values (arm_parameters.h, one list per row of its table): empty keeps the
  // model file's (or the row's fallback, for the plant's own: stiffening, delay, v_s);
  // given, one value for every joint or one per joint, overriding the file's visibly (the
  // run's summary lists the plant's values and what the scene set).
  ArmValues physical;
  /// The nominal arm (a learner's offline model by default): the model file's values without
  /// those the table marks the real arm's alone (friction, viscous link damping, drive
  /// limits); values given here are its own (an identified model's, say). The scene's
  /// overrides of the real arm are not its (NominalOptions).
  bool nominal = false;
  // The servo [S 10]: not the arm's, the controller's.
  JointValues kp{100};                     // K*: gain on the drive reference − γ
  JointValues kd{40};                      // B*: gain on q_d' − γ'
  bool payload_is_task_parameter = false;  // p = [p…, μ], μ ∈ [0, payload_max]
  double payload_max = 1.0;
  double motion_time = 1.5;         // T (s): reference and feedforward duration, in [0.1, 10]
  double observe_time = 0.5;        // Tf − T (s): the output window after T, in [0.01, 10]
  int samples = 14;                 // L: output samples t_1 = T … t_L = Tf, in [1, 200]
  int spline_intervals = 7;         // n: equal subintervals of [0, T], in [2, 50]
  int spline_degree = 1;            // 0, 1 (the papers') or 3
  double max_timestep = 1.0 / 364;  // h ≤ this, the largest that lands on the grids;
                                    // in [kMinTimestep, the knot and sample spacings]
  std::string integrator = "RK4";   // RK4 | Euler | implicit (MuJoCo's)
  /// The most delay (s): a tenth of a second is ten times the transport delays of real drives.
  static constexpr double kMaxDelay = 0.1;
  /// The delay δ and v_s as the plant runs them (the option, or the row's fallback).
  double delay() const;
  double friction_velocity() const;

  /// The knot spacing T/n and the sample spacing (Tf − T)/(L − 1) (the knot spacing when
  /// L = 1): the fixed time step divides both.
  double KnotSpacing() const { return motion_time / spline_intervals; }
  double SampleSpacing() const {
    return samples > 1 ? observe_time / (samples - 1) : KnotSpacing();
  }

  /// False, with the offending option and value in *why, if an option is invalid (the
  /// per-joint ones by their values; their count is the model's to check: Expanded).
  bool IsValid(std::string* why) const;
  /// The check of the options that are not physical values: gains, windows, grids,
  /// integration ("" when valid).
  std::string CheckNumerics() const;
  static constexpr int kMaxSamples = 200;
  static constexpr int kMaxSplineIntervals = 50;
};

/// A per-joint option for an arm of n links: one value for all, or n. Throws
/// std::invalid_argument naming the option, its value and n otherwise.
std::vector<double> Expanded(const JointValues& values, int n, const char* option);

/// The ArmOptions keys of a scene's plant object (a per-joint option is a number for every
/// joint or an array of one per joint); a key that is out of range fails through the reader.
ArmOptions ReadArmOptions(OptionReader* reader);
/// The settable physical values of the table from `reader` into *values (a key absent
/// keeps its entry): a scene's plant keys, and Plant::WithParameters'.
void ReadArmValues(OptionReader* reader, ArmValues* values);

}  // namespace taskff
