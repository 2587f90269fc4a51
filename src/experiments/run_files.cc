#include "src/experiments/run_files.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "src/io/csv.h"
#include "src/plants/mujoco_util.h"
#include "src/plants/trajectory.h"
#include "taskff_version.h"

namespace taskff {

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

namespace {

Json Summary(const Scene& scene, const RunResult& result,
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
      {"scene", scene.json},
      {"input_files", scene.InputFiles()}};  // what its done cell is checked against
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

}  // namespace

Json RunSummary(const Scene& scene, const RunResult& result,
                const std::map<std::string, int>& outcomes, const Json& learner_report,
                const std::vector<Json>& plant_parameters) {
  Json summary = Summary(scene, result, outcomes);
  if (!learner_report.is_null()) summary["learner_report"] = learner_report;
  if (!plant_parameters.empty() && !plant_parameters[0].is_null())
    summary["plant_parameters"] = plant_parameters[0];
  for (std::size_t e = 0; e < scene.events.size(); ++e) {
    summary["events"].push_back(EventRecovery(scene, e, result));
    if (e + 1 < plant_parameters.size() && !plant_parameters[e + 1].is_null())
      summary["events"].back()["plant_parameters"] = plant_parameters[e + 1];
  }
  return summary;
}

Json TimingJson(const RunTimes& t, const PlantRuns& runs, std::optional<double> bare) {
  const double learning_runs = static_cast<double>(runs.learning.online + runs.learning.probe);
  const double bare_task = bare.value_or(t.physics_s / learning_runs);
  const double heldout_tasks = static_cast<double>(runs.heldout);
  const double budget =
      bare_task * (runs.learning.online + static_cast<double>(runs.learning.probe) / t.threads +
                   heldout_tasks / t.threads);
  return Json{{"total_s", t.total_s},
              {"offline_s", t.offline_s},
              {"model_runs_s", t.model_runs_s},
              {"physics_s", t.physics_s},
              {"learner_s", t.learner_s},
              {"heldout_tail_s", t.heldout_tail_s},
              {"run_cost_ms", t.physics_s / learning_runs * 1e3},
              {"bare_stepping_task_ms", bare_task * 1e3},
              {"heldout_tasks", heldout_tasks},
              {"threads", t.threads},
              {"physics_budget_s", budget},
              {"ratio_to_physics", (t.total_s - t.offline_s) / budget},
              {"resumed", t.resumed}};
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
                  "  runs of the offline model: %ld (compute, not plant runs; %.1f s): %.1f per "
                  "run of the plant (%ld)\n",
                  r.plant_runs.learning.model, t.value("model_runs_s", 0.0),
                  r.plant_runs.model_per_plant_run(), r.plant_runs.plant());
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

}  // namespace taskff
