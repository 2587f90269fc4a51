// New-task refinement (SPEC §9): one held-out task refined by the frozen learner's own
// per-task correction, on a held-out worker's plant, within a budget of runs.
//
// Run 1 applies U = Predict(p) (the held-out evaluation's run); then Learner::Refine may
// apply corrections (Apply) and probe (Run, any task), each a run of the budget. R_j, the
// refinement's result after j runs, is measured on the last applied run among the first
// j: a probe spends a run and changes no R_j by itself.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "learners/learner.h"

namespace taskff {

class TaskRefinement final : public Refinement {
 public:
  /// Task p on `plant` (noise-free, the held-out set's), run 1 measured ‖Y‖ = first_norm;
  /// `budget` runs more are allowed.
  TaskRefinement(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p, int budget,
                 double first_norm);

  TaskResult Apply(const Eigen::Ref<const Eigen::VectorXd>& u) override;
  TaskResult Run(const Eigen::Ref<const Eigen::VectorXd>& p,
                 const Eigen::Ref<const Eigen::VectorXd>& u, const std::string& purpose) override;
  long remaining() const override { return open_ ? budget_ - runs() : 0; }

  /// After Refine returns: every later call is refused.
  void Close() { open_ = false; }
  /// ‖Y‖ of the last applied run among the first j runs, for j = 1 … budget + 1 (runs the
  /// learner did not make carry the last value).
  std::vector<double> NormsByRuns() const;
  /// The runs made after run 1.
  int runs() const { return static_cast<int>(applied_.size()); }

 private:
  TaskResult Spend(const Eigen::Ref<const Eigen::VectorXd>& p,
                   const Eigen::Ref<const Eigen::VectorXd>& u);

  Plant* plant_;
  Eigen::VectorXd p_;
  int budget_;
  double first_norm_;
  bool open_ = true;
  std::vector<double> applied_;  // per run after the first: its ‖Y‖ if applied, else NaN
};

}  // namespace taskff
