// The arm's MuJoCo model as a plant runs it (SPEC §1, §10): the model file loaded, its arm
// found by the convention and everything it holds checked (arm_structure.h: what is not
// modelled is refused; arm_parameters.h: every physical value in its range), the options'
// physical values written over the file's (the nominal arm: the file's without the values
// the table marks the real arm's alone), and the numerics: the fixed step that lands on the
// knots and the output samples, the integrator, MuJoCo's own frictionloss off (the plant
// applies Coulomb friction as F tanh(v / v_s): SPEC §10). Part of the plants layer.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "src/io/json_util.h"
#include "src/plants/arm_options.h"
#include "src/plants/arm_parameters.h"
#include "src/plants/arm_structure.h"
#include "src/plants/mujoco_util.h"

namespace taskff {

/// The fixed step h: the largest h ≤ max_timestep such that the knot spacing T/n and the
/// sample spacing (Tf − T)/(L − 1) are both whole numbers of steps.
struct ArmTimeGrid {
  double h = 0;
  int steps = 0;                  // of [0, Tf]
  int motion_steps = 0;           // of [0, T]
  std::vector<int> sample_steps;  // the steps after which Y is sampled (1-based counts)
};

struct ArmModel {
  ArmStructure arm;
  ArmParameters parameters;               // what the plant runs with
  std::vector<double> kp, kd;             // K*, B* per joint
  std::vector<double> nominal_stiffness;  // K̂: the model file's, for the servo's γ_d
  ArmTimeGrid grid;
  bool extra_forces = false;  // Coulomb friction or stiffening for the plant to apply
  MjModelPtr model;           // the values and numerics applied
  MjModelPtr nominal;         // the file's as compiled (ĝ), for a vertical arm; else null

  /// The stack (mjData's arena, in mjtNum) a model of nv DOFs gets at most. MuJoCo sizes it
  /// for njmax constraint rows (1.27 M numbers, 10 MB, for the shipped arms, cleared by every
  /// mj_makeData); an arm has no constraint rows (contacts, limits, equalities and MuJoCo's
  /// frictionloss are refused or its own) and a step of the shipped arms uses at most 180
  /// (MuJoCo's maxuse_stack): this bound is over a hundred times that. A model over it would
  /// stop with MuJoCo's "insufficient memory" error, thrown as MujocoError, never run wrong.
  static constexpr int StackSize(int nv) { return 20000 + 200 * nv * nv; }
};

/// The model of `options` (valid: ArmOptions::IsValid). Throws ArmOptionError for an option
/// that does not fit the model (a per-joint value of another length, a payload without a
/// payload body, a delay below the step, a v_s too small for it), std::invalid_argument for a
/// model file that is not an arm or holds a value out of range (naming the element and the
/// attribute), std::runtime_error for a file that does not load.
ArmModel BuildArmModel(const ArmOptions& options);

/// A per-joint option for an arm of n links: one value for all, or n; ArmOptionError otherwise.
std::vector<double> ExpandedOption(const JointValues& v, int n, const char* option);

/// summary.json's plant_parameters: every row of the table as the plant runs it, the
/// servo's gains, the model file's content hash, what the options set (`overridden`) and
/// whether it is a nominal arm.
Json ArmParametersJson(const ArmOptions& options, const ArmParameters& parameters,
                       const std::vector<double>& kp, const std::vector<double>& kd);

/// The plant object of the nominal arm of a plant object: the same model file, servo and
/// numerics, "nominal": true, without the measurement noise and the physical values of the
/// real arm (every row but the load, the payload).
Json NominalArmOptions(const Json& plant);

}  // namespace taskff
