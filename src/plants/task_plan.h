// A task's plan on a plant model: U* = argmin_U J(U) = ‖Y(p, U)‖² + ρ‖U‖² for one task p —
// the node optima U*(Q_j) of the fixed-interpolation and sensitivity learners ([S 3.4],
// [S 44], [S 54, 57]), the per-task ceiling, and identify-then-invert's plans (SPEC §10).
//
// By the one solver (src/numerics/levenberg_marquardt.h), in its words: the Jacobian
// ∂Y/∂U by differences at each linearization (Plant::Jacobian: central by default; forward
// where a planner chooses), the damped step DampedStep (GᵀG + (ρ + μ)I)⁻¹(GᵀY + ρU), the
// damping μ ÷ 3 on an accepted step and × 4 on a rejected one (kFixedFactors) — offline,
// evaluations are cheap.
#pragma once

#include <Eigen/Core>
#include <string>

#include "src/io/json_util.h"
#include "src/numerics/levenberg_marquardt.h"
#include "src/plants/plant.h"

namespace taskff {

/// The solver's settings of a plan: 40 linearizations, μ₀ = 1e-4, converged when a step
/// lowers J by at most 1e-12 of it, kFixedFactors.
LevenbergMarquardtOptions PlanSolverDefaults();

struct TaskPlanOptions {
  double rho = 1e-6;                                // J = ‖Y‖² + ρ‖U‖²
  double fd_step = 1e-3;                            // the difference step in each U component
  Differences differences = Differences::kCentral;  // forward: NU runs a Jacobian, not 2·NU
  bool final_jacobian = true;  // TaskPlan::jacobian fresh at U* (a Jacobian more)
  // Linearizations on Broyden's updates of the Jacobian [S 50], from the trial runs, before a
  // fresh one (0: every linearization fresh, the default).
  int broyden_iterations = 0;
  LevenbergMarquardtOptions solver = PlanSolverDefaults();
  bool IsValid(std::string* why) const;
  /// The scene's keys of a plan (caches keep them as their keys): rho, mu (the solver's
  /// initial damping), max_iterations, fd_step, tolerance (its cost tolerance).
  Json ToJson() const;
  /// Reads those keys; absent keys take the values of `defaults`.
  static TaskPlanOptions FromReader(OptionReader* reader, const TaskPlanOptions& defaults);
  static TaskPlanOptions FromReader(OptionReader* reader);
};

struct TaskPlan {
  Eigen::VectorXd u;          // U*
  Eigen::VectorXd y;          // Y(U*)
  Eigen::MatrixXd jacobian;   // ∂Y/∂U at U*, NY × NU (final_jacobian; else the last in use)
  double cost = 0;            // J(U*)
  double gradient_start = 0;  // ‖GᵀY + ρU‖ at u0 (∇J / 2)
  double gradient_end = 0;    // the same at U*, with the Jacobian at U*
  int iterations = 0;
  int evaluations = 0;     // plant runs (a Jacobian's as Plant::Jacobian counts them, rounded up)
  bool saturated = false;  // the run at U* clips a drive's torque at its limit
  LmStatus status = LmStatus::kFailed;  // kFailed: the start diverged (message says why)
  std::string message;
  bool converged() const {  // stopped by the cost tolerance, not by no descent or iterations
    return status == LmStatus::kCostConverged;
  }
};

/// The plan of task p on `plant` from u0; its first linearization `jacobian0` where given (a
/// nearby task's, say: no runs spent on it). Throws std::invalid_argument on bad options or
/// a jacobian0 that is not NY × NU.
TaskPlan PlanTask(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                  const Eigen::Ref<const Eigen::VectorXd>& u0, const TaskPlanOptions& options,
                  const Eigen::MatrixXd* jacobian0 = nullptr);

/// The same, where the run at u0 has been made (`first`: counted among the plan's runs).
TaskPlan PlanTaskFrom(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                      const Eigen::Ref<const Eigen::VectorXd>& u0, const TaskResult& first,
                      const TaskPlanOptions& options, const Eigen::MatrixXd* jacobian0 = nullptr);

/// ∂Y/∂U at u by central differences (Plant::Jacobian: 2·NU runs, or the plant's cheaper
/// equivalent). Throws std::runtime_error if a perturbed task diverges.
Eigen::MatrixXd CentralDifferenceJacobian(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                                          const Eigen::Ref<const Eigen::VectorXd>& u, double step);
/// The same by forward differences from y = Y(u) (NU runs, or the plant's equivalent).
Eigen::MatrixXd ForwardDifferenceJacobian(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                                          const Eigen::Ref<const Eigen::VectorXd>& u,
                                          const Eigen::Ref<const Eigen::VectorXd>& y, double step);

}  // namespace taskff
