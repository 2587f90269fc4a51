#include "src/experiments/comparison_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "src/io/csv.h"
#include "src/io/plot.h"
#include "src/io/text.h"

namespace taskff {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The held-out tasks every run of the comparison has (they share the set).
int HeldoutTasks(const std::vector<std::vector<const RunResult*>>& runs) {
  if (runs.empty() || runs.front().empty()) throw std::invalid_argument("comparison: no runs");
  const std::size_t n = runs.front().front()->checkpoints.front().norm_y.size();
  for (const auto& by_seed : runs)
    for (const RunResult* r : by_seed)
      for (const Checkpoint& cp : r->checkpoints)
        if (cp.norm_y.size() != n || cp.norm_y0.size() != n)
          throw std::invalid_argument("comparison: the runs' held-out sets differ in size");
  if (n == 0) throw std::invalid_argument("comparison: the runs have no held-out tasks");
  return static_cast<int>(n);
}

std::string Number(double x, int digits) {
  if (std::isnan(x)) return "—";
  if (x <= 0 || (std::isinf(x) && x < 0)) return "diverged";
  return FormatSignificant(x, digits);
}

}  // namespace

std::string Resolved(const Estimate& ratio) {
  if (!ratio.has_value()) return "no number";
  if (ratio.lo > 1) return "a better";
  if (ratio.hi < 1) return "b better";
  return "not resolved";
}

std::string IntervalCell(const Estimate& e, int digits) {
  if (!e.has_value()) return "—";
  if (e.value <= 0 && e.hi <= 0) return "diverged";  // and every resample
  return Number(e.value, digits) + " [" + Number(e.lo, digits) + ", " + Number(e.hi, digits) + "]";
}

ComparisonStats::ComparisonStats(std::vector<std::vector<const RunResult*>> runs,
                                 std::vector<std::string> labels, std::vector<bool> oracle,
                                 std::size_t baseline, int resamples, std::uint64_t seed)
    : runs_(std::move(runs)),
      labels_(std::move(labels)),
      oracle_(std::move(oracle)),
      baseline_(baseline),
      tasks_(HeldoutTasks(runs_)),
      boot_(static_cast<int>(runs_.front().size()), tasks_, resamples, seed) {
  if (baseline_ >= runs_.size())
    throw std::invalid_argument("ComparisonStats: baseline " + std::to_string(baseline_) +
                                " is not one of the " + std::to_string(runs_.size()) + " learners");
}

HeldoutCells ComparisonStats::Cells(std::size_t l, const std::vector<int>& checkpoint_of_seed,
                                    std::size_t j) const {
  const int s_count = seeds();
  HeldoutCells c{Eigen::MatrixXd::Constant(s_count, tasks_, kNaN),
                 Eigen::MatrixXd::Constant(s_count, tasks_, kNaN)};
  for (int s = 0; s < s_count; ++s) {
    const int k = checkpoint_of_seed[static_cast<std::size_t>(s)];
    if (k < 0) continue;  // no checkpoint: NaN, no number
    const Checkpoint& cp =
        runs_[l][static_cast<std::size_t>(s)]->checkpoints[static_cast<std::size_t>(k)];
    if (j >= 2 && cp.refined_norm_y.size() < j - 1) continue;  // no R_j: NaN, no number
    const std::vector<double>& y = j >= 2 ? cp.refined_norm_y[j - 2] : cp.norm_y;
    for (int t = 0; t < tasks_; ++t) {
      c.y0(s, t) = cp.norm_y0[static_cast<std::size_t>(t)];
      c.y(s, t) = y[static_cast<std::size_t>(t)];
    }
  }
  return c;
}

std::vector<int> ComparisonStats::LastCheckpoints(std::size_t l) const {
  std::vector<int> k;
  for (const RunResult* r : runs_[l]) k.push_back(static_cast<int>(r->checkpoints.size()) - 1);
  return k;
}

std::vector<int> ComparisonStats::WithinBudgetCheckpoints(std::size_t l, double budget) const {
  if (oracle_[l]) return LastCheckpoints(l);
  std::vector<int> k;
  for (const RunResult* r : runs_[l]) {
    int last = -1;
    for (std::size_t c = 0; c < r->checkpoints.size(); ++c)
      if (static_cast<double>(r->checkpoints[c].runs.total()) <= budget) last = static_cast<int>(c);
    k.push_back(last);
  }
  return k;
}

Estimate ComparisonStats::AtCheckpoint(std::size_t l, std::size_t c) const {
  return boot_.Reduction(
      Cells(l, std::vector<int>(static_cast<std::size_t>(seeds()), static_cast<int>(c))));
}

Estimate ComparisonStats::AtTasks(std::size_t l, int tasks) const {
  std::vector<int> k;
  for (const RunResult* r : runs_[l]) {
    int found = -1;
    for (std::size_t c = 0; c < r->checkpoints.size(); ++c)
      if (r->checkpoints[c].tasks == tasks) found = static_cast<int>(c);
    k.push_back(found);
  }
  return boot_.Reduction(Cells(l, k));
}

Estimate ComparisonStats::Refined(std::size_t l, std::size_t j) const {
  return boot_.Reduction(Cells(l, LastCheckpoints(l), j));
}

Estimate ComparisonStats::WithinBudget(std::size_t l, double budget) const {
  return boot_.Reduction(Cells(l, WithinBudgetCheckpoints(l, budget)));
}

HeldoutCells ComparisonStats::CellsWithin(std::size_t l, std::optional<double> budget) const {
  return Cells(l, budget ? WithinBudgetCheckpoints(l, *budget) : LastCheckpoints(l));
}

Estimate ComparisonStats::RatioWithin(std::size_t a, std::size_t b,
                                      std::optional<double> budget) const {
  return boot_.Ratio(CellsWithin(a, budget), CellsWithin(b, budget));
}

Estimate ComparisonStats::RefinedRatio(std::size_t a, std::size_t j, std::size_t b) const {
  return boot_.Ratio(Cells(a, LastCheckpoints(a), j),
                     Cells(b, LastCheckpoints(b), oracle_[b] ? 1 : j));
}

Estimate ComparisonStats::ImprovementWithin(std::size_t a, std::size_t b,
                                            std::optional<double> budget) const {
  return boot_.ProbabilityOfImprovement(CellsWithin(a, budget), CellsWithin(b, budget));
}

std::vector<double> ComparisonStats::RatioDistributionWithin(std::size_t a, std::size_t b,
                                                             std::optional<double> budget) const {
  return boot_.RatioDistribution(CellsWithin(a, budget), CellsWithin(b, budget));
}

std::vector<std::pair<std::size_t, std::size_t>> ComparedPairs(std::size_t n,
                                                               std::size_t baseline) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (a, b): a against b
  for (std::size_t a = 0; a < n; ++a) {
    if (n <= 6) {
      for (std::size_t b = 0; b < a; ++b) pairs.emplace_back(a, b);
    } else if (a != baseline) {
      pairs.emplace_back(a, baseline);
    }
  }
  return pairs;
}

std::string ComparisonStats::WritePairs(const std::string& out_dir,
                                        const std::vector<double>& budgets,
                                        const std::string& file) const {
  CsvWriter csv(out_dir + "/" + file, {"a", "b", "at", "ratio", "ratio_lo", "ratio_hi",
                                       "p_improvement", "p_lo", "p_hi", "resolved", "note"});
  std::ostringstream md;
  md << "| a | b | at | R_a / R_b [95 %] | P(a > b) [95 %] | resolved "
        "|\n|---|---|---|---|---|---|\n";
  for (const auto& [a, b] : ComparedPairs(learners(), baseline_)) {
    std::vector<std::pair<std::string, std::pair<HeldoutCells, HeldoutCells>>> at;
    at.push_back({"last checkpoint", {Cells(a, LastCheckpoints(a)), Cells(b, LastCheckpoints(b))}});
    for (const double budget : budgets) {
      at.push_back({"within " + FormatCount(budget) + " learning runs",
                    {Cells(a, WithinBudgetCheckpoints(a, budget)),
                     Cells(b, WithinBudgetCheckpoints(b, budget))}});
    }
    std::string
        previous;  // the pair's last row in the table: a budget that changes nothing is left out
    for (const auto& [where, cells] : at) {
      const Estimate ratio = boot_.Ratio(cells.first, cells.second);
      const Estimate p = boot_.ProbabilityOfImprovement(cells.first, cells.second);
      const std::string resolved = Resolved(ratio);
      std::string note = ratio.note.empty() ? p.note : ratio.note;
      csv.Row({labels_[a], labels_[b], where, FormatDoubleOrEmpty(ratio.value),
               FormatDoubleOrEmpty(ratio.lo), FormatDoubleOrEmpty(ratio.hi),
               FormatDoubleOrEmpty(p.value), FormatDoubleOrEmpty(p.lo), FormatDoubleOrEmpty(p.hi),
               resolved, note});
      if (!ratio.has_value() && !p.has_value()) continue;  // neither had spent so little
      const std::string figures =
          (ratio.has_value()
               ? FormatSignificant(ratio.value, 3) + " [" + FormatSignificant(ratio.lo, 3) + ", " +
                     FormatSignificant(ratio.hi, 3) + "]"
               : "—") +
          " | " +
          (p.has_value() ? FormatFixed(p.value, 2) + " [" + FormatFixed(p.lo, 2) + ", " +
                               FormatFixed(p.hi, 2) + "]"
                         : "—") +
          " | " + (resolved == "not resolved" ? "**not resolved**" : resolved);
      if (figures == previous) continue;
      previous = figures;
      md << "| " << labels_[a] << " | " << labels_[b] << " | " << where << " | " << figures
         << " |\n";
    }
  }
  csv.Close();
  return md.str();
}

void ComparisonStats::WriteProfile(const std::string& out_dir, const std::string& title,
                                   const std::vector<std::string>& colors) const {
  double lo = INFINITY, hi = 0;
  std::vector<HeldoutCells> cells;
  for (std::size_t l = 0; l < learners(); ++l) {
    cells.push_back(Cells(l, LastCheckpoints(l)));
    const HeldoutCells& c = cells.back();
    for (Eigen::Index s = 0; s < c.y.rows(); ++s)
      for (Eigen::Index t = 0; t < c.y.cols(); ++t) {
        const double r = c.y0(s, t) / c.y(s, t);
        if (std::isfinite(r) && r > 0) {
          lo = std::min(lo, r);
          hi = std::max(hi, r);
        }
      }
  }
  if (!(hi > lo)) return;  // nothing to draw: every cell diverged, or one value
  const std::vector<double> taus = LogGrid(lo / 1.5, hi * 1.5, 61);
  std::vector<std::string> header = {"tau"};
  for (const std::string& label : labels_) header.push_back(label);
  CsvWriter csv(out_dir + "/comparison_profile.csv", header);
  std::vector<std::vector<double>> fractions;
  for (const HeldoutCells& c : cells) fractions.push_back(PerformanceProfile(c, taus));
  for (std::size_t i = 0; i < taus.size(); ++i) {
    std::vector<std::string> row = {FormatDouble(taus[i])};
    for (const auto& f : fractions) row.push_back(FormatDouble(f[i]));
    csv.Row(row);
  }
  csv.Close();
  std::ostringstream gp;
  gp << "set title " << GnuplotQuote(title)
     << "\nset xlabel 'τ: a held-out task''s own reduction ‖Y(0)‖ / ‖Y‖ (log)'\n"
        "set ylabel 'fraction of held-out tasks × seeds with reduction > τ'\n"
        "set logscale x\nset yrange [0:1.02]\nset grid\nset key inside right top\n"
        "set datafile separator ','\nplot ";
  for (std::size_t l = 0; l < learners(); ++l) {
    gp << (l ? ", " : "") << "'comparison_profile.csv' every ::1 using 1:" << l + 2
       << " with steps lw 2 lc " << colors[l % colors.size()] << " title "
       << GnuplotQuote(labels_[l]);
  }
  Plot(out_dir, "comparison_profile", gp.str());
}

std::string ComparisonStats::SeedsNote() const { return taskff::SeedsNote(seeds()); }

std::string SeedsNote(int s) {
  if (s >= 5) return "";
  return "**" + std::to_string(s) + (s == 1 ? " seed" : " seeds") +
         ": fewer than five; every interval here is unreliable" +
         (s == 1 ? " (over held-out tasks alone, not over seeds)" : "") + ".**\n\n";
}

}  // namespace taskff
