#include "src/experiments/results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "src/io/csv.h"
#include "src/io/output_folder.h"
#include "src/io/plot.h"
#include "src/plants/mujoco_util.h"
#include "taskff_version.h"

namespace taskff {

double RankedR(double r) { return std::isfinite(r) && r > 0 ? r : kDivergedR; }

std::string RCell(double r, int digits, std::string (*format)(double, int)) {
  if (r == kDivergedR) return "diverged";
  return format(r, digits);  // NaN: "—"
}

std::string RField(double r) {
  if (r == kDivergedR) return "diverged";
  return std::isnan(r) ? "" : FormatDouble(r);
}

Json RJson(double r) {
  if (r == kDivergedR) return "diverged";
  return std::isnan(r) ? Json() : Json(r);
}

std::vector<std::string> RunFileNames() {
  std::vector<std::string> names = {"curve.csv",
                                    "probes.csv",
                                    "timing.csv",
                                    "heldout.csv",
                                    "heldout_curve.csv",
                                    "summary.json",
                                    "timing.json",
                                    "learner_state.json",
                                    "checkpoint.json",
                                    "test_motion_learned.csv",
                                    "test_motion_zero.csv",
                                    "motion_strip.png"};
  for (const char* plot : {"fig5_learning_curve", "fig6_feedforward", "fig7_deformation_learned",
                           "fig8_deformation_zero"}) {
    for (const char* ext : {".png", ".gp", ".gp.log"}) names.push_back(std::string(plot) + ext);
  }
  return names;
}

void CheckCurveRows(const std::string& dir, const std::string& kept, int np,
                    const std::vector<Eigen::VectorXd>& tasks, const std::vector<double>& norm_y) {
  const std::vector<std::string> lines = SplitAt(kept, '\n');
  auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("cannot resume: '" + dir +
                                "/curve.csv' is not the run of its checkpoint (" + why + ")");
  };
  const std::string header = "k" + PColumns(np) + ",norm_y,norm_u,outcome";
  if (lines.empty() || lines[0] != header) refuse("its header is not " + header);
  if (lines.size() < tasks.size() + 1 || norm_y.size() < tasks.size())
    refuse("it has fewer rows than tasks");
  for (std::size_t k = 1; k <= tasks.size(); ++k) {
    const std::vector<std::string> f = SplitAt(lines[k], ',');
    bool same = static_cast<int>(f.size()) == np + 4 && f[0] == std::to_string(k) &&
                f[1 + np] == FormatDouble(norm_y[k - 1]);
    for (int j = 0; same && j < np; ++j) same = f[1 + j] == FormatDouble(tasks[k - 1][j]);
    if (!same) refuse("task " + std::to_string(k) + " differs");
  }
}

std::string PColumns(int np) {
  std::string s;
  for (int i = 0; i < np; ++i) s += ",p" + std::to_string(i + 1);
  return s;
}

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

// heldout.csv (‖Y‖ per held-out task and checkpoint) and heldout_curve.csv (the means).
void WriteHeldoutFiles(const std::string& dir, const std::vector<Eigen::VectorXd>& tasks,
                       const std::vector<std::vector<double>>& zero, const std::vector<int>& at,
                       const std::vector<std::vector<double>>& snapshots,
                       const std::vector<std::vector<double>>& refined,
                       const std::vector<Checkpoint>& checkpoints) {
  const int np = tasks.empty() ? 0 : static_cast<int>(tasks.front().size());
  std::vector<std::string> header = {"i"};
  for (int i = 0; i < np; ++i) header.push_back("p" + std::to_string(i + 1));
  header.push_back("norm_y0");
  for (std::size_t e = 1; e < zero.size(); ++e)
    header.push_back("norm_y0_event" + std::to_string(e));
  for (int a : at) header.push_back("norm_y_k" + std::to_string(a));
  for (std::size_t j = 0; j < refined.size(); ++j)
    header.push_back("norm_y_refined" + std::to_string(j + 2));
  CsvWriter csv(dir + "/heldout.csv", header);
  std::vector<double> row(header.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    row[0] = static_cast<double>(i + 1);
    for (int j = 0; j < np; ++j) row[1 + j] = tasks[i][j];
    const std::size_t z = zero.size();
    for (std::size_t e = 0; e < z; ++e) row[1 + np + e] = zero[e][i];
    for (std::size_t c = 0; c < snapshots.size(); ++c) row[1 + np + z + c] = snapshots[c][i];
    for (std::size_t j = 0; j < refined.size(); ++j)
      row[1 + np + z + snapshots.size() + j] = refined[j][i];
    csv.Row(row.data());
  }
  csv.Close();
  CsvWriter hc(dir + "/heldout_curve.csv",
               {"tasks", "mean_norm_y0", "mean_norm_y", "reduction", "diverged", "learning_runs"});
  for (const Checkpoint& cp : checkpoints) {  // R as every table shows it: "diverged", or a number
    hc.Row({FormatDouble(cp.tasks), FormatDouble(cp.mean_y0), FormatDouble(cp.mean_y),
            RField(RankedR(cp.reduction)), FormatDouble(cp.diverged),
            FormatDouble(static_cast<double>(cp.runs.total()))});
  }
  hc.Close();
}

Json RunSummary(const Scene& scene, const RunResult& result,
                const std::map<std::string, int>& outcomes) {
  Json checkpoints = Json::array();
  Json reduction_at = Json::object();
  for (const Checkpoint& cp : result.checkpoints) {
    checkpoints.push_back({{"tasks", cp.tasks},
                           {"mean_norm_y0", JsonNumber(cp.mean_y0)},
                           {"mean_norm_y", JsonNumber(cp.mean_y)},
                           {"reduction", JsonNumber(cp.reduction)},
                           {"diverged", cp.diverged},
                           {"plant_runs", cp.runs.ToJson()}});
    reduction_at[std::to_string(cp.tasks)] = JsonNumber(cp.reduction);
  }
  Json heldout{
      {"count", scene.heldout_count}, {"seed", scene.heldout_seed}, {"checkpoints", checkpoints}};
  const std::vector<double>& refinement = result.checkpoints.back().refinement;
  for (std::size_t j = 0; j < refinement.size(); ++j)
    heldout["refinement"][std::to_string(j + 1)] = JsonNumber(refinement[j]);
  const std::vector<double>& on = result.online_norm_y;
  const int head = std::min<int>(10, static_cast<int>(on.size()));
  const int tail = std::min<int>(50, static_cast<int>(on.size()));
  return Json{
      {"program", "taskff"},
      {"version", TASKFF_VERSION},
      {"mujoco", MujocoVersion()},
      {"scene_file", scene.file},
      {"name", scene.name},
      {"seed", scene.seed},
      {"learner", scene.learner.name},
      {"reduction", JsonNumber(result.checkpoints.back().reduction)},
      {"reduction_at", reduction_at},
      {"plant_runs", result.plant_runs.ToJson()},
      {"heldout", heldout},
      {"online",
       {{"tasks", scene.task_count},
        {"mean_norm_y_first10",
         JsonNumber(Mean(std::vector<double>(on.begin(), on.begin() + head)))},
        {"mean_norm_y_last50", JsonNumber(Mean(std::vector<double>(on.end() - tail, on.end())))},
        {"outcomes", outcomes}}},
      {"scene", scene.json}};
}

// What an event did and how the learner recovered: the online mean ‖Y‖ over the 10 tasks
// before and after it; held-out R at the last checkpoint before it (on the old plant),
// the worst R on the new plant, and the tasks learned on the new plant until R is back
// to 90 % of its value before, with the checkpoint spacing that bounds that number.
Json EventRecovery(const Scene& scene, std::size_t e, const RunResult& result) {
  const SceneEvent& event = scene.events[e];
  const int a = event.at;
  const int end = e + 1 < scene.events.size() ? scene.events[e + 1].at - 1 : scene.task_count;
  const std::vector<double>& on = result.online_norm_y;
  auto mean = [&](int first, int last) {  // tasks first … last, 1-based, clipped
    first = std::max(first, 1);
    last = std::min(last, static_cast<int>(on.size()));
    return last < first ? NAN
                        : Mean(std::vector<double>(on.begin() + first - 1, on.begin() + last));
  };
  double before = NAN, worst = INFINITY, recovered = NAN, resolution = NAN;
  int previous = -1;
  for (const Checkpoint& cp : result.checkpoints) {
    if (cp.tasks < a) before = cp.reduction;
    if (cp.tasks >= a && cp.tasks <= end) {
      worst = std::min(worst, cp.reduction);
      if (std::isnan(recovered) && cp.reduction >= 0.9 * before) {
        recovered = cp.tasks - (a - 1);
        resolution = previous < 0 ? NAN : cp.tasks - std::max(previous, a - 1);
      }
    }
    previous = cp.tasks;
  }
  return Json{{"at", a},
              {"set", event.set},
              {"online_mean_norm_y_before10", JsonNumber(mean(a - 10, a - 1))},
              {"online_mean_norm_y_after10", JsonNumber(mean(a, a + 9))},
              {"reduction_before", JsonNumber(before)},
              {"reduction_worst_after", JsonNumber(std::isinf(worst) ? NAN : worst)},
              {"tasks_to_90pct",
               std::isnan(recovered) ? Json("not reached") : Json(static_cast<int>(recovered))},
              {"tasks_to_90pct_resolution", JsonNumber(resolution)}};
}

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

std::string JointName(std::size_t i, std::size_t links) {
  if (i == 0) return "shoulder";
  return links == 2 ? "elbow" : "joint " + std::to_string(i + 1);
}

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
               [&](std::size_t i) { return JointName(i, links) + " u" + index(i); }));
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
                   return JointName(i, links) + " q" + index(i) + " − γ" + index(i);
                 }));
  }
}

namespace {

// A column of heldout.csv as numbers ("inf" for a diverged task).
std::vector<double> HeldoutColumn(const CsvTable& t, const std::string& name,
                                  const std::string& what) {
  const std::size_t c = t.Column(name, what);
  std::vector<double> v;
  for (std::size_t k = 0; k < t.rows.size(); ++k)
    v.push_back(CsvNumber(t.rows[k][c], what + ": row " + std::to_string(k + 1) + ", " + name));
  return v;
}

// Every checkpoint's ‖Y‖ per held-out task from heldout.csv, checked against summary.json's
// means: the U = 0 column is the one of the checkpoint's plant (the epoch whose mean it
// reports), and the checkpoint's own column must give its mean.
void ReadHeldoutNorms(const std::string& dir, const std::string& text,
                      std::vector<Checkpoint>* checkpoints) {
  const std::string what = "'" + dir + "/heldout.csv'";
  const CsvTable t = ParseCsv(text, what);
  std::vector<std::vector<double>> zero;
  for (const std::string& name : t.header)
    if (name.rfind("norm_y0", 0) == 0) zero.push_back(HeldoutColumn(t, name, what));
  const auto same = [](double a, double b) {
    return a == b || std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
  };
  for (Checkpoint& cp : *checkpoints) {
    cp.norm_y = HeldoutColumn(t, "norm_y_k" + std::to_string(cp.tasks), what);
    cp.norm_y0.clear();
    for (const std::vector<double>& z : zero)
      if (same(Mean(z), cp.mean_y0)) cp.norm_y0 = z;
    if (cp.norm_y0.empty() || !same(Mean(cp.norm_y), cp.mean_y)) {
      throw std::invalid_argument(what +
                                  " does not hold the held-out means summary.json gives at " +
                                  std::to_string(cp.tasks) + " tasks");
    }
  }
  Checkpoint& last = checkpoints->back();
  for (std::size_t j = 2; j <= last.refinement.size(); ++j)
    last.refined_norm_y.push_back(HeldoutColumn(t, "norm_y_refined" + std::to_string(j), what));
}

RunResult ReadRunFolder(const std::string& dir) {
  const OutputMarker marker = ReadOutputMarker(dir, OutputKind::kRun);
  auto read = [&](const std::string& name) {
    return ParseJson(ReadSealedFile(dir, name, marker), "'" + dir + "/" + name + "'");
  };  // throws Json::exception for a wrong shape below
  RunResult r;
  r.summary = read("summary.json");
  r.timing = read("timing.json");
  for (const Json& c : r.summary.at("heldout").at("checkpoints")) {
    const std::vector<double> v =
        NormsFromJson(Json::array({c.at("mean_norm_y0"), c.at("mean_norm_y"), c.at("reduction")}));
    r.checkpoints.push_back(Checkpoint{IntegerAs<int>(c.at("tasks"), "tasks"),
                                       v[0],
                                       v[1],
                                       v[2],
                                       IntegerAs<int>(c.at("diverged"), "diverged"),
                                       LearningRuns::FromJson(c.at("plant_runs")),
                                       {}});
  }
  if (r.checkpoints.empty()) throw std::invalid_argument("run folder '" + dir + "': no checkpoint");
  const Json refinement = r.summary.at("heldout").value("refinement", Json::object());
  std::vector<double>& by_runs = r.checkpoints.back().refinement;  // keys "1" … "J"
  by_runs.assign(refinement.size(), NAN);
  for (std::size_t j = 0; j < by_runs.size(); ++j)
    by_runs[j] = NormsFromJson(Json::array({refinement.at(std::to_string(j + 1))}))[0];
  const Json& runs = r.summary.at("plant_runs");
  r.plant_runs = {LearningRuns::FromJson(runs), IntegerAs<long>(runs.at("heldout"), "heldout")};
  ReadHeldoutNorms(dir, ReadSealedFile(dir, "heldout.csv", marker), &r.checkpoints);
  const std::string what = "'" + dir + "/curve.csv'";
  const CsvTable curve = ParseCsv(ReadSealedFile(dir, "curve.csv", marker), what);
  const std::size_t norm_y = curve.Column("norm_y", what);
  for (std::size_t k = 0; k < curve.rows.size(); ++k)  // "inf" for a diverged task
    r.online_norm_y.push_back(
        CsvNumber(curve.rows[k][norm_y], what + ": row " + std::to_string(k + 1)));
  if (r.online_norm_y.size() !=
      static_cast<std::size_t>(r.summary.at("online").at("tasks").get<int>())) {
    throw std::invalid_argument(what + " does not hold every task of the run");
  }
  return r;
}

}  // namespace

std::string ReadRunFile(const std::string& dir, const std::string& name) {
  return ReadSealedFile(dir, name, ReadOutputMarker(dir, OutputKind::kRun));
}

RunResult LoadRunResult(const std::string& dir) {
  try {
    return ReadRunFolder(dir);
  } catch (const Json::exception& e) {  // a file of the wrong shape: bad input, named
    throw std::invalid_argument("run folder '" + dir +
                                "': summary.json or timing.json is damaged (" + e.what() + ")");
  }
}

std::string RunSummaryText(const Scene& scene, const RunResult& r, const std::string& dir) {
  char line[512];
  std::string text;
  std::snprintf(line, sizeof line, "scene %s, seed %llu, %d tasks of learner %s\n",
                scene.name.c_str(), static_cast<unsigned long long>(scene.seed), scene.task_count,
                scene.learner.name.c_str());
  text += line;
  for (const Checkpoint& cp : r.checkpoints) {
    std::snprintf(
        line, sizeof line,
        "  after %4d tasks (%ld learning runs): held-out mean |Y| %.5f (U = 0: %.5f), R = "
        "%s%s\n",
        cp.tasks, cp.runs.total(), cp.mean_y, cp.mean_y0, RCell(RankedR(cp.reduction), 2).c_str(),
        cp.diverged ? (" (" + std::to_string(cp.diverged) + " diverged)").c_str() : "");
    text += line;
  }
  const std::vector<double>& refined = r.checkpoints.back().refinement;
  for (std::size_t j = 1; j < refined.size(); ++j) {
    std::snprintf(line, sizeof line, "  refined, %zu runs per held-out task: R_%zu = %s\n", j + 1,
                  j + 1, RCell(RankedR(refined[j]), 2).c_str());
    text += line;
  }
  const Checkpoint& last = r.checkpoints.back();
  if (std::isfinite(last.reduction) && last.reduction > 0 && last.reduction < 1) {
    std::snprintf(line, sizeof line,
                  "  note: R = %.3g < 1: the learned feedforward is worse than none on the "
                  "held-out tasks (on a plant that is not smooth, docs/learners.md: what each "
                  "learner assumes)\n",
                  last.reduction);
    text += line;
  }
  const Json& t = r.timing;
  if (r.plant_runs.learning.model > 0) {
    std::snprintf(line, sizeof line,
                  "  runs of the offline model: %ld (compute, not plant runs; %.1f s)\n",
                  r.plant_runs.learning.model, t.value("model_runs_s", 0.0));
    text += line;
  }
  std::snprintf(
      line, sizeof line,
      "  time %.1f s (offline %.1f s, physics %.1f s, learner %.3f s); ratio to physics %.3f\n",
      t["total_s"].get<double>(), t["offline_s"].get<double>(), t["physics_s"].get<double>(),
      t["learner_s"].get<double>(), t["ratio_to_physics"].get<double>());
  text += line;
  return text + "  results in " + dir + "\n";
}

std::vector<std::string> WriteTestMotionFiles(const std::string& dir, Plant& plant,
                                              const Eigen::VectorXd& p, const Eigen::VectorXd& u) {
  Trajectory learned, zero;
  plant.Run(p, u, &learned);
  plant.Run(p, Eigen::VectorXd::Zero(plant.nu()), &zero);
  WriteTrajectoryCsv(learned, dir + "/test_motion_learned.csv");
  WriteTrajectoryCsv(zero, dir + "/test_motion_zero.csv");
  return learned.columns;
}

std::optional<double> BareSteppingTask(const Plant& plant) {
  std::vector<double> t;
  for (int i = 0; i < 5; ++i) {
    const std::optional<double> s = plant.TimeBareSteppingTask();
    if (!s) return std::nullopt;
    t.push_back(*s);
  }
  std::sort(t.begin(), t.end());
  return t[2];
}

}  // namespace taskff
