#include "src/experiments/runs_plot.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "src/experiments/run_result.h"
#include "src/io/files.h"
#include "src/io/plot.h"
#include "src/io/text.h"

namespace taskff {

namespace {

std::string ColorOf(const RunsSeries& s, std::size_t i) {
  return s.color.empty() ? std::to_string(i + 1) : s.color;
}

// The axes' ranges: x the data's (not gnuplot's decades), y every point, band and R_J.
// False if nothing was spent (nothing to draw on a log axis).
bool WriteRanges(const std::vector<RunsSeries>& series, std::ostream& gp, double* highest) {
  double lowest = INFINITY;
  *highest = 0;
  for (const RunsSeries& s : series)
    for (const auto& [runs, r] : s.points)
      if (runs > 0) lowest = std::min(lowest, runs), *highest = std::max(*highest, runs);
  if (!std::isfinite(lowest)) return false;
  gp << "set xrange [" << FormatDouble(lowest / 1.5) << ":" << FormatDouble(*highest * 1.5)
     << "]\n";
  double top = 0;
  for (const RunsSeries& s : series) {
    for (const auto& [runs, r] : s.points)
      if (std::isfinite(r)) top = std::max(top, r);
    for (const auto& [lo, hi] : s.band)
      if (std::isfinite(hi)) top = std::max(top, hi);
    if (!s.refinement.empty() && std::isfinite(s.refinement.back()))
      top = std::max(top, s.refinement.back());
  }
  if (top > 0) gp << "set yrange [0:" << FormatDouble(top * 1.08) << "]\n";
  return true;
}

// R_J of the learners that refine: a circle at the last point's cost, and a note.
void WriteRefinementLabels(const std::vector<RunsSeries>& series, double highest,
                           std::ostream& gp) {
  int label = 0;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const RunsSeries& s = series[i];
    if (s.refinement.size() < 2 || s.points.empty() || s.oracle) continue;
    const double rj = s.refinement.back();
    const double runs = s.points.back().first;
    if (!(rj > 0) || !std::isfinite(rj) || !(runs > 0)) continue;
    const std::string color = ColorOf(s, i);
    gp << "set label " << ++label << " "
       << GnuplotQuote("R_" + std::to_string(s.refinement.size()) + " = " +
                       FormatSignificant(rj, 3))
       << " at " << FormatDouble(runs) << ", " << FormatDouble(rj)
       << (runs > highest / 3 ? " right" : " left")  // inside the frame at the right edge
       << " point pt 6 ps 1.6 lc " << color << " offset " << (runs > highest / 3 ? "-1.2" : "1.2")
       << ", 0 tc " << color << "\n";
  }
  if (label > 0) {
    gp << "set label " << ++label
       << " 'circles: R_J, the held-out tasks after J runs each of the new-task refinement' at "
          "graph 0.01, graph 0.97 left font ',9'\n";
  }
}

// Series i's rows of the CSV (from *row on) and its plot: an oracle a line at its R, a
// learner its points and band (none where it spent nothing).
void WriteSeries(const RunsSeries& s, std::size_t i, const std::string& name, int* row,
                 std::ostream& csv, std::ostream& gp, bool* banded) {
  const std::string color = ColorOf(s, i);
  if (s.oracle) {
    gp << FormatDouble(s.points.back().second) << " with lines dt 2 lw 2 lc " << color << " title "
       << GnuplotQuote(s.label + " (oracle: each task on its own)");
    return;
  }
  const int first = *row + 1;  // gnuplot's row numbers count the header as 0
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const auto& [runs, r] = s.points[k];
    if (!(runs > 0)) continue;
    const bool has_band = k < s.band.size();
    csv << i << "," << FormatDouble(runs) << "," << RField(r) << ","
        << (has_band ? RField(s.band[k].first) : "") << ","
        << (has_band ? RField(s.band[k].second) : "") << "\n";
    ++*row;
  }
  if (*row < first) {  // nothing spent at any point: nothing of it on a log axis
    gp << "1/0 notitle";
    return;
  }
  const std::string rows = " every ::" + std::to_string(first) + "::" + std::to_string(*row);
  if (!s.band.empty()) {
    *banded = true;
    gp << GnuplotQuote(name + ".csv") << rows << " using 2:4:5 with filledcurves lc " << color
       << " notitle, ";
  }
  gp << GnuplotQuote(name + ".csv") << rows << " using 2:3 with linespoints lw 2 pt 7 lc " << color
     << " title " << GnuplotQuote(s.label);
}

}  // namespace

void PlotReductionAgainstRuns(const std::string& dir, const std::string& name,
                              const std::string& title, const std::vector<RunsSeries>& series) {
  std::ostringstream csv, gp;
  csv << "series,learning_runs,reduction,reduction_lo,reduction_hi\n";
  gp << "set title " << GnuplotQuote(title) << " noenhanced\n"
     << "set xlabel 'learning runs (online + probe + offline), log scale'\n"
     << "set ylabel 'held-out R'\nset logscale x\nset grid\nset key below horizontal noenhanced\n";
  double highest = 0;
  if (!WriteRanges(series, gp, &highest)) return;
  WriteRefinementLabels(series, highest, gp);
  int drawn = 0, row = 0;  // series drawn; rows of the CSV written, its header not counted
  bool banded = false;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const RunsSeries& s = series[i];
    if (s.points.empty() || (s.oracle && s.points.back().second == kDivergedR)) continue;
    gp << (drawn++ ? ", " : "plot ");
    WriteSeries(s, i, name, &row, csv, gp, &banded);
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
