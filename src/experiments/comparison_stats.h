// The statistics of a comparison (src/numerics/bootstrap.h, docs/statistics.md), from its
// runs' held-out cells (heldout.csv: ‖Y‖ per held-out task at every checkpoint, on the
// held-out set every learner and seed of a comparison shares):
//
// - per learner, R (the median over seeds) with its 95 % interval at every checkpoint and
//   within every budget of learning runs (each seed's last checkpoint within it);
// - for every pair of learners (each against the baseline when there are more than six), at
//   the last checkpoint and within every budget: the ratio of their R and the probability
//   of improvement P(a > b), with intervals, and whether the interval resolves them
//   (comparison_pairs.csv and a table);
// - per learner, the performance profile at the last checkpoint: the fraction of held-out
//   cells (seeds × tasks) whose own reduction ‖Y(0)‖/‖Y‖ exceeds τ
//   (comparison_profile.csv and its plot).
//
// Every learner is resampled with the same draws of seeds and tasks, so differences are
// paired; the same runs give the same numbers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "src/experiments/run_result.h"
#include "src/numerics/bootstrap.h"

namespace taskff {

/// "29.1 [27.6, 31.2]" (digits significant), "diverged" where the value or a bound is, or
/// "—" with no number.
std::string IntervalCell(const Estimate& e, int digits = 3);

/// The pairs (a, b), a compared with b, of n learners: every pair (a after b) up to six
/// learners, else every other learner with `baseline`.
std::vector<std::pair<std::size_t, std::size_t>> ComparedPairs(std::size_t n, std::size_t baseline);

/// The one description of the intervals of every table over seeds (comparison.md, sweep.md,
/// the bench's scorecard), after "with ".
inline constexpr const char* kSeedIntervalsText =
    "its 95 % interval (a bootstrap drawing seeds and held-out tasks independently, the "
    "crossed scheme of docs/statistics.md)";

/// What `seeds` seeds allow: a warning with fewer than five, else empty (the one text of it).
std::string SeedsNote(int seeds);

/// "a better", "b better" or "not resolved" by where a ratio R_a / R_b's interval lies
/// (above 1, below 1, across it); "no number" without one.
std::string Resolved(const Estimate& ratio);

class ComparisonStats {
 public:
  /// runs[l][s]: learner l on seed s, every learner the same seeds and checkpoints, read
  /// back with their held-out cells (LoadRunResult); oracle[l]: its R at any budget is its
  /// last (the per-task ceiling); baseline: the learner the others are paired with when there
  /// are more than six (ComparedPairs). Throws std::invalid_argument when the runs' held-out
  /// sets differ in size.
  ComparisonStats(std::vector<std::vector<const RunResult*>> runs, std::vector<std::string> labels,
                  std::vector<bool> oracle, std::size_t baseline = 0, int resamples = 2000,
                  std::uint64_t seed = 20211206);

  std::size_t learners() const { return runs_.size(); }
  int seeds() const { return static_cast<int>(runs_.front().size()); }
  /// Learner l's R at checkpoint c (an index into its checkpoints).
  Estimate AtCheckpoint(std::size_t l, std::size_t c) const;
  /// Learner l's R at the checkpoint after `tasks` tasks (no number if it has none).
  Estimate AtTasks(std::size_t l, int tasks) const;
  /// Learner l's R_j at the last checkpoint (new-task refinement, j ≥ 1; R_1 is its R):
  /// no number where a seed has no R_j.
  Estimate Refined(std::size_t l, std::size_t j) const;
  /// Learner l's R within `budget` learning runs (no number where a seed had not spent so
  /// little).
  Estimate WithinBudget(std::size_t l, double budget) const;
  /// R_a / R_b and P(a > b), each learner within `budget` learning runs (an oracle at its
  /// last checkpoint; no budget: both at their last), and the ratio on every resample.
  Estimate RatioWithin(std::size_t a, std::size_t b, std::optional<double> budget) const;
  Estimate ImprovementWithin(std::size_t a, std::size_t b, std::optional<double> budget) const;
  /// R_J of a over R_J of b (b's R for an oracle, whose refinement is its own) at the last
  /// checkpoints.
  Estimate RefinedRatio(std::size_t a, std::size_t j, std::size_t b) const;
  std::vector<double> RatioDistributionWithin(std::size_t a, std::size_t b,
                                              std::optional<double> budget) const;

  /// The pairs' CSV file (comparison_pairs.csv) in out_dir; returns its Markdown table.
  std::string WritePairs(const std::string& out_dir, const std::vector<double>& budgets,
                         const std::string& file = "comparison_pairs.csv") const;
  /// comparison_profile.csv and comparison_profile.png in out_dir.
  void WriteProfile(const std::string& out_dir, const std::string& title,
                    const std::vector<std::string>& colors) const;
  /// What the seeds allow: a warning with fewer than five, else empty.
  std::string SeedsNote() const;

 private:
  /// Learner l's cells at checkpoint_of_seed[s] of each seed s (−1: none, NaN), with ‖Y‖
  /// after run j of the refinement (j = 1: the feedforward's own).
  HeldoutCells Cells(std::size_t l, const std::vector<int>& checkpoint_of_seed,
                     std::size_t j = 1) const;
  HeldoutCells CellsWithin(std::size_t l, std::optional<double> budget) const;
  std::vector<int> LastCheckpoints(std::size_t l) const;
  std::vector<int> WithinBudgetCheckpoints(std::size_t l, double budget) const;

  std::vector<std::vector<const RunResult*>> runs_;
  std::vector<std::string> labels_;
  std::vector<bool> oracle_;
  std::size_t baseline_ = 0;
  int tasks_ = 0;
  PairedBootstrap boot_;
};

}  // namespace taskff
