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
  csv << "series,learning_runs,reduction,reduction_lo,reduction_hi\n";
  gp << "set title " << GnuplotQuote(title) << " noenhanced\n"
     << "set xlabel 'learning runs (online + probe + offline), log scale'\n"
     << "set ylabel 'held-out R'\nset logscale x\nset grid\nset key below horizontal noenhanced\n";
  int drawn = 0;
  double lowest = INFINITY;
  for (const RunsSeries& s : series)
    for (const auto& [runs, r] : s.points)
      if (runs > 0) lowest = std::min(lowest, runs);
  if (!std::isfinite(lowest)) return;  // nothing spent: nothing to draw on a log axis
  int row = 0;                         // rows of the CSV written so far, its header not counted
  bool banded = false;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const RunsSeries& s = series[i];
    if (s.points.empty() || (s.oracle && s.points.back().second == kDivergedR)) continue;
    const std::string color = s.color.empty() ? std::to_string(i + 1) : s.color;
    gp << (drawn++ ? ", " : "plot ");
    if (s.oracle) {
      gp << FormatDouble(s.points.back().second) << " with lines dt 2 lw 2 lc " << color
         << " title " << GnuplotQuote(s.label + " (oracle: each task on its own)");
      continue;
    }
    const int first = row + 1;  // gnuplot's row numbers count the header as 0
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      const auto& [runs, r] = s.points[k];
      if (!(runs > 0)) continue;
      const bool has_band = k < s.band.size();
      csv << i << "," << FormatDouble(runs) << "," << RField(r) << ","
          << (has_band ? RField(s.band[k].first) : "") << ","
          << (has_band ? RField(s.band[k].second) : "") << "\n";
      ++row;
    }
    if (row < first) {  // nothing spent at any point: nothing of it on a log axis
      gp << "1/0 notitle";
      continue;
    }
    const std::string rows = " every ::" + std::to_string(first) + "::" + std::to_string(row);
    if (!s.band.empty()) {
      banded = true;
      gp << GnuplotQuote(name + ".csv") << rows << " using 2:4:5 with filledcurves lc " << color
         << " notitle, ";
    }
    gp << GnuplotQuote(name + ".csv") << rows << " using 2:3 with linespoints lw 2 pt 7 lc "
       << color << " title " << GnuplotQuote(s.label);
  }
  gp << "\n";
  WriteFileDurably(dir + "/" + name + ".csv", csv.str());
  const std::string script =
      (banded ? "set style fill transparent solid 0.15 noborder\n" : "") + gp.str();
  if (drawn > 0) Plot(dir, name, script, 1000, 600);  // every series diverged: no picture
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
  return BudgetTable(series, [&](std::size_t s, double budget) {
    return RCell(ReductionWithin(series[s], budget), 2);
  });
}

std::string BudgetTable(const std::vector<RunsSeries>& series,
                        const std::function<std::string(std::size_t, double)>& cell) {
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
    for (std::size_t s = 0; s < series.size(); ++s) md << " " << cell(s, budget) << " |";
    md << "\n";
  }
  if (oracle)
    md << "\n‡ an oracle, not a learner: each held-out task solved on its own, its runs made "
          "while it is evaluated; the same R at every budget\n";
  return md.str();
}

}  // namespace taskff
