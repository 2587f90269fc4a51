#include "src/experiments/run_plots.h"

#include <algorithm>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "src/io/plot.h"
#include "src/plants/trajectory.h"

namespace taskff {

namespace {

// The scene's events as labelled vertical lines of a plot over tasks (none without events).
std::string EventLines(const Scene& scene) {
  std::ostringstream gp;
  for (std::size_t e = 0; e < scene.events.size(); ++e) {
    const int a = scene.events[e].at;
    gp << "set arrow from " << a << ", graph 0 to " << a
       << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#d62728'\n"
       << "set label 'event " << e + 1 << "' at " << a
       << ", graph 0.97 offset 0.5, 0 tc rgb '#d62728'\n";
  }
  return gp.str();
}

}  // namespace

namespace {

// gnuplot's column number of a recorded channel (1-based), from its name.
std::string ColumnOf(const std::vector<std::string>& columns, const std::string& name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw std::logic_error("the test motion records no '" + name + "'");
  return std::to_string(it - columns.begin() + 1);
}

// The lines of one plot, a line per joint: the first solid, the others dashed (dt 2, 3, …).
std::string JointLines(const std::string& file, std::size_t links,
                       const std::function<std::string(std::size_t)>& using_of,
                       const std::function<std::string(std::size_t)>& title_of) {
  std::string plot = "plot ";
  for (std::size_t i = 0; i < links; ++i) {
    plot += (i ? ", '' every ::1 using 1:" : "'" + file + "' every ::1 using 1:") + using_of(i) +
            " with lines lw 2" + (i ? " dt " + std::to_string(i + 1) : "") + " title '" +
            title_of(i) + "'";
  }
  return plot;
}

}  // namespace

std::size_t LinksOf(const std::vector<std::string>& motion_columns) {
  std::size_t links = 0;
  while (std::find(motion_columns.begin(), motion_columns.end(), "q" + std::to_string(links + 1)) !=
         motion_columns.end())
    ++links;
  return links;
}

void DrawRunPlots(const std::string& dir, const Scene& scene, const RunResult& result, int np,
                  const std::vector<std::string>& motion_columns, double motion_time) {
  std::ostringstream fig5;
  fig5 << "set title " << GnuplotQuote(scene.name + ": learning curve (online ‖Y‖ per task)")
       << "\n"
       << "set xlabel 'task k'\nset ylabel '‖Y‖'\nset logscale y\nset grid\nset key below "
          "horizontal\n"
       << EventLines(scene) << "plot 'curve.csv' every ::1 using 1:" << (2 + np)
       << " with linespoints pt 7 ps 0.4 lw 1 title 'online ‖Y(k)‖'";
  if (!result.checkpoints.empty()) {
    fig5 << ", 'heldout_curve.csv' every ::1 using 1:3 with linespoints lw 2 pt 5 title 'held-out "
            "mean ‖Y‖',"
         << " 'heldout_curve.csv' every ::1 using 1:2 with lines dt 2 lw 2 title 'held-out mean "
            "‖Y‖, U = 0'";
  }
  Plot(dir, "fig5_learning_curve", fig5.str());
  const std::size_t links = LinksOf(motion_columns);
  if (links == 0) return;  // no test motion recorded
  const std::vector<std::string>& c = motion_columns;
  const auto index = [](std::size_t i) { return std::to_string(i + 1); };
  // T marked, and the window after it in which Y is measured shaded.
  const std::string at = FormatDouble(motion_time);
  const std::string window =
      motion_time > 0
          ? "set object 1 rect from first " + at +
                ", graph 0 to graph 1, graph 1 fc rgb '#ececec' fs solid 1.0 "
                "noborder behind\nset arrow 1 from " +
                at + ", graph 0 to " + at + ", graph 1 nohead dt 3\nset label 1 'T' at " + at +
                ", graph 0.95 right offset -0.5, 0\nset label 2 'Y measured' at graph 0.97, graph "
                "0.06 right\n"
          : "";
  Plot(dir, "fig6_feedforward",
       "set title 'learned feedforward u(t), test motion'\nset xlabel 't (s)'\nset ylabel 'u (N "
       "m)'\nset grid\nset key below horizontal\n" +
           window +
           JointLines(
               "test_motion_learned.csv", links,
               [&](std::size_t i) { return ColumnOf(c, "u" + index(i)); },
               [&](std::size_t i) { return JointLabel(i, links) + " u" + index(i); }));
  const std::string deformation =
      "set xlabel 't (s)'\nset ylabel 'joint deformation q − γ (rad)'\nset grid\nset key below "
      "horizontal\n" +
      window;
  for (const auto& [file, name, title] :
       {std::tuple<const char*, const char*, const char*>{
            "test_motion_learned.csv", "fig7_deformation_learned", "learned feedforward"},
        {"test_motion_zero.csv", "fig8_deformation_zero", "zero feedforward"}}) {
    Plot(dir, name,
         std::string("set title 'joint deformation, ") + title + "'\n" + deformation +
             JointLines(
                 file, links,
                 [&](std::size_t i) {
                   return "($" + ColumnOf(c, "q" + index(i)) + "-$" +
                          ColumnOf(c, "gamma" + index(i)) + ")";
                 },
                 [&](std::size_t i) {
                   return JointLabel(i, links) + " q" + index(i) + " − γ" + index(i);
                 }));
  }
}

}  // namespace taskff
