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
#include "src/experiments/run_folder.h"
#include "src/experiments/run_plots.h"
#include "src/experiments/run_result.h"
#include "src/experiments/runs_plot.h"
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

// Whether a finished run recorded a file (a plant without a test motion records none).
bool RunHas(const std::string& dir, const std::string& name) {
  try {
    ReadRunFile(dir, name);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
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
    const std::size_t n = std::min(a.tasks.size(), b.tasks.size());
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

// The table: a row per checkpoint of any run; a run without that checkpoint shows its last
// value (marked †) past its end and "—" inside it.
void WriteTable(const std::string& dir, const std::vector<LoadedRun>& runs, std::string* markdown) {
  const std::vector<RunsSeries> series = Series(runs);
  std::vector<std::vector<const RunResult*>> one_seed;
  std::vector<std::string> labels;
  std::vector<bool> oracle;
  for (std::size_t l = 0; l < runs.size(); ++l) {
    one_seed.push_back({&runs[l].result});
    labels.push_back(runs[l].run.label);
    oracle.push_back(series[l].oracle);
  }
  const ComparisonStats stats(one_seed, labels, oracle);
  std::set<int> at;
  for (const LoadedRun& r : runs)
    for (const Checkpoint& c : r.result.checkpoints) at.insert(c.tasks);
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

// test_motion.csv: t, then u1, u2, q1 − γ1, q2 − γ2 with zero feedforward and per run;
// test_motion.png: the feedforward (top) and the elbow's deformation (bottom).
void WriteTestMotion(const std::string& dir, const std::vector<LoadedRun>& runs) {
  for (const LoadedRun& r : runs)  // a plant without a test motion records none
    if (!RunHas(r.run.dir, "test_motion_learned.csv")) return;
  std::vector<Trajectory> motions = {ReadRunMotion(runs[0].run.dir, "test_motion_zero.csv")};
  for (const LoadedRun& r : runs)
    motions.push_back(ReadRunMotion(r.run.dir, "test_motion_learned.csv"));
  const std::size_t n = LinksOf(motions[0].columns);
  for (const Trajectory& m : motions) {
    if (LinksOf(m.columns) != n)
      throw std::invalid_argument("the runs' test motions are of arms of different links");
  }
  std::size_t rows = motions[0].rows();
  for (const Trajectory& m : motions) rows = std::min(rows, m.rows());
  // Per motion i (zero feedforward, then each run) 2n columns: u1 … un, then the joints'
  // deformations dq1 … dqn (q − γ).
  std::ostringstream csv;
  csv << "t";
  for (std::size_t i = 0; i < motions.size(); ++i) {
    for (const char* channel : {"u", "dq"})
      for (std::size_t j = 1; j <= n; ++j) csv << "," << channel << j << "_" << i;
  }
  csv << "\n";
  for (std::size_t row = 0; row < rows; ++row) {
    csv << FormatDouble(motions[0].at(row, motions[0].column("t")));
    for (const Trajectory& m : motions) {
      const auto at = [&](const std::string& c) { return m.at(row, m.column(c)); };
      for (std::size_t j = 1; j <= n; ++j) csv << "," << FormatDouble(at("u" + std::to_string(j)));
      for (std::size_t j = 1; j <= n; ++j) {
        const std::string joint = std::to_string(j);
        csv << "," << FormatDouble(at("q" + joint) - at("gamma" + joint));
      }
    }
    csv << "\n";
  }
  WriteFileDurably(dir + "/test_motion.csv", csv.str());
  const auto u_column = [&](std::size_t i, std::size_t j) { return 2 + 2 * n * i + j; };
  const auto dq_column = [&](std::size_t i, std::size_t j) { return 2 + 2 * n * i + n + j; };
  const std::string last = std::to_string(n);  // the papers' elbow: the last joint
  const Trajectory& zero = motions[0];
  // The task from the motion itself: the start (q at t = 0), the goal (the reference at the
  // end), T (the first sample at which the reference has arrived) and Tf (the last).
  const std::size_t end = rows - 1;
  std::string start = "[", goal = "[";
  double motion_time = zero.at(end, zero.column("t"));
  for (std::size_t j = 1; j <= n; ++j) {
    const std::size_t qd = zero.column("qd" + std::to_string(j));
    start += (j > 1 ? ", " : "") +
             FormatFixed(zero.at(0, zero.column("q" + std::to_string(j))) * 180 / M_PI, 0);
    goal += (j > 1 ? ", " : "") + FormatFixed(zero.at(end, qd) * 180 / M_PI, 0);
    for (std::size_t row = 0; row <= end; ++row) {
      if (zero.at(row, qd) == zero.at(end, qd)) {
        motion_time = std::min(motion_time, zero.at(row, zero.column("t")));
        break;
      }
    }
  }
  const double tf = zero.at(end, zero.column("t"));
  std::ostringstream window;  // T marked, the window Y is measured in shaded, on each panel
  window << "set object 1 rect from " << FormatDouble(motion_time) << ", graph 0 to "
         << FormatDouble(tf) << ", graph 1 fc rgb '#ececec' fs solid 1.0 noborder behind\n"
         << "set arrow 1 from " << FormatDouble(motion_time) << ", graph 0 to "
         << FormatDouble(motion_time) << ", graph 1 nohead dt 3\n"
         << "set label 1 'T' at " << FormatDouble(motion_time)
         << ", graph 0.95 right offset -0.5, 0\n"
         << "set label 2 'Y measured' at " << FormatDouble(0.5 * (motion_time + tf))
         << ", graph 0.93 center\n";
  std::ostringstream gp;
  gp << "set datafile separator ','\nset multiplot layout 2,1 title "
     << GnuplotQuote("the test motion (Figs. 6-8): joints " + start + "]° → " + goal +
                     "]° in T = " + FormatSignificant(motion_time, 3) + " s")
     << "\nset grid\nset key below horizontal\nset lmargin 12\nset xrange [0:" << FormatDouble(tf)
     << "]\n"
     << window.str() << "set ylabel 'feedforward u (N m)'\nplot ";
  for (std::size_t i = 1; i < motions.size(); ++i) {
    const std::string label = runs[i - 1].run.label;
    for (std::size_t j = 0; j < n; ++j) {
      gp << (i > 1 || j > 0 ? ", " : "") << (j == 0 ? "'test_motion.csv'" : "''")
         << " every ::1 using 1:" << u_column(i, j) << " with lines lw 2"
         << (j > 0 ? " dt " + std::to_string(j + 1) : "") << " lc " << SeriesColor(i) << " title "
         << GnuplotQuote(label + ": " + JointLabel(j, n) + " u" + std::to_string(j + 1));
    }
  }
  gp << "\nset xlabel 't (s)'\nset ylabel '" << JointLabel(n - 1, n) << " deformation q" << last
     << " − γ" << last
     << " (rad)'\nplot 'test_motion.csv' every ::1 using 1:" << dq_column(0, n - 1)
     << " with lines lw 2 lc " << SeriesColor(0) << " title 'zero feedforward'";
  for (std::size_t i = 1; i < motions.size(); ++i)
    gp << ", '' every ::1 using 1:" << dq_column(i, n - 1) << " with lines lw 2 lc "
       << SeriesColor(i) << " title " << GnuplotQuote(runs[i - 1].run.label);
  gp << "\nunset multiplot\n";
  Plot(dir, "test_motion", gp.str(), 1000, 800);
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

Trajectory ReadRunMotion(const std::string& dir, const std::string& name) {
  return ParseTrajectoryCsv(ReadRunFile(dir, name), "'" + dir + "/" + name + "'");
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
  WriteTestMotion(out_dir, loaded);
  if (extra_files) extra_files(folder);
  folder.Seal();
  return markdown;
}

}  // namespace taskff
