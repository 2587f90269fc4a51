// Interval estimates for comparisons of learners over seeds and held-out tasks (SPEC §6's
// R; the scheme after Agarwal et al., NeurIPS 2021, "Deep RL at the edge of the
// statistical precipice"; docs/statistics.md).
//
// The data of one learner at one checkpoint are cells: per seed s and held-out task i,
// ‖Y‖ with no feedforward (y0) and with the learner's (y; +∞ for a diverged task). Seed
// s's reduction is R_s = Σ_i y0_si / Σ_i y_si (SPEC §6), the learner's R the median over
// seeds of R_s (a diverged R_s is 0: below every number, as the tables rank it).
//
// The bootstrap, crossed and paired: every seed of a comparison is evaluated on the same
// held-out set, so seeds and tasks are crossed factors, and a resample draws S seeds and N
// tasks, each with replacement and independently (Owen's pigeonhole bootstrap, 2007), the
// same N tasks for every drawn seed; the statistic is computed on the drawn cells. (Drawing
// tasks afresh within each seed, as for nested data, would average the held-out set's own
// error over the seeds: on crossed data its intervals covered 75 % instead of 95 %.) A
// crossed bootstrap counts the cells' own variation twice, so it errs on the wide side.
// The draws come from one seeded stream and depend only on S, N, the
// number of resamples and the seed, so every learner of a comparison is resampled with
// the same seeds and tasks (differences are paired) and the same data give the same
// numbers on every machine. A 95 % interval is the 2.5th and 97.5th percentiles of the
// statistic over the resamples (linear interpolation between order statistics, numpy's
// default), the point estimate the statistic of the data themselves.
//
// Pairs: the ratio R_a / R_b, and the probability of improvement P(a > b): over the cells
// (s, i), 1 where a's own reduction y0/y exceeds b's, ½ where they are equal, 0 else,
// averaged — the chance that a does better than b on a random seed and held-out task.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace taskff {

/// One learner's cells at one checkpoint: seeds × held-out tasks.
struct HeldoutCells {
  Eigen::MatrixXd y0;  // ‖Y‖ at U = 0
  Eigen::MatrixXd y;   // ‖Y‖ with the learner's feedforward (+∞: diverged)
};

/// A point estimate with its 95 % interval. When no number can be given (a missing cell,
/// a statistic undefined on some resamples), value, lo and hi are NaN and note says why;
/// a note may also qualify a number (one seed, fewer than five).
struct Estimate {
  double value = 0, lo = 0, hi = 0;
  std::string note;
  bool has_value() const { return value == value; }
  /// The interval contains x (lo ≤ x ≤ hi).
  bool Contains(double x) const { return lo <= x && x <= hi; }
};

class PairedBootstrap {
 public:
  /// Resamples of S seeds × N tasks. Throws std::invalid_argument for S or N < 1, fewer
  /// than 100 or more than 1 000 000 resamples, or more than 10⁸ cells drawn in all.
  PairedBootstrap(int seeds, int tasks, int resamples = 2000, std::uint64_t seed = 20211206);

  int seeds() const { return seeds_; }
  int tasks() const { return tasks_; }
  int resamples() const { return resamples_; }

  /// The median over seeds of R_s (0 for a diverged R_s).
  Estimate Reduction(const HeldoutCells& a) const;
  /// R_a / R_b, both medians over the same drawn seeds and tasks.
  Estimate Ratio(const HeldoutCells& a, const HeldoutCells& b) const;
  /// P(a > b) over the drawn cells.
  Estimate ProbabilityOfImprovement(const HeldoutCells& a, const HeldoutCells& b) const;

  /// The statistic of Reduction on every resample, in draw order (for checks against
  /// other tools).
  std::vector<double> ReductionDistribution(const HeldoutCells& a) const;
  /// The statistic of Ratio on every resample, in draw order (for aggregates over
  /// comparisons: the bench's fraction of the ceiling over arms).
  std::vector<double> RatioDistribution(const HeldoutCells& a, const HeldoutCells& b) const;
  /// The drawn (seed, task) index pairs of resample r (0-based), seed by seed (every drawn
  /// seed with the resample's same N tasks): what every statistic sees.
  std::vector<std::pair<int, int>> Draws(int r) const;

 private:
  // Calls f(r, draw j, seed index of draw j, the task indices of resample r) for every draw.
  template <typename F>
  void ForEachDraw(F&& f) const;
  void Check(const HeldoutCells& c, const char* which) const;

  int seeds_, tasks_, resamples_;
  std::uint64_t seed_;
};

/// The 95 % percentile interval of values (sorted in place; NaN-free).
void PercentileInterval(std::vector<double>* values, double* lo, double* hi);

/// The fraction of cells whose own reduction y0/y exceeds each τ (a diverged cell's is
/// 0): a performance profile.
std::vector<double> PerformanceProfile(const HeldoutCells& a, const std::vector<double>& taus);

/// τ from lo to hi, `count` points equally spaced in log τ (count ≥ 2, 0 < lo < hi).
std::vector<double> LogGrid(double lo, double hi, int count);

}  // namespace taskff
