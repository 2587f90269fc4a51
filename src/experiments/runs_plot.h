// What each result cost (SPEC §9): held-out R against the learning runs spent, the second
// axis of every comparison. One plot and one table for a report of runs and for a
// comparison of learners (their medians over seeds).
//
// The plot has the learning runs on a logarithmic x axis: a learner is a line through its
// checkpoints (a learner that does all its work offline, best_fit, is a point at its
// cost: its checkpoints differ by the few online runs only), an oracle (the per-task
// ceiling, whose runs are made while it is evaluated) a horizontal line at its R.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace taskff {

struct RunsSeries {
  std::string label;
  std::vector<std::pair<double, double>> points;     // (learning runs, R) per checkpoint
  bool oracle = false;                               // drawn as a line at the last R
  std::vector<std::pair<double, double>> band = {};  // (lo, hi) per point, as a band; or none
  std::string color = {};               // a gnuplot colour ("rgb '#1b9e77'"); or the cycle's
  std::vector<double> refinement = {};  // R_1 … R_J of the new-task refinement; or none
};

/// name.csv (label index, runs, R) and name.png in dir, titled `title`.
void PlotReductionAgainstRuns(const std::string& dir, const std::string& name,
                              const std::string& title, const std::vector<RunsSeries>& series);

/// The budgets of the budget table: 100, 300, 1000, 3000, 10 000, … up to the first at or
/// above the most any series spent.
std::vector<double> RunBudgets(const std::vector<RunsSeries>& series);

/// R of a series at its last checkpoint within `budget` learning runs (NaN if none; an
/// oracle's R at any budget).
double ReductionWithin(const RunsSeries& series, double budget);

/// The Markdown table "held-out R within a budget of learning runs": a row per budget, a
/// column per series ("—" where a series had not spent so little; an oracle marked ‡ and
/// explained below the table).
std::string BudgetTable(const std::vector<RunsSeries>& series);
/// The same table with each cell given by cell(index of the series, budget) (a
/// comparison's: R with its interval).
std::string BudgetTable(const std::vector<RunsSeries>& series,
                        const std::function<std::string(std::size_t, double)>& cell);

}  // namespace taskff
