// The arm's options (SPEC §1, §10): what a scene may set on top of the model file — the
// servo gains of [S 10], overrides of the file's joint springs, rotor inertias and drive
// damping (given, they are the plant's values, and the run's summary lists them), the
// payload, the motion and output windows T and Tf − T, the B-spline feedforward [T 88] and
// the integrator; how a scene's plant object sets them and what values they may take.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "src/io/json_util.h"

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

struct ArmOptions {
  std::string model_path = DefaultArmModelPath();
  // Physical values: empty keeps the model file's; given, they override it (visibly: the
  // run's summary lists the plant's values and what the scene set).
  JointValues stiffness;          // K: the springs on q − γ (spring<i>'s stiffness)
  JointValues rotor_inertia;      // J: rotor inertia (gamma<i>'s armature)
  JointValues drive_damping;      // B: viscous drive damping on γ' (gamma<i>'s damping)
  std::optional<double> payload;  // μ: the tip's point mass, when not a task parameter
  // What real arms have (SPEC §10), off unless the model file or the scene has them:
  JointValues link_damping;    // b_q: viscous friction on q' (q<i>'s damping)
  JointValues link_friction;   // F_q: Coulomb friction on the links (q<i>'s frictionloss)
  JointValues rotor_friction;  // F_γ: Coulomb friction on the rotors (gamma<i>'s frictionloss)
  JointValues torque_limit;    // |τ| ≤ this: the drives saturate (drive<i>'s ctrlrange)
  JointValues stiffening;      // K3: the springs' torque K e + K3 e³, e = q − γ (default 0)
  double delay = 0;            // δ (s): the applied torque is the one commanded δ before
  double friction_velocity = 0.01;  // v_s (rad/s): Coulomb friction F tanh(v / v_s)
  /// The nominal arm (a learner's offline model by default): the model file's values
  /// without its friction (Coulomb, and viscous on the links) and drive limits, and none of
  /// the options above but link_damping (a model's viscous link friction, e.g. identified);
  /// the scene's overrides are not its (Scene: the nominal section).
  bool nominal = false;
  // The servo [S 10]: not the arm's, the controller's.
  JointValues kp{100};                     // K*: gain on the drive reference − γ
  JointValues kd{40};                      // B*: gain on q_d' − γ'
  bool payload_is_task_parameter = false;  // p = [p…, μ], μ ∈ [0, payload_max]
  double payload_max = 1.0;
  double motion_time = 1.5;         // T: reference and feedforward duration
  double observe_time = 0.5;        // Tf − T: the output window after T
  int samples = 14;                 // L: output samples t_1 = T … t_L = Tf
  int spline_intervals = 7;         // n: equal subintervals of [0, T]
  int spline_degree = 1;            // 0, 1 (the papers') or 3
  double max_timestep = 1.0 / 364;  // h ≤ this, the largest that lands on the grids;
                                    // in [kMinTimestep, the knot and sample spacings]
  std::string integrator = "RK4";   // RK4 | Euler | implicit (MuJoCo's)
  /// The most delay (s): a tenth of a second is ten times the transport delays of real drives.
  static constexpr double kMaxDelay = 0.1;

  /// The knot spacing T/n and the sample spacing (Tf − T)/(L − 1) (the knot spacing when
  /// L = 1): the fixed time step divides both.
  double KnotSpacing() const { return motion_time / spline_intervals; }
  double SampleSpacing() const {
    return samples > 1 ? observe_time / (samples - 1) : KnotSpacing();
  }

  /// False, with the offending option and value in *why, if an option is invalid (the
  /// per-joint ones by their values; their count is the model's to check: Expanded).
  bool IsValid(std::string* why) const;
};

/// A per-joint option for an arm of n links: one value for all, or n. Throws
/// std::invalid_argument naming the option, its value and n otherwise.
std::vector<double> Expanded(const JointValues& values, int n, const char* option);

/// The ArmOptions keys of a scene's plant object (a per-joint option is a number for every
/// joint or an array of one per joint); a key that is out of range fails through the reader.
ArmOptions ReadArmOptions(OptionReader* reader);

}  // namespace taskff
