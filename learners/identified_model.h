// Identify, then invert (SPEC §10, §11): the control engineer's baseline. The learner keeps
// the runs it has made (its online runs: the loop's records, never the plant), identifies
// the free physical parameters of its model arm from them (src/plants/identification.h:
// nonlinear least squares on Y with a weak prior, standard errors), and plans each task's
// feedforward on the identified model:
//   Propose = Predict:  U(p) = argmin ‖Y_θ̂(p, U)‖² + ρ‖U‖²      (learners/model_plans.h: cold
//                       from U = 0, or warm from the nearest task planned; held-out plans
//                       memoized while the model does not change)
//   Observe:            the run (p, U, Y) kept (the last `window`); θ̂ re-identified, from the
//                       last estimate, after tasks 1, 2, 3, 5, 8, … (each ⌈1.5×⌉ the one
//                       before, at most identify_gap apart), or — identify_when "misfit" —
//                       after tasks 1, 2, 3 and then only when a run's misfit under the model,
//                       ‖Ŷ − Y‖², exceeds 4 × the last fit's mean residual per run plus
//                       misfit_tolerance · ‖Y‖²
// With "residual" (an RBF network's options), a correction of what the identified model
// misses, learned over p on top of its plan (SPEC §11 (a)), from the Gauss–Newton step each
// run implies with the model's Jacobian G at the plan:
//   U(p) = plan(p) + K_r Φ(p);   after task p, target c = U − plan(p) + ΔU,
//   ΔU = −(GᵀG + (ρ + μ_r)I)⁻¹ (GᵀY + ρU);
//   update "lms" [S 60, 63]: K_r += (c − K_rΦ) Φᵀ / ‖Φ‖²;  "rls": K_r = argmin Σ ‖c_k − KΦ_k‖²
//   + δ‖K‖² (src/numerics/rls.h, with forgetting).
//   Refine:             damped Gauss–Newton steps on the plant from the plan, with the
//                       identified model's Jacobian at it and Broyden's update [S 50]
//                       (GaussNewtonRefinement; refine "ilc": the damping raised when a run
//                       gets worse, lowered when it helps — SPEC §11 (b))
// It starts from the scene's model (by default the plant's nominal arm: a scene gives it a
// wrong one to start from) and is never handed the plant's values. Every run of the model,
// identification and planning, is compute (model runs), counted apart from learning runs.
//
// An identification starts from the last estimate; where that leaves more than 1e-8 of
// Σ‖Y‖² unexplained (a local minimum, perhaps: from 25 % off, two validation seeds of three
// stopped at a second spring of 130–147 for 200), from identify_starts − 1 others too, the
// model's values each times a factor in [0.5, 1.5], and keeps the best.
//
// Options: identify ("all", or a list of the model's identifiable values), window,
// identify_gap, identify_iterations, identify_fd_step, identify_starts, identify_prior,
// identify_when (schedule | misfit), misfit_tolerance (identification);
// residual ({kernel, nodes, width, mu, update, delta, forgetting}: off when absent);
// rho, mu, max_iterations, fd_step, tolerance, differences (forward | central | tangent: the
// plan's LM Jacobians, tangent by the model's linearized dynamics where it has them);
// warm_start, warm_iterations, warm_broyden, warm_window, warm_mu, warm_tangent, warm_heldout
// (frozen | current), warm_fresh, warm_heldout_iterations (the plans' starts); refine
// (broyden | ilc), refine_mu.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "learners/learner_toolkit.h"
#include "learners/model_plans.h"
#include "src/numerics/rbf.h"
#include "src/numerics/rls.h"
#include "src/plants/identification.h"
#include "src/plants/task_plan.h"

namespace taskff {

class IdentifiedModel final : public LearnerBase<IdentifiedModel> {
 public:
  IdentifiedModel(const Json& options, const LearnerContext& context);
  /// Validates the options only.
  static void CheckOptions(const Json& options, const LearnerContext& context);

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "identified_model";
  static constexpr char kDescription[] =
      "identify, then invert: the arm's physical parameters fitted to its runs, each task planned "
      "on that model";

  /// The model's values now (Identification::values' form).
  const Json& values() const { return values_; }
  /// The last identification (Identification::ToJson; null before the first).
  const Json& last_identification() const { return last_; }

 protected:
  /// The plan (and the residual's correction); keeps the plan's Jacobian for Observe.
  void DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) override;
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override;
  Outcome DoObserve(const TaskRecord& task) override;
  /// The identification, when one is due.
  void DoExplore(const TaskRecord& task, Probes* probes) override;
  void DoRefine(const TaskRecord& first, Refinement* refinement) const override;
  /// The last identification (values with their standard errors, the start), how many
  /// were made and their model runs, the plans that saturate a drive.
  Json DoReport() const override;
  Json DoSaveState() const override;
  void DoLoadState(const Json& state) override;

 private:
  struct Config;
  IdentifiedModel(const Config& config, const LearnerContext& context, std::in_place_t);
  void Reidentify();
  bool IdentificationDue(const TaskRecord& task);
  void Keep(MeasuredRun run);  // into the window of runs kept
  Json OtherStart(int s) const;
  void Rebuild();  // current_ from values_
  void UpdateResidual(const TaskRecord& task);

  IdentificationOptions identify_;
  TaskPlanOptions lm_;
  double refine_mu_;
  bool refine_ilc_;
  int window_, gap_;
  int starts_;      // identification starts when the warm one does not fit
  bool by_misfit_;  // identify_when "misfit"
  double misfit_tol_;
  static constexpr double kFitted = 1e-8;
  Json start_;                              // the model's own values of the parameters
  std::optional<RbfNetwork> residual_net_;  // with "residual"
  double residual_mu_ = 0;
  std::optional<RecursiveLeastSquares> residual_rls_;  // update "rls"
  // State.
  Json values_;                    // the model's values now
  std::vector<MeasuredRun> runs_;  // the last `window_` runs
  long tasks_ = 0, next_identify_ = 1;
  int identifications_ = 0;
  long identification_runs_ = 0;
  double fit_level_ = 0;       // the last identification's Σ‖Ŷ − Y‖² a run kept
  long plans_saturated_ = 0;   // online plans whose optimum saturates a drive
  Json last_;                  // the last identification's report
  Eigen::MatrixXd k_r_;        // the residual's weights, NU × Na
  Eigen::MatrixXd last_g_;     // the Jacobian of the last proposal's plan (NY × NU; empty: none)
  Eigen::VectorXd last_plan_;  // the last proposal's plan (without the correction)
  ModelPlans plans_;           // the plans made, for warm starts; the held-out plans' memo
  // The model with values_, shared by the clones (each plan clones it).
  std::shared_ptr<const Plant> current_;
  std::string current_key_;  // values_ as text: the held-out plans' memo key
};

}  // namespace taskff
