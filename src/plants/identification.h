// Identification of a model plant's physical parameters from measured runs (SPEC §10): the
// engineer's first step, before computing a feedforward on the identified model.
//
// The parameters are named values of Plant::parameters() that the plant lists as
// identifiable (Plant::identifiable(); the arm's: the rows of its table so marked), each
// joint's value one parameter. They are scaled by their start, value_k = s_k θ_k: s_k = the
// start value and θ_k⁰ = 1, or, for a value that starts at 0, s_k = the value's scale (the
// plant's typical size of it) and θ_k⁰ = 0; θ_k ≥ 0 for values that may be zero (damping,
// payload), θ_k ≥ kMinRelative for the others (a spring or an inertia of zero is not an arm). From
// the runs (p_i, U_i, Y_i) it minimizes
//   c(θ) = Σ_i ‖Y(θ; p_i, U_i) − Y_i‖²
// by Levenberg–Marquardt (the one solver, src/numerics/levenberg_marquardt.h, Nielsen's
// gain-ratio damping on Marquardt's scaling diag(JᵀJ)), with the Jacobian J = ∂r/∂θ by
// forward differences and each trial projected onto the bounds. The standard errors are
// those of the linearization at the estimate: σ̂² = c_data / (m − n), Cov = σ̂² (JᵀJ + P)⁻¹
// (m residuals, n parameters, P the prior's information; meaningful where the model class
// holds the plant, an indication elsewhere). A value is determined by the runs where its
// standard error is below kDetermined · σ_k; one that is not stays near its prior, and the
// report says so.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "src/io/json_util.h"
#include "src/plants/plant.h"

namespace taskff {

/// One run of the plant as measured: task p, input U, motion error Y.
struct MeasuredRun {
  Eigen::VectorXd p, u, y;
};

struct IdentificationOptions {
  std::vector<std::string> parameters;  // names in Plant::parameters()
  int max_iterations = 15;              // Jacobian evaluations
  double fd_step = 1e-5;                // forward-difference step in θ (relative to s_k)
  double tolerance = 1e-10;             // stop when a step lowers c by ≤ this · c
  double prior_weight = 0;              // w of the prior (0: none)
  int threads = 1;                      // model runs side by side
  static constexpr double kMinRelative = 0.05;
  static constexpr double kDetermined = 0.1;  // determined: standard error < this · σ_k
  static constexpr double kCorrelated = 0.9;  // reported: |correlation| above this
};

struct Identification {
  std::vector<std::string> names;       // "stiffness[1]", …, "payload"
  Eigen::VectorXd start;                // the values it started from
  Eigen::VectorXd value;                // the estimates
  Eigen::VectorXd std_error;            // their standard errors (NaN if JᵀJ is singular)
  Eigen::VectorXd typical;              // σ_k, the plant's typical size of each
  std::vector<bool> determined;         // by the runs: std_error < kDetermined · σ_k
  std::vector<std::string> correlated;  // per value, the one it correlates with most, if above
  Json values;                          // the estimates as Plant::WithParameters takes them
  double cost_start = 0, cost = 0;      // c(θ) at the start and at the estimate
  double data_cost = 0;   // Σ‖Y(θ) − Y‖² at the estimate (cost less the prior's)
  double prior_cost = 0;  // the prior's term at the estimate
  int iterations = 0;
  std::string stopped_by;  // the solver's status
  long runs = 0;           // model runs it made
  Json ToJson() const;
};

/// The named values of `model` (its parameters()), as Identify starts from them. Throws
/// std::invalid_argument naming a value the model does not have or that is not a number or
/// an array of numbers.
Json StartValues(const Plant& model, const std::vector<std::string>& names);

/// Identifies the parameters `options.parameters` of `model` from `runs`, starting from
/// `start` (StartValues' form; the model's own values by default: StartValues(model, …)),
/// with the prior centred on `prior` (the same form; null: start). The model's runs go
/// through model.WithParameters (counted where the model counts). Throws
/// std::invalid_argument for no runs, a run of the wrong size, or bad names.
Identification Identify(const Plant& model, const Json& start, const std::vector<MeasuredRun>& runs,
                        const IdentificationOptions& options, const Json* prior = nullptr);

}  // namespace taskff
