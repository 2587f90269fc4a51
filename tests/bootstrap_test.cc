// Tests of the comparisons' statistics (src/numerics/bootstrap.h) as statistics are
// tested: the coverage of the intervals over many simulated comparisons of a known
// distribution, a learner against itself, determinism, and the degenerate cases.
#include "src/numerics/bootstrap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "src/numerics/random.h"

namespace taskff {
namespace bootstrap_test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A simulated comparison as a comparison is made, crossed: every seed is evaluated on the
// same held-out set. y0 = 1 on every cell, y = exp(μ + σ_seed z_s + σ_task w_i + σ_cell e_si):
// seeds differ (a learner's run on a seed), tasks differ the same way on every seed (a
// hard task is hard for every run), and each run does a little better or worse on each.
HeldoutCells Simulated(Rng* rng, int seeds, int tasks, double mu, double seed_sd, double task_sd,
                       double cell_sd = 0.3) {
  HeldoutCells c{Eigen::MatrixXd::Ones(seeds, tasks), Eigen::MatrixXd(seeds, tasks)};
  Eigen::VectorXd w(tasks);
  for (int t = 0; t < tasks; ++t) w(t) = rng->Normal();
  for (int s = 0; s < seeds; ++s) {
    const double z = rng->Normal();
    for (int t = 0; t < tasks; ++t)
      c.y(s, t) = std::exp(mu + seed_sd * z + task_sd * w(t) + cell_sd * rng->Normal());
  }
  return c;
}

// The median over seeds of R_s of the population: R_s = N / Σ_i y_si for a seed and a
// held-out set of N tasks drawn afresh; its median, by simulation.
double PopulationMedian(int tasks, double mu, double seed_sd, double task_sd) {
  Rng rng(99);
  std::vector<double> r;
  for (int k = 0; k < 200001; ++k) {
    const HeldoutCells one = Simulated(&rng, 1, tasks, mu, seed_sd, task_sd);
    r.push_back(tasks / one.y.sum());
  }
  std::nth_element(r.begin(), r.begin() + 100000, r.end());
  return r[100000];
}

TEST(Bootstrap, IntervalsOfRCoverTheTrueMedianNearNinetyFivePercent) {
  const int seeds = 10, tasks = 30, trials = 300;
  const double mu = -3, seed_sd = 0.3, task_sd = 0.8;
  const double truth = PopulationMedian(tasks, mu, seed_sd, task_sd);
  Rng rng(7);
  int covered = 0;
  for (int k = 0; k < trials; ++k) {
    const HeldoutCells c = Simulated(&rng, seeds, tasks, mu, seed_sd, task_sd);
    const Estimate e = PairedBootstrap(seeds, tasks, 1000, 1000 + k).Reduction(c);
    covered += e.Contains(truth);
  }
  const double coverage = static_cast<double>(covered) / trials;
  std::printf("R: coverage of the true median %.4g by the 95 %% interval: %.3f (%d trials)\n",
              truth, coverage, trials);
  // Binomial sd at 0.95 over 300 trials: 0.013; the crossed scheme may be a little
  // conservative (the cells' own variation is counted with the seeds' and the tasks').
  EXPECT_GT(coverage, 0.90);
  EXPECT_LE(coverage, 0.995);
}

// b as Simulated, a = b × exp(δ + σ_t w_i + σ_s z_s + σ_c e_si): a's gain varies by task
// (on every seed), by seed and by cell.
std::pair<HeldoutCells, HeldoutCells> SimulatedPair(Rng* rng, int seeds, int tasks, double delta,
                                                    double task_sd, double seed_sd,
                                                    double cell_sd) {
  const HeldoutCells b = Simulated(rng, seeds, tasks, -3, 0.3, 0.8);
  HeldoutCells a = b;
  Eigen::VectorXd w(tasks);
  for (int t = 0; t < tasks; ++t) w(t) = task_sd * rng->Normal();
  for (int s = 0; s < seeds; ++s) {
    const double z = seed_sd * rng->Normal();
    for (int t = 0; t < tasks; ++t)
      a.y(s, t) *= std::exp(delta + w(t) + z + cell_sd * rng->Normal());
  }
  return {a, b};
}

TEST(Bootstrap, IntervalsOfTheProbabilityOfImprovementCoverItsTrueValue) {
  // a's error is b's times exp(δ + σ_t w_i + σ_s z_s + σ_c e_si): a gains more on some
  // tasks (on every seed) and on some seeds; P(a > b) = Φ(−δ/σ), σ² = σ_t² + σ_s² + σ_c².
  const int seeds = 10, tasks = 30, trials = 300;
  const double delta = -0.2, task_sd = 0.3, seed_sd = 0.2, cell_sd = 0.3;
  const double sd = std::sqrt(task_sd * task_sd + seed_sd * seed_sd + cell_sd * cell_sd);
  const double truth = 0.5 * std::erfc(delta / sd / std::sqrt(2.0));
  Rng rng(11);
  int covered = 0;
  for (int k = 0; k < trials; ++k) {
    const auto [a, b] = SimulatedPair(&rng, seeds, tasks, delta, task_sd, seed_sd, cell_sd);
    covered += PairedBootstrap(seeds, tasks, 1000, 5000 + k)
                   .ProbabilityOfImprovement(a, b)
                   .Contains(truth);
  }
  const double coverage = static_cast<double>(covered) / trials;
  std::printf("P(a > b) = %.4f: coverage %.3f (%d trials)\n", truth, coverage, trials);
  EXPECT_GT(coverage, 0.90);
  EXPECT_LE(coverage, 0.995);
}

TEST(Bootstrap, IntervalsOfTheRatioCoverTheRatioOfThePopulationsMedians) {
  const int seeds = 10, tasks = 30, trials = 300;
  const double delta = -0.3, gain_sd = 0.2;
  // The truth: R_a and R_b's medians over fresh seeds and held-out sets, by simulation.
  Rng truth_rng(123);
  std::vector<double> ra, rb;
  for (int k = 0; k < 100001; ++k) {
    const auto [a, b] = SimulatedPair(&truth_rng, 1, tasks, delta, gain_sd, gain_sd, gain_sd);
    ra.push_back(tasks / a.y.sum());
    rb.push_back(tasks / b.y.sum());
  }
  std::nth_element(ra.begin(), ra.begin() + 50000, ra.end());
  std::nth_element(rb.begin(), rb.begin() + 50000, rb.end());
  const double truth = ra[50000] / rb[50000];
  Rng rng(13);
  int covered = 0;
  for (int k = 0; k < trials; ++k) {
    const auto [a, b] = SimulatedPair(&rng, seeds, tasks, delta, gain_sd, gain_sd, gain_sd);
    covered += PairedBootstrap(seeds, tasks, 1000, 9000 + k).Ratio(a, b).Contains(truth);
  }
  const double coverage = static_cast<double>(covered) / trials;
  std::printf("R_a / R_b = %.4f: coverage %.3f (%d trials)\n", truth, coverage, trials);
  EXPECT_GT(coverage, 0.90);
  EXPECT_LE(coverage, 0.995);
}

TEST(Bootstrap, ALearnerAgainstItselfIsAHalfAndARatioOfOneWithNoWidth) {
  Rng rng(3);
  const HeldoutCells a = Simulated(&rng, 6, 20, -2, 0.4, 0.6);
  const PairedBootstrap boot(6, 20, 500);
  const Estimate p = boot.ProbabilityOfImprovement(a, a);
  EXPECT_EQ(p.value, 0.5);
  EXPECT_TRUE(p.Contains(0.5));
  EXPECT_EQ(p.lo, 0.5);
  EXPECT_EQ(p.hi, 0.5);
  const Estimate ratio = boot.Ratio(a, a);
  EXPECT_EQ(ratio.value, 1.0);
  EXPECT_EQ(ratio.lo, 1.0);
  EXPECT_EQ(ratio.hi, 1.0);
  // Two independent draws of one learner: P(a > b) near ½, its interval containing it.
  const HeldoutCells b = Simulated(&rng, 6, 20, -2, 0.4, 0.6);
  const Estimate pb = boot.ProbabilityOfImprovement(a, b);
  EXPECT_LT(pb.lo, pb.hi);
  EXPECT_TRUE(pb.Contains(0.5)) << pb.lo << " " << pb.hi;
}

TEST(Bootstrap, TheSameDataAndSeedGiveTheSameNumbersAndEveryLearnerTheSameDraws) {
  Rng rng(5);
  const HeldoutCells a = Simulated(&rng, 5, 12, -2, 0.4, 0.6);
  const Estimate e1 = PairedBootstrap(5, 12, 400, 17).Reduction(a);
  const Estimate e2 = PairedBootstrap(5, 12, 400, 17).Reduction(a);
  EXPECT_EQ(e1.value, e2.value);
  EXPECT_EQ(e1.lo, e2.lo);
  EXPECT_EQ(e1.hi, e2.hi);
  const Estimate other = PairedBootstrap(5, 12, 400, 18).Reduction(a);
  EXPECT_EQ(other.value, e1.value);  // the point estimate is the data's
  EXPECT_NE(other.lo, e1.lo);
  // The ratio's resamples are the reductions' draws: per resample, R_a / R_b of the same
  // drawn seeds and tasks, recomputed here from Draws().
  const PairedBootstrap boot(5, 12, 400, 17);
  const std::vector<double> dist = boot.ReductionDistribution(a);
  for (int r : {0, 1, 399}) {
    const auto draws = boot.Draws(r);
    ASSERT_EQ(draws.size(), 60u);
    std::vector<double> rs;
    for (int j = 0; j < 5; ++j) {
      double n0 = 0, n1 = 0;
      for (int i = 0; i < 12; ++i) {
        const auto [s, t] = draws[static_cast<std::size_t>(j * 12 + i)];
        n0 += a.y0(s, t);
        n1 += a.y(s, t);
      }
      rs.push_back(n0 / n1);
    }
    std::sort(rs.begin(), rs.end());
    EXPECT_DOUBLE_EQ(dist[static_cast<std::size_t>(r)], rs[2]);
  }
  // And the interval is the 2.5th and 97.5th percentiles of that distribution.
  std::vector<double> sorted = dist;
  double lo, hi;
  PercentileInterval(&sorted, &lo, &hi);
  EXPECT_EQ(lo, e1.lo);
  EXPECT_EQ(hi, e1.hi);
  HeldoutCells better = a;  // a's errors e^0.5 times smaller on every cell, with noise
  for (int s = 0; s < 5; ++s)
    for (int t = 0; t < 12; ++t) better.y(s, t) *= std::exp(-0.5 + 0.2 * rng.Normal());
  const Estimate ratio = boot.Ratio(better, a);
  EXPECT_GT(ratio.lo, 1.0) << ratio.value << " [" << ratio.lo << ", " << ratio.hi << "]";
}

TEST(Bootstrap, DegenerateCasesSaySoInsteadOfANumber) {
  Rng rng(8);
  const HeldoutCells one = Simulated(&rng, 1, 15, -2, 0.0, 0.6);
  const Estimate e = PairedBootstrap(1, 15, 300).Reduction(one);
  EXPECT_TRUE(e.has_value());
  EXPECT_LT(e.lo, e.value);
  EXPECT_NE(e.note.find("one seed"), std::string::npos) << e.note;
  const HeldoutCells three = Simulated(&rng, 3, 15, -2, 0.3, 0.6);
  EXPECT_NE(PairedBootstrap(3, 15, 300).Reduction(three).note.find("fewer than 5 seeds"),
            std::string::npos);
  // Identical values: an interval of no width.
  const HeldoutCells flat{Eigen::MatrixXd::Ones(5, 4), Eigen::MatrixXd::Constant(5, 4, 0.1)};
  const Estimate f = PairedBootstrap(5, 4, 300).Reduction(flat);
  EXPECT_DOUBLE_EQ(f.value, 10.0);
  EXPECT_DOUBLE_EQ(f.lo, 10.0);
  EXPECT_DOUBLE_EQ(f.hi, 10.0);
  EXPECT_TRUE(f.note.empty());
  // A diverged cell: that seed's R is 0 when drawn, and ranks below every number.
  HeldoutCells diverged = flat;
  diverged.y(0, 0) = kInf;
  const PairedBootstrap many(5, 4, 20000);
  const Estimate d = many.Reduction(diverged);
  EXPECT_DOUBLE_EQ(d.value, 10.0);  // four seeds of five at 10
  // The median over five drawn seeds is 0 with three or more draws of seed 0 (5.79 % of
  // resamples) when task 0 is among the resample's four tasks (68.4 %): 3.96 % of them,
  // more than the 2.5 % below the interval.
  const std::vector<double> dist = many.ReductionDistribution(diverged);
  const double zero = static_cast<double>(std::count(dist.begin(), dist.end(), 0.0)) / dist.size();
  EXPECT_NEAR(zero, 0.0579 * 0.6836, 0.0015);  // 3 sd of 20 000 draws
  EXPECT_EQ(d.lo, 0.0);
  EXPECT_EQ(d.hi, 10.0);
  HeldoutCells most = flat;
  for (int s = 0; s < 3; ++s) most.y(s, 1) = kInf;
  EXPECT_EQ(PairedBootstrap(5, 4, 300).Reduction(most).value, 0.0);
  // Both diverged everywhere: their ratio is no number.
  HeldoutCells all = flat;
  all.y.setConstant(kInf);
  const Estimate r = PairedBootstrap(5, 4, 300).Ratio(all, all);
  EXPECT_FALSE(r.has_value());
  EXPECT_EQ(PairedBootstrap(5, 4, 300).ProbabilityOfImprovement(all, all).value, 0.5);
  // A missing cell (NaN): no number, a note.
  HeldoutCells missing = flat;
  missing.y(2, 3) = std::nan("");
  const Estimate m = PairedBootstrap(5, 4, 300).Reduction(missing);
  EXPECT_FALSE(m.has_value());
  EXPECT_NE(m.note.find("NaN"), std::string::npos);
  // Bad sizes and counts are refused, naming them.
  EXPECT_THROW(PairedBootstrap(0, 4), std::invalid_argument);
  EXPECT_THROW(PairedBootstrap(5, 4, 10), std::invalid_argument);
  EXPECT_THROW(PairedBootstrap(1000, 1000, 1000), std::invalid_argument);
  EXPECT_THROW(PairedBootstrap(4, 4, 300).Reduction(flat), std::invalid_argument);
}

TEST(Bootstrap, APerformanceProfileIsTheFractionOfCellsAboveEachTau) {
  HeldoutCells c{Eigen::MatrixXd::Ones(2, 2), Eigen::MatrixXd(2, 2)};
  c.y << 0.5, 0.1, 0.01, kInf;  // own reductions 2, 10, 100, 0 (diverged)
  EXPECT_EQ(PerformanceProfile(c, {1, 5, 50, 200}), (std::vector<double>{0.75, 0.5, 0.25, 0.0}));
  const std::vector<double> grid = LogGrid(1, 100, 3);
  EXPECT_NEAR(grid[1], 10.0, 1e-12);
  EXPECT_THROW(LogGrid(0, 1, 3), std::invalid_argument);
}

}  // namespace
}  // namespace bootstrap_test
}  // namespace taskff
