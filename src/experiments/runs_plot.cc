#include "src/experiments/runs_plot.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "src/experiments/results.h"
#include "src/io/files.h"
#include "src/io/plot.h"
#include "src/io/text.h"

namespace taskff {

void PlotReductionAgainstRuns(const std::string& dir, const std::string& name,
                              const std::string& title, const std::vector<RunsSeries>& series) {
  std::ostringstream csv, gp;
  csv << "series,learning_runs,reduction\n";
  gp << "set title " << GnuplotQuote(title) << " noenhanced\n"
     << "set xlabel 'learning runs (online + probe + offline), log scale'\n"
     << "set ylabel 'held-out R'\nset logscale x\nset grid\nset key below horizontal noenhanced\n";
  int drawn = 0;
  double lowest = INFINITY;
  for (const RunsSeries& s : series)
    for (const auto& [runs, r] : s.points)
      if (runs > 0) lowest = std::min(lowest, runs);
  if (!std::isfinite(lowest)) return;  // nothing spent: nothing to draw on a log axis
  for (std::size_t i = 0; i < series.size(); ++i) {
    const RunsSeries& s = series[i];
    if (s.points.empty() || (s.oracle && s.points.back().second == kDivergedR)) continue;
    gp << (drawn++ ? ", " : "plot ");
    if (s.oracle) {
      gp << FormatDouble(s.points.back().second) << " with lines dt 2 lw 2 lc " << i + 1
         << " title " << GnuplotQuote(s.label + " (oracle: each task on its own)");
      continue;
    }
    for (const auto& [runs, r] : s.points) {
      if (runs > 0) csv << i << "," << FormatDouble(runs) << "," << RField(r) << "\n";
    }
    gp << GnuplotQuote(name + ".csv") << " every ::1 using ($1 == " << i << " ? $2 : 1/0):3"
       << " with linespoints lw 2 pt 7 lc " << i + 1 << " title " << GnuplotQuote(s.label);
  }
  gp << "\n";
  WriteFileDurably(dir + "/" + name + ".csv", csv.str());
  if (drawn > 0) Plot(dir, name, gp.str(), 1000, 600);  // every series diverged: no picture
}

std::vector<double> RunBudgets(const std::vector<RunsSeries>& series) {
  double most = 0;
  for (const RunsSeries& s : series)
    if (!s.oracle)
      for (const auto& point : s.points) most = std::max(most, point.first);
  std::vector<double> budgets;
  for (double b = 100; budgets.empty() || budgets.back() < most;
       b *= (budgets.size() % 2 ? 3 : 10.0 / 3))
    budgets.push_back(std::round(b));
  return budgets;
}

double ReductionWithin(const RunsSeries& series, double budget) {
  if (series.oracle) return series.points.empty() ? NAN : series.points.back().second;
  double r = NAN;
  for (const auto& [runs, value] : series.points)
    if (runs <= budget) r = value;
  return r;
}

std::string BudgetTable(const std::vector<RunsSeries>& series) {
  std::ostringstream md;
  md << "| learning runs at most |";
  bool oracle = false;
  for (const RunsSeries& s : series) {
    md << " R " << s.label << (s.oracle ? " ‡" : "") << " |";
    oracle = oracle || s.oracle;
  }
  md << "\n|---|";
  for (std::size_t i = 0; i < series.size(); ++i) md << "---|";
  md << "\n";
  for (double budget : RunBudgets(series)) {
    md << "| " << FormatCount(budget) << " |";
    for (const RunsSeries& s : series) md << " " << RCell(ReductionWithin(s, budget), 2) << " |";
    md << "\n";
  }
  if (oracle)
    md << "\n‡ an oracle, not a learner: each held-out task solved on its own, its runs made "
          "while it is evaluated; the same R at every budget\n";
  return md.str();
}

}  // namespace taskff
