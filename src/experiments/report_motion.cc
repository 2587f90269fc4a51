#include "src/experiments/report_motion.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "src/experiments/run_folder.h"
#include "src/experiments/run_plots.h"
#include "src/experiments/runs_plot.h"
#include "src/io/files.h"
#include "src/io/plot.h"
#include "src/io/text.h"
#include "src/plants/trajectory.h"

namespace taskff {

namespace {

// The test motions: zero feedforward (the first run's), then each run's; none if a run has
// none (a plant without a test motion). Refused if their arms differ.
std::vector<Trajectory> TestMotions(const std::vector<std::string>& dirs) {
  for (const std::string& dir : dirs)
    if (!RunHas(dir, "test_motion_learned.csv")) return {};
  std::vector<Trajectory> motions = {ReadRunMotion(dirs[0], "test_motion_zero.csv")};
  for (const std::string& dir : dirs)
    motions.push_back(ReadRunMotion(dir, "test_motion_learned.csv"));
  const std::size_t n = LinksOf(motions[0].columns);
  for (const Trajectory& m : motions) {
    if (LinksOf(m.columns) != n)
      throw std::invalid_argument("the runs' test motions are of arms of different links");
  }
  return motions;
}

// test_motion.csv: t, then per motion i (zero feedforward, then each run) 2n columns:
// u1 … un, then the joints' deformations dq1 … dqn (q − γ). Returns the rows written.
std::size_t WriteTestMotionCsv(const std::string& dir, const std::vector<Trajectory>& motions,
                               std::size_t n) {
  std::size_t rows = motions[0].rows();
  for (const Trajectory& m : motions) rows = std::min(rows, m.rows());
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
  return rows;
}

// The task from the motion itself: the start (q at t = 0) and the goal (the reference at
// the end) in degrees, T (the first sample at which the reference has arrived), Tf (the last).
struct MotionTask {
  std::string start = "[", goal = "[";
  double motion_time = 0, tf = 0;
};
MotionTask TaskOf(const Trajectory& zero, std::size_t rows, std::size_t n) {
  MotionTask task;
  const std::size_t end = rows - 1;
  task.motion_time = task.tf = zero.at(end, zero.column("t"));
  for (std::size_t j = 1; j <= n; ++j) {
    const std::size_t qd = zero.column("qd" + std::to_string(j));
    task.start += (j > 1 ? ", " : "") +
                  FormatFixed(zero.at(0, zero.column("q" + std::to_string(j))) * 180 / M_PI, 0);
    task.goal += (j > 1 ? ", " : "") + FormatFixed(zero.at(end, qd) * 180 / M_PI, 0);
    for (std::size_t row = 0; row <= end; ++row) {
      if (zero.at(row, qd) == zero.at(end, qd)) {
        task.motion_time = std::min(task.motion_time, zero.at(row, zero.column("t")));
        break;
      }
    }
  }
  return task;
}

// T marked, the window Y is measured in shaded, on each panel.
std::string MotionWindow(const MotionTask& task) {
  const std::string t = FormatDouble(task.motion_time);
  std::ostringstream window;
  window << "set object 1 rect from " << t << ", graph 0 to " << FormatDouble(task.tf)
         << ", graph 1 fc rgb '#ececec' fs solid 1.0 noborder behind\n"
         << "set arrow 1 from " << t << ", graph 0 to " << t << ", graph 1 nohead dt 3\n"
         << "set label 1 'T' at " << t << ", graph 0.95 right offset -0.5, 0\n"
         << "set label 2 'Y measured' at " << FormatDouble(0.5 * (task.motion_time + task.tf))
         << ", graph 0.93 center\n";
  return window.str();
}

}  // namespace

void WriteReportTestMotion(const std::string& dir, const std::vector<std::string>& labels,
                           const std::vector<std::string>& run_dirs) {
  const std::vector<Trajectory> motions = TestMotions(run_dirs);
  if (motions.empty()) return;
  const std::size_t n = LinksOf(motions[0].columns);
  const MotionTask task = TaskOf(motions[0], WriteTestMotionCsv(dir, motions, n), n);
  const auto u_column = [&](std::size_t i, std::size_t j) { return 2 + 2 * n * i + j; };
  const auto dq_column = [&](std::size_t i, std::size_t j) { return 2 + 2 * n * i + n + j; };
  const std::string last = std::to_string(n);
  std::ostringstream gp;
  gp << "set datafile separator ','\nset multiplot layout 2,1 title "
     << GnuplotQuote("the test motion (Figs. 6-8): joints " + task.start + "]° → " + task.goal +
                     "]° in T = " + FormatSignificant(task.motion_time, 3) + " s")
     << "\nset grid\nset key below horizontal\nset lmargin 12\nset xrange [0:"
     << FormatDouble(task.tf) << "]\n"
     << MotionWindow(task) << "set ylabel 'feedforward u (N m)'\nplot ";
  for (std::size_t i = 1; i < motions.size(); ++i) {
    const std::string& label = labels[i - 1];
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
       << SeriesColor(i) << " title " << GnuplotQuote(labels[i - 1]);
  gp << "\nunset multiplot\n";
  Plot(dir, "test_motion", gp.str(), 1000, 800);
}

}  // namespace taskff
