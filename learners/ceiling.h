// The per-task ceiling R_ceiling(ρ) (SPEC §8): every task solved on its own on the true
// plant,
//   U*(p) = argmin_U ‖S(U, p)‖² + ρ‖U‖²,
// by Levenberg–Marquardt with fresh central-difference Jacobians from U = 0
// (src/plants/task_plan.h, PlanTask on the one solver: the step (GᵀG + (ρ+μ)I)⁻¹(GᵀY + ρU), μ ÷ 3
// on an accepted step, × 4 on a rejected one). No map p ↦ U, and so no learner, beats it at that ρ:
// it is the line every learner and every floor (learners/best_fit.h) is drawn against. It is an
// oracle, not a learner: it runs the plant itself for every task it is asked about.
//
// Predict(p) is U*(p). Each optimum is computed once: held in memory (shared by the
// clones, which the held-out snapshots are, so a later checkpoint costs nothing; a thread
// asking for an optimum another is solving waits for it) and cached on disk per task like
// the node optima (key: model, LM options, p), so the held-out set of a comparison is
// solved once for all its runs. Every solve's plant runs are counted as offline runs
// (SPEC §9), a cached one's as it was solved: they are made while the ceiling is evaluated,
// so they appear in the run's total, not at its checkpoints (it is an oracle). Online, by default,
// the tasks run with U = 0 and no update ("online": false), so that the ceiling can stand in a
// comparison of 500-task runs at the cost of 500 plant runs; with "online": true every online task
// is solved too. The state holds every optimum computed, and Report() how well they converged: the
// LM status, and ‖GᵀY + ρU‖ at U* against its value at U = 0.
//
// Options: rho (ρ), mu (initial damping), max_iterations, tolerance (stop when J falls
// by less than this fraction), fd_step; online.
#pragma once

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include "learners/learner.h"
#include "src/plants/task_plan.h"

namespace taskff {

/// One task's optimum.
struct TaskOptimum {
  Eigen::VectorXd u;          // U*, NU
  double cost = 0;            // J(U*)
  double cost_zero = 0;       // J(0) = ‖Y(0)‖²
  double gradient_ratio = 0;  // ‖GᵀY + ρU‖ at U* over its value at U = 0
  int iterations = 0;         // Jacobian evaluations
  bool converged = false;     // stopped by the cost tolerance (not by no descent or iterations)
  std::string status;         // the solver's status (levenberg_marquardt.h: cost, no_descent, …)
  long runs = 0;              // plant runs of the solve (SPEC §9), kept in the cache
};

class Ceiling final : public LearnerBase<Ceiling> {
 public:
  Ceiling(const Json& options, const LearnerContext& context);
  /// Validates the options only.
  static void CheckOptions(const Json& options, const LearnerContext& context);

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "ceiling";
  static constexpr char kDescription[] =
      "an oracle: every held-out task solved on its own by Levenberg–Marquardt on the plant";
  /// U*(p) and how it was found (computed, or from memory or the disk cache).
  TaskOptimum Optimum(const Eigen::Ref<const Eigen::VectorXd>& p) const;

 protected:
  /// U*(p).
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override;
  /// U*(p) with "online", else 0 (the ceiling is evaluated, not learned).
  void DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) override;
  /// {"tasks", "converged", "stopped_by", "gradient_ratio_max", "gradient_ratio_median",
  /// "iterations_max"} over the optima computed, with a "note" when solves stalled.
  Json DoReport() const override;
  Json DoSaveState() const override;
  void DoLoadState(const Json& state) override;

 private:
  struct Memory {  // the optima computed so far, by p; shared by the clones
    std::mutex mutex;
    std::condition_variable solved;  // an optimum being solved by another thread is done
    std::map<std::vector<double>, TaskOptimum> optima;
    std::set<std::vector<double>> solving;  // being solved now, by one thread each
  };
  // A progress line on stderr every 10 new optima: the held-out set's can take minutes.
  static void ReportProgress(std::size_t known);
  TaskOptimum Solve(const Eigen::VectorXd& p) const;

  TaskPlanOptions lm_;
  bool online_;
  std::shared_ptr<Memory> memory_;
};

}  // namespace taskff
