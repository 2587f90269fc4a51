#include "src/experiments/report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "learners/registry.h"
#include "src/experiments/comparison_stats.h"
#include "src/experiments/report_motion.h"
#include "src/experiments/run_folder.h"
#include "src/experiments/run_plots.h"
#include "src/experiments/run_result.h"
#include "src/experiments/runs_plot.h"
#include "src/experiments/sweep.h"
#include "src/io/csv.h"
#include "src/io/files.h"
#include "src/io/output_folder.h"
#include "src/io/plot.h"
#include "src/io/text.h"
#include "src/plants/trajectory.h"

namespace taskff {

namespace {

struct LoadedRun {
  ReportRun run;
  RunResult result;
  std::vector<std::string> tasks;  // curve.csv's task columns per row, as written
};

// The task columns (p1 … pn) of every row of DIR/curve.csv, as text (checked against the
// run's seal, and whole).
std::vector<std::string> CurveTasks(const std::string& dir) {
  const CsvTable curve = ParseCsv(ReadRunFile(dir, "curve.csv"), "'" + dir + "/curve.csv'");
  std::vector<std::size_t> p_columns;
  for (std::size_t i = 0; i < curve.header.size(); ++i) {
    const std::string& h = curve.header[i];
    if (h.size() > 1 && h[0] == 'p' && std::isdigit(static_cast<unsigned char>(h[1])))
      p_columns.push_back(i);
  }
  std::vector<std::string> tasks;
  for (const std::vector<std::string>& row : curve.rows) {
    std::string p;
    for (const std::size_t i : p_columns) p += row[i] + ",";
    tasks.push_back(p);
  }
  return tasks;
}

// Refuses runs that are not of the same plant, task sequence and held-out set.
void CheckSameTasks(const std::vector<LoadedRun>& runs) {
  const LoadedRun& a = runs[0];
  for (std::size_t r = 1; r < runs.size(); ++r) {
    const LoadedRun& b = runs[r];
    const std::string both = "'" + a.run.label + "' and '" + b.run.label + "'";
    const auto differ = [&](const char* what, const Json& x, const Json& y) {
      if (x != y)
        throw std::invalid_argument("runs " + both + " differ in " + what + " (" + x.dump() +
                                    " against " + y.dump() + "): not the same tasks");
    };
    differ("the plant", a.result.summary.at("scene").at("plant"),
           b.result.summary.at("scene").at("plant"));
    differ("the held-out set", a.result.summary.at("heldout").at("seed"),
           b.result.summary.at("heldout").at("seed"));
    differ("the held-out count", a.result.summary.at("heldout").at("count"),
           b.result.summary.at("heldout").at("count"));
    differ("the mean held-out ‖Y(U = 0)‖", a.result.checkpoints.front().mean_y0,
           b.result.checkpoints.front().mean_y0);
    const std::size_t n =
        a.run.own_sequence && b.run.own_sequence ? 0 : std::min(a.tasks.size(), b.tasks.size());
    for (std::size_t k = 0; k < n; ++k) {
      if (a.tasks[k] != b.tasks[k])
        throw std::invalid_argument("runs " + both + " differ at task " + std::to_string(k + 1) +
                                    " (" + a.tasks[k] + " against " + b.tasks[k] +
                                    "): not the same task sequence");
    }
  }
}

std::vector<LoadedRun> LoadRuns(const std::vector<ReportRun>& runs) {
  if (runs.size() < 2 || runs.size() > 8)
    throw std::invalid_argument("a report compares 2 to 8 runs, got " +
                                std::to_string(runs.size()));
  std::vector<LoadedRun> loaded;
  std::set<std::string> labels;
  for (const ReportRun& run : runs) {
    if (!labels.insert(run.label).second)
      throw std::invalid_argument("the label '" + run.label + "' is given twice");
    loaded.push_back({run, LoadRunResult(run.dir), CurveTasks(run.dir)});
    if (loaded.back().result.checkpoints.empty())
      throw std::invalid_argument("run '" + run.dir + "' has no held-out checkpoint");
  }
  CheckSameTasks(loaded);
  return loaded;
}

// The online reduction: mean ‖Y‖ of the first 10 tasks over that of the last 50.
double OnlineReduction(const RunResult& r) {
  const Json& online = r.summary.at("online");
  return online.at("mean_norm_y_first10").get<double>() /
         online.at("mean_norm_y_last50").get<double>();
}

// Each run's held-out R against the learning runs it had spent (runs_plot.h).
std::vector<RunsSeries> Series(const std::vector<LoadedRun>& runs) {
  std::vector<RunsSeries> series;
  for (const LoadedRun& r : runs) {
    RunsSeries s{r.run.label, {}, false, {}, SeriesColor(series.size() + 1)};
    for (const Checkpoint& c : r.result.checkpoints)
      s.points.emplace_back(static_cast<double>(c.runs.total()), RankedR(c.reduction));
    for (const double rj : r.result.checkpoints.back().refinement)
      s.refinement.push_back(RankedR(rj));
    try {
      s.oracle = TraitsOfLearner(r.result.summary.value("learner", "")).oracle;
    } catch (const std::invalid_argument&) {  // a learner this program does not know
    }
    series.push_back(std::move(s));
  }
  return series;
}

// One row per checkpoint of any run, in Markdown and CSV; a run without that checkpoint
// shows its last value (marked †) past its end and "—" inside it. True if any is carried.
bool WriteCheckpointRows(const std::vector<LoadedRun>& runs, const ComparisonStats& stats,
                         std::ostream& md, std::ostream& csv) {
  std::set<int> at;
  for (const LoadedRun& r : runs)
    for (const Checkpoint& c : r.result.checkpoints) at.insert(c.tasks);
  bool any_carried = false;
  const auto bounds = [](const Estimate& e) {
    return "," + (e.has_value() ? RField(RankedR(e.lo)) : "") + "," +
           (e.has_value() ? RField(RankedR(e.hi)) : "");
  };
  for (int tasks : at) {
    md << "| " << tasks << " |";
    csv << tasks;
    for (std::size_t l = 0; l < runs.size(); ++l) {
      const std::vector<Checkpoint>& cs = runs[l].result.checkpoints;
      const auto it =
          std::find_if(cs.begin(), cs.end(), [&](const Checkpoint& c) { return c.tasks == tasks; });
      if (it != cs.end()) {
        const Estimate e = stats.AtTasks(l, tasks);
        md << " " << IntervalCell(e) << " |";
        csv << "," << RField(RankedR(it->reduction)) << ",0" << bounds(e);
      } else if (tasks > cs.back().tasks) {
        const Estimate e = stats.AtCheckpoint(l, cs.size() - 1);
        md << " " << IntervalCell(e) << " † |";
        csv << "," << RField(RankedR(cs.back().reduction)) << ",1" << bounds(e);
        any_carried = true;
      } else {
        md << " — |";
        csv << ",,0,,";
      }
    }
    md << "\n";
    csv << "\n";
  }
  return any_carried;
}

// The rows after the checkpoints: the online reduction, the learning runs, the refinement's
// R_j, the time.
void WriteRunRows(const std::vector<LoadedRun>& runs, const ComparisonStats& stats,
                  std::ostream& md) {
  md << "| online ‖Y‖, first 10 / last 50 tasks (with the excitation) |";
  for (const LoadedRun& r : runs) md << " " << FormatFixed(OnlineReduction(r.result), 2) << " |";
  md << "\n| learning runs (online + probe + offline) |";
  for (const LoadedRun& r : runs)
    md << " " << FormatCount(static_cast<double>(r.result.plant_runs.learning.total())) << " |";
  std::size_t refined = 0;
  for (const LoadedRun& r : runs)
    refined = std::max(refined, r.result.checkpoints.back().refinement.size());
  for (std::size_t j = 2; j <= refined; ++j) {
    md << "\n| R_" << j << ": " << j << " runs per new task (refinement) |";
    for (std::size_t l = 0; l < runs.size(); ++l)
      md << " " << IntervalCell(stats.Refined(l, j)) << " |";
  }
  md << "\n| time (s) |";
  for (const LoadedRun& r : runs)
    md << " " << FormatFixed(r.result.timing.at("total_s").get<double>(), 1) << " |";
  md << "\n";
}

// One seed a run: the statistics over its held-out tasks.
ComparisonStats RunStats(const std::vector<LoadedRun>& runs,
                         const std::vector<RunsSeries>& series) {
  std::vector<std::vector<const RunResult*>> one_seed;
  std::vector<std::string> labels;
  std::vector<bool> oracle;
  for (std::size_t l = 0; l < runs.size(); ++l) {
    one_seed.push_back({&runs[l].result});
    labels.push_back(runs[l].run.label);
    oracle.push_back(series[l].oracle);
  }
  return ComparisonStats(one_seed, labels, oracle);
}

// The table: main_table.md (the checkpoints, the runs, R within budgets, the pairs) and
// main_table.csv.
void WriteTable(const std::string& dir, const std::vector<LoadedRun>& runs, std::string* markdown) {
  const std::vector<RunsSeries> series = Series(runs);
  const ComparisonStats stats = RunStats(runs, series);
  std::ostringstream md, csv;
  md << "R of each run on the shared held-out set, with a 95 % interval over its held-out tasks "
        "(one seed per run: the interval does not cover the variation between seeds; "
        "docs/statistics.md).\n\n| tasks |";
  csv << "tasks";
  for (const LoadedRun& r : runs) {
    md << " R " << r.run.label << " (" << r.result.summary.value("name", "") << ") |";
    csv << ",R_" << r.run.label << ",carried_" << r.run.label << ",R_lo_" << r.run.label << ",R_hi_"
        << r.run.label;
  }
  md << "\n|---|";
  for (std::size_t i = 0; i < runs.size(); ++i) md << "---|";
  md << "\n";
  csv << "\n";
  const bool any_carried = WriteCheckpointRows(runs, stats, md, csv);
  WriteRunRows(runs, stats, md);
  if (any_carried) md << "\n† a shorter run's last value, carried (it ran no more tasks)\n";
  md << "\nHeld-out R [95 % over held-out tasks] within a budget of learning runs (each run's "
        "last checkpoint within it):\n\n"
     << BudgetTable(series, [&](std::size_t l, double budget) {
          return IntervalCell(stats.WithinBudget(l, budget));
        });
  md << "\nPaired differences on the same held-out tasks (resampled together; one seed each): the "
        "ratio of the runs' R and the probability that a does better than b on a held-out task, "
        "P(a > b), with 95 % intervals; **not resolved** where the ratio's interval includes 1; a "
        "budget that changes nothing for a pair is left out (pairs.csv has every one):\n\n"
     << stats.WritePairs(dir, RunBudgets(series), "pairs.csv");
  *markdown = md.str();
  WriteFileDurably(dir + "/main_table.md", *markdown);
  WriteFileDurably(dir + "/main_table.csv", csv.str());
}

// learning_curves.csv (k, online ‖Y‖ per run) and heldout_curves.csv (tasks, held-out mean
// ‖Y‖ per run), and their plot.
void WriteCurves(const std::string& dir, const std::vector<LoadedRun>& runs) {
  std::size_t longest = 0;
  for (const LoadedRun& r : runs) longest = std::max(longest, r.result.online_norm_y.size());
  std::ostringstream online, heldout;
  online << "k";
  heldout << "tasks";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    online << ",norm_y_" << i + 1;
    heldout << ",tasks_" << i + 1 << ",mean_norm_y_" << i + 1;
  }
  online << "\n";
  heldout << "\n";
  for (std::size_t k = 0; k < longest; ++k) {
    online << k + 1;
    for (const LoadedRun& r : runs)
      online << ","
             << (k < r.result.online_norm_y.size() ? FormatDouble(r.result.online_norm_y[k]) : "");
    online << "\n";
  }
  std::size_t most = 0;
  for (const LoadedRun& r : runs) most = std::max(most, r.result.checkpoints.size());
  for (std::size_t c = 0; c < most; ++c) {
    heldout << c;
    for (const LoadedRun& r : runs) {
      const auto& cs = r.result.checkpoints;
      heldout << ","
              << (c < cs.size() ? std::to_string(cs[c].tasks) + "," + FormatDouble(cs[c].mean_y)
                                : ",");
    }
    heldout << "\n";
  }
  WriteFileDurably(dir + "/learning_curves.csv", online.str());
  WriteFileDurably(dir + "/heldout_curves.csv", heldout.str());
  std::ostringstream gp;
  gp << "set title 'learning curves: the same tasks, the same held-out set'\n"
     << "set xlabel 'task k'\nset ylabel '‖Y‖'\nset logscale y\nset grid\nset key below "
        "horizontal\n"
     << "set datafile separator ','\nset datafile missing ''\nplot ";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string label = runs[i].run.label;
    gp << (i ? ", " : "") << "'learning_curves.csv' every ::1 using 1:" << i + 2
       << " with points pt 7 ps 0.3 lc " << SeriesColor(i + 1) << " title "
       << GnuplotQuote(label + ": online ‖Y(k)‖") << ", 'heldout_curves.csv' every ::1 using "
       << 2 * i + 2 << ":" << 2 * i + 3 << " with linespoints lw 3 pt 5 lc " << SeriesColor(i + 1)
       << " title " << GnuplotQuote(label + ": held-out mean ‖Y‖");
  }
  gp << ", 'heldout_curves.csv' every ::1::1 using 2:("
     << FormatDouble(runs[0].result.checkpoints.front().mean_y0)
     << ") with lines dt 2 lc 0 notitle\n";
  Plot(dir, "learning_curves", gp.str(), 1000, 600);
}

}  // namespace

ReportRun ParseReportRun(const std::string& text) {
  const std::size_t eq = text.find('=');
  const std::string label = eq == std::string::npos ? "" : text.substr(0, eq);
  const bool ok =
      !label.empty() && label.size() <= 40 && std::all_of(label.begin(), label.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      });
  if (!ok || eq + 1 >= text.size())
    throw std::invalid_argument(
        "a run is LABEL=DIR with a label of 1 to 40 letters, digits, '_', '-' or '.', got '" +
        text + "'");
  return {label, text.substr(eq + 1)};
}

std::vector<std::string> ReportFileNames() {
  std::vector<std::string> names = {"main_table.md",      "main_table.csv", "learning_curves.csv",
                                    "heldout_curves.csv", "runs_plot.csv",  "test_motion.csv",
                                    "motion_strip.png",   "pairs.csv"};
  for (const char* plot : {"learning_curves", "runs_plot", "test_motion"}) {
    for (const std::string& f : PlotFiles(plot)) names.push_back(f);
  }
  return names;
}

std::string WriteRunsReport(const std::string& out_dir, const std::vector<ReportRun>& runs,
                            const std::function<void(OutputFolder&)>& extra_files) {
  std::vector<std::string> inputs;
  for (const ReportRun& run : runs) inputs.push_back(run.dir);
  RefuseOutputOverInputs("report", out_dir, inputs);
  const std::vector<LoadedRun> loaded = LoadRuns(runs);
  OutputFolder folder(out_dir, OutputKind::kReport);  // one writer, and only a report's folder
  folder.Clear();                                     // an earlier report's files, only those
  folder.Own(ReportFileNames());
  std::string markdown;
  WriteTable(out_dir, loaded, &markdown);
  WriteCurves(out_dir, loaded);
  PlotReductionAgainstRuns(out_dir, "runs_plot",
                           "held-out R against the learning runs spent: the same tasks, the same "
                           "held-out set",
                           Series(loaded));
  std::vector<std::string> labels, dirs;
  for (const LoadedRun& r : loaded) {
    labels.push_back(r.run.label);
    dirs.push_back(r.run.dir);
  }
  WriteReportTestMotion(out_dir, labels, dirs);
  if (extra_files) extra_files(folder);
  folder.Seal();
  return markdown;
}

std::vector<ReportRun> ComparisonMedianRuns(const std::string& dir, std::string* chosen) {
  const SweepPlan plan = ReadSweepPlan(dir);
  std::vector<ReportRun> runs;
  for (const std::string& label : plan.learners) {
    std::vector<std::pair<double, const SweepCell*>> by_r;  // final R (ranked), cell
    for (const SweepCell& cell : plan.cells) {
      if (cell.learner != label) continue;
      const RunResult r = LoadRunResult(CellDir(dir, cell));
      by_r.push_back({RankedR(r.checkpoints.back().reduction), &cell});
    }
    if (by_r.empty()) continue;
    std::stable_sort(by_r.begin(), by_r.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    const auto& [r, cell] = by_r[(by_r.size() - 1) / 2];
    runs.push_back({label, CellDir(dir, *cell), true});
    if (chosen)
      *chosen += "  " + label + ": seed " + std::to_string(cell->seed) +
                 " (R = " + RCell(r, 3, &FormatSignificant) + ", the median of " +
                 std::to_string(by_r.size()) + " seeds)\n";
  }
  return runs;
}

}  // namespace taskff
