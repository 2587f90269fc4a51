// Probed Gauss–Newton (SPEC §9): a task-level learner that spends extra plant runs on what
// one run per task cannot show it, the Jacobian of every task it learns from.
//
// The least-squares learner (adaptive_affine with rls / certainty_equivalent, SPEC §8)
// estimates a smooth model Ĝ(p) of ∂Y/∂U from one run per task; its four weakest
// directions stay off by about one of their own σ on any network tried, so its solve stops
// where that model's step stops. Here the slope of each task is measured instead, by
// probes, as Gorinevsky, Torfs and Goldenberg (IEEE Trans. Robotics and Automation 13(4),
// 1997) learned each of their anchor tasks by iterations on the robot before fitting the
// network; the fit is the certainty-equivalent solve of SPEC §8 with each task's own
// measured linearization, i.e. one Gauss–Newton step of the network's floor (best_fit,
// SPEC §8) per task, on the tasks seen. Per task k with parameters p_k, in this order:
//   Propose:  U_k = K Φ(p_k)                          (no self-excitation: probes excite)
//   Observe:  Y_k, the task's own (online) run
//   Explore:  J_k e_i = (Y(p_k, U_k + h e_i) − Y_k) / h, i = 1 … NU   (NU probes, forward
//             differences); the task is kept as its measured local model
//             Y ≈ Ĝ_k U + Ẑ_k, Ĝ_k = J_k, Ẑ_k = Y_k − J_k U_k (anchored where it was run);
//             every solve_every tasks
//             K = argmin Σ_k λ^(N−k) (‖Ẑ_k + Ĝ_k K Φ_k‖² + ρ‖KΦ_k‖² + μ‖(K − K_old)Φ_k‖²)
//                 + ε‖K − K_old‖²_F                     (src/numerics/certainty_equivalent.h)
// μ bounds the step where a task's linearization, made at an older K, no longer holds (an
// LM damping, as in [T 48]); λ < 1 forgets old linearizations. A task costs NU + 1 runs.
// A dead input of a task (its column of J_k at most dead_threshold of the largest: a drive
// saturated over that weight's support, a joint stuck by friction) says nothing of its slope;
// with dead_ridge ρ_d > 0 the task adds ρ_d (KΦ_k)_i² for each, pulling that weight of the
// feedforward back from the saturation that killed it (SPEC §11).
//
// Growth (option "stages"): from the task counts given, the network is a finer one (e.g.
// 45 → 112 → 225 nodes); K is carried over by least squares on the feedforward the
// learner had at the tasks seen and at a fixed sample of the box, and the tasks' models
// are kept, since they do not depend on the network.
//
// New-task refinement (Refine, SPEC §9): for a held-out task p after run 1, damped
// Gauss–Newton steps from the best point so far, starting with the Jacobian of the nearest
// task seen and updated by Broyden's rule [S 50] (GaussNewtonRefinement, learner.h):
//   U ← U_b − (ĜᵀĜ + (ρ + μ_r)I)⁻¹ (ĜᵀY_b + ρU_b).
//
// Options: kernel, nodes, width (the first network); rho (ρ), mu (μ), ridge (ε),
// forgetting (λ), fd_step (h), solve_every, stages ([{"at": tasks, "nodes": […],
// "width": w}, …], in task order), refine_mu (μ_r), dead_ridge (ρ_d), dead_threshold.
#pragma once

#include <utility>
#include <vector>

#include "learners/learner_toolkit.h"
#include "src/numerics/certainty_equivalent.h"
#include "src/numerics/rbf.h"

namespace taskff {

class ProbedGaussNewton final : public LearnerBase<ProbedGaussNewton> {
 public:
  ProbedGaussNewton(const Json& options, const LearnerContext& context);

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "probed_gauss_newton";
  static constexpr char kDescription[] =
      "every task's Jacobian measured by NU probe runs; K by the certainty-equivalent solve";
  /// What its report (Report(), learner_report) holds: the tasks kept and how many of their
  /// measured Jacobians have a dead input, a column below kDeadInput of the task's largest (a drive
  /// saturated over that weight's whole support, or a joint stuck by friction: the plant is only
  /// piecewise smooth there, the probe measured a secant, and the solve moves that weight by ρ and
  /// μ alone); with a "note" when any has.
  static constexpr double kDeadInput = 1e-6;

  const RbfNetwork& network() const { return net_; }
  const Eigen::MatrixXd& weights() const { return k_; }           // K, NU × Na
  int tasks() const { return static_cast<int>(p_.size()); }       // tasks kept (with a Jacobian)
  const Eigen::MatrixXd& jacobian(int k) const { return j_[k]; }  // J_k, NY × NU

  /// Adds a task's measured model (p, U, Y, J) and solves as Explore does (for tests).
  void AddTask(const Eigen::Ref<const Eigen::VectorXd>& p,
               const Eigen::Ref<const Eigen::VectorXd>& u,
               const Eigen::Ref<const Eigen::VectorXd>& y,
               const Eigen::Ref<const Eigen::MatrixXd>& j);
  /// The certainty-equivalent solve over the tasks kept (what every solve_every-th task does).
  void Solve();

 protected:
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override;
  /// Nothing: the task is kept once Explore has measured its Jacobian.
  Outcome DoObserve(const TaskRecord& task) override;
  /// NU probes at the task's U: its Jacobian; the task kept and K solved (AddTask).
  void DoExplore(const TaskRecord& task, Probes* probes) override;
  void DoRefine(const TaskRecord& first, Refinement* refinement) const override;
  Json DoReport() const override;
  Json DoSaveState() const override;
  void DoLoadState(const Json& state) override;

 private:
  struct Stage {
    int at;  // from this many tasks kept on
    RbfNetwork net;
  };
  struct Config;
  ProbedGaussNewton(Config config, const LearnerContext& context, std::in_place_t);
  void GrowTo(std::size_t stage);
  int Nearest(const Eigen::Ref<const Eigen::VectorXd>& p) const;

  // A measured Jacobian's dead inputs: columns of at most dead_threshold of its largest.
  std::vector<int> DeadInputs(const Eigen::MatrixXd& j) const;

  double rho_, mu_, ridge_, forgetting_, fd_step_, refine_mu_;
  double dead_ridge_, dead_threshold_;  // ρ_d on a task's dead inputs (0: none), and "dead"
  int solve_every_;
  std::vector<Stage> stages_;  // stages_[0]: the first network, at 0
  // State.
  std::size_t stage_ = 0;
  RbfNetwork net_;
  Eigen::MatrixXd k_;               // NU × Na
  std::vector<Eigen::VectorXd> p_;  // the tasks kept: p_k (NP)
  std::vector<Eigen::VectorXd> u_;  // U_k (NU)
  std::vector<Eigen::VectorXd> y_;  // Y_k (NY)
  std::vector<Eigen::MatrixXd> j_;  // J_k (NY × NU)
};

}  // namespace taskff
