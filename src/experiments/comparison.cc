#include "src/experiments/comparison.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "src/experiments/comparison_stats.h"
#include "src/experiments/run.h"
#include "src/experiments/run_folder.h"
#include "src/experiments/runs_plot.h"
#include "src/io/csv.h"
#include "src/io/plot.h"

namespace taskff {

namespace {

// The colour of the l-th learner in every plot of a comparison (plot.h).
std::string LearnerColor(std::size_t l) { return SeriesColor(l); }

std::vector<std::string> LearnerColors(std::size_t n) {
  std::vector<std::string> colors;
  for (std::size_t l = 0; l < n; ++l) colors.push_back(LearnerColor(l));
  return colors;
}

// The plot clause of a comparison: per learner, a band and its median as a line (`with`
// is "lines" or "linespoints"), from a CSV whose columns from 2 on hold, `stride` per
// learner, the median, then at offsets `band` and `band` + 1 the band's bounds.
std::string BandPlot(const std::string& csv, const std::vector<LearnerSpec>& learners,
                     const char* with, int stride = 3, int band = 1) {
  std::ostringstream gp;
  for (std::size_t l = 0; l < learners.size(); ++l) {
    const int c = 2 + stride * static_cast<int>(l);
    gp << (l ? ", " : "") << "'" << csv << "' every ::1 using 1:" << c + band << ":" << c + band + 1
       << " with filledcurves lc " << LearnerColor(l) << " notitle, '' every ::1 using 1:" << c
       << " with " << with << " lw 2 lc " << LearnerColor(l) << " title "
       << GnuplotQuote(learners[l].label);
  }
  return gp.str();
}

// R of each run at the checkpoint after `tasks` tasks (RankedR: kDivergedR for a diverged
// one); a run without that checkpoint adds nothing.
std::vector<double> ReductionsAt(const std::vector<const RunResult*>& runs, int tasks) {
  std::vector<double> r;
  for (const RunResult* run : runs) {
    for (const Checkpoint& cp : run->checkpoints) {
      if (cp.tasks == tasks) r.push_back(RankedR(cp.reduction));
    }
  }
  return r;
}

// The fields of a median, min and max of R (RField).
void AppendRFields(const double* range, std::vector<std::string>* row) {
  for (int i = 0; i < 3; ++i) row->push_back(RField(range[i]));
}

// comparison_heldout.csv and its plot: median, min and max over seeds of the held-out R
// at every checkpoint, per learner (every run of a comparison has the same checkpoints),
// and the median's 95 % interval (the plot's band).
void WriteHeldoutComparison(const std::string& out_dir, const Scene& scene,
                            const std::vector<std::vector<const RunResult*>>& by_learner,
                            const ComparisonStats& stats) {
  std::vector<std::string> header = {"tasks"};
  for (const LearnerSpec& spec : scene.compare_learners) {
    for (const char* s : {"_r_median", "_r_min", "_r_max", "_r_lo", "_r_hi"})
      header.push_back(spec.label + s);
  }
  CsvWriter csv(out_dir + "/comparison_heldout.csv", header);
  const std::vector<Checkpoint>& checkpoints = by_learner.front().front()->checkpoints;
  for (std::size_t c = 0; c < checkpoints.size(); ++c) {
    std::vector<std::string> row = {std::to_string(checkpoints[c].tasks)};
    for (std::size_t l = 0; l < by_learner.size(); ++l) {
      double range[3];
      MedianAndRange(ReductionsAt(by_learner[l], checkpoints[c].tasks), range);
      AppendRFields(range, &row);
      const Estimate e = stats.AtCheckpoint(l, c);
      row.push_back(e.has_value() ? RField(RankedR(e.lo)) : "");
      row.push_back(e.has_value() ? RField(RankedR(e.hi)) : "");
    }
    csv.Row(row);
  }
  csv.Close();
  std::ostringstream gp;
  gp << "set title "
     << GnuplotQuote(scene.name + ": held-out R, median over " +
                     std::to_string(by_learner.front().size()) + " seeds, 95 % interval")
     << "\nset xlabel 'tasks learned'\nset ylabel 'R = mean ‖Y(0)‖ / mean ‖Y‖'\nset logscale "
        "y\nset grid\nset key outside right top\n"
     << "set style fill transparent solid 0.15 noborder\nplot "
     << BandPlot("comparison_heldout.csv", scene.compare_learners, "linespoints", 5, 3);
  Plot(out_dir, "comparison_heldout", gp.str());
}

// One run of a comparison: a learner of scene.compare on one seed.
struct CompareJob {
  std::size_t learner;  // index into scene.compare_learners
  std::uint64_t seed;
  RunResult result;
  double seconds = 0;
};

// Every learner of the comparison is checked before any work or any file.
void CheckComparison(const Scene& scene, const Plant& plant) {
  if (scene.compare_learners.empty()) {
    throw std::invalid_argument("scene '" + scene.file +
                                "': field 'compare.learners' is required by taskff compare");
  }
  for (std::size_t i = 0; i < scene.compare_learners.size(); ++i) {
    CheckSceneLearner(scene, scene.compare_learners[i],
                      "compare.learners[" + std::to_string(i) + "]", plant);
  }
}

// The learners' offline work, once and on every core, before the runs share the cache.
void PrecomputeOfflineOn(const Scene& scene, const Plant& plant, int jobs,
                         const std::string& cache_dir) {
  RunOptions o;
  o.cache_dir = cache_dir;
  o.threads = WorkerThreads(jobs);
  for (const LearnerSpec& spec : scene.compare_learners) {
    if (!TraitsOfLearner(spec.name).offline_work) continue;
    Scene s = scene;
    s.learner = spec;
    MakeSceneLearner(s, spec, MakeLearnerContext(s, spec, plant, o.cache_dir, o.threads));
  }
}

// The runs of each learner, in seed order.
std::vector<std::vector<const RunResult*>> ByLearner(const Scene& scene,
                                                     const std::vector<CompareJob>& all) {
  std::vector<std::vector<const RunResult*>> by_learner(scene.compare_learners.size());
  for (const CompareJob& job : all) by_learner[job.learner].push_back(&job.result);
  return by_learner;
}

// The tasks of the first checkpoint whose R reaches `target` (∞: never; a diverged one
// never does).
double FirstReaching(const RunResult& r, double target) {
  for (const Checkpoint& cp : r.checkpoints) {
    if (RankedR(cp.reduction) >= target) return static_cast<double>(cp.tasks);
  }
  return static_cast<double>(INFINITY);
}

// "not reached" for tasks to a target never met (∞), else the table's number.
std::string TableCell(double x) {
  return std::isinf(x) && x > 0 ? "not reached" : FormatSignificant(x, 4);
}

// One learner's row of the comparison table: seeds, R median, min, max, median tasks to
// R = 10 and 20, median seconds per run, median learning runs at the last checkpoint, median
// runs of its model per run of the plant (compute: 0 for a learner without a model).
std::vector<double> ComparisonRow(const std::vector<CompareJob>& all, std::size_t l) {
  std::vector<double> r, t10, t20, secs, runs, model;
  for (const CompareJob& job : all) {
    if (job.learner != l) continue;
    r.push_back(RankedR(job.result.checkpoints.back().reduction));
    t10.push_back(FirstReaching(job.result, 10));
    t20.push_back(FirstReaching(job.result, 20));
    secs.push_back(job.seconds);
    runs.push_back(static_cast<double>(job.result.plant_runs.learning.total()));  // an oracle's too
    model.push_back(job.result.plant_runs.model_per_plant_run());
  }
  return {static_cast<double>(r.size()),
          Median(r),
          *std::min_element(r.begin(), r.end()),
          *std::max_element(r.begin(), r.end()),
          Median(t10),
          Median(t20),
          Median(secs),
          Median(runs),
          Median(model)};
}

// The median over seeds of R_j (new-task refinement) of a learner's runs, j = 1 … J.
std::vector<double> RefinementMedians(const std::vector<const RunResult*>& runs) {
  std::size_t most = 0;
  for (const RunResult* r : runs) most = std::max(most, r->checkpoints.back().refinement.size());
  std::vector<double> medians;
  for (std::size_t j = 0; j < most; ++j) {
    std::vector<double> v;
    for (const RunResult* r : runs)
      if (j < r->checkpoints.back().refinement.size())
        v.push_back(RankedR(r->checkpoints.back().refinement[j]));
    medians.push_back(Median(v));
  }
  return medians;
}

// Per learner: the median over seeds of R and of the learning runs at each checkpoint
// (every run of a comparison has the same checkpoints), with R's interval as the band
// and the learner's colour, for runs_plot.h.
std::vector<RunsSeries> ComparisonSeries(
    const Scene& scene, const std::vector<std::vector<const RunResult*>>& by_learner,
    const ComparisonStats& stats) {
  std::vector<RunsSeries> series;
  for (std::size_t l = 0; l < by_learner.size(); ++l) {
    const LearnerSpec& spec = scene.compare_learners[l];
    RunsSeries s{spec.label, {}, TraitsOfLearner(spec.name).oracle, {}, LearnerColor(l)};
    for (std::size_t c = 0; c < by_learner[l].front()->checkpoints.size(); ++c) {
      const Estimate e = stats.AtCheckpoint(l, c);
      s.band.emplace_back(e.has_value() ? RankedR(e.lo) : NAN, e.has_value() ? RankedR(e.hi) : NAN);
      std::vector<double> runs, r;
      for (const RunResult* run : by_learner[l]) {
        runs.push_back(static_cast<double>(run->checkpoints[c].runs.total()));
        r.push_back(RankedR(run->checkpoints[c].reduction));
      }
      s.points.emplace_back(Median(runs), Median(r));
    }
    s.refinement = RefinementMedians(by_learner[l]);
    series.push_back(std::move(s));
  }
  return series;
}

Json RefinementJson(const std::vector<double>& rj) {
  Json j = Json::array();
  for (const double r : rj) j.push_back(RJson(r));
  return j;
}

// comparison.md's opening and its table's header (R at the scene's columns, the last R,
// the refinement's R_j, the runs, the model's runs per plant run where a learner has a model,
// the tasks to R = 10 and 20, the time).
void WriteTableHeader(std::ostream& md, const Scene& scene, const ComparisonStats& stats,
                      std::size_t refined, bool model) {
  md << stats.SeedsNote();
  md << "R: the median over " << stats.seeds() << " seeds of each seed's held-out R, with "
     << kSeedIntervalsText << " in brackets.\n\n";
  md << "| learner |";
  for (int at : scene.compare_table_at) md << " R at " << at << " [95 %] |";
  md << " R [95 %] | R min–max |";
  for (std::size_t j = 2; j <= refined; ++j) md << " R_" << j << " (refined) [95 %] |";
  md << " learning runs (median) |";
  if (model) md << " model runs per plant run (median) |";
  md << " tasks to R=10 (median) | tasks to R=20 (median) | time per run (s) |\n|---|";
  for (std::size_t i = 0;
       i < scene.compare_table_at.size() + 6 + (refined ? refined - 1 : 0) + (model ? 1 : 0); ++i)
    md << "---|";
  md << "\n";
}

std::vector<std::string> TableColumns(std::size_t refined) {
  std::vector<std::string> columns = {"learner_index",
                                      "seeds",
                                      "r_median",
                                      "r_min",
                                      "r_max",
                                      "r_lo",
                                      "r_hi",
                                      "tasks_to_r10",
                                      "tasks_to_r20",
                                      "learning_runs",
                                      "model_per_plant_run"};
  for (std::size_t j = 1; j <= refined; ++j) columns.push_back("r_refined_" + std::to_string(j));
  return columns;
}

// Learner l's row of the table in comparison.md, comparison.csv and the JSON table.
// row: its ComparisonRow.
Json WriteTableRow(std::size_t l, const Scene& scene, std::vector<double> row,
                   const std::vector<const RunResult*>& runs, const ComparisonStats& stats,
                   std::size_t refined, bool model, std::ostream& md, CsvWriter* csv) {
  const LearnerSpec& spec = scene.compare_learners[l];
  row.insert(row.begin(), static_cast<double>(l));
  const std::vector<double> rj = RefinementMedians(runs);
  const Estimate last = stats.AtCheckpoint(l, runs.front()->checkpoints.size() - 1);
  std::vector<std::string> csv_row = {std::to_string(l), FormatDouble(row[1])};
  AppendRFields(&row[2], &csv_row);
  csv_row.push_back(last.has_value() ? RField(RankedR(last.lo)) : "");
  csv_row.push_back(last.has_value() ? RField(RankedR(last.hi)) : "");
  for (int c : {5, 6, 8, 9}) csv_row.push_back(FormatDouble(row[c]));  // all but the seconds
  for (std::size_t j = 0; j < refined; ++j) csv_row.push_back(RField(j < rj.size() ? rj[j] : NAN));
  csv->Row(csv_row);
  md << "| " << spec.label << " | ";
  for (int at : scene.compare_table_at) md << IntervalCell(stats.AtTasks(l, at)) << " | ";
  md << IntervalCell(last) << " | " << RCell(row[3], 4, FormatSignificant) << "–"
     << RCell(row[4], 4, FormatSignificant) << " | ";
  for (std::size_t j = 2; j <= refined; ++j) md << IntervalCell(stats.Refined(l, j)) << " | ";
  md << FormatCount(row[8]) << " | ";
  if (model) md << FormatSignificant(row[9], 3) << " | ";
  for (int c = 5; c <= 7; ++c) md << TableCell(row[c]) << (c < 7 ? " | " : " |\n");
  return Json{{"label", spec.label},
              {"name", spec.name},
              {"reduction_median", RJson(row[2])},
              {"reduction_min", RJson(row[3])},
              {"reduction_max", RJson(row[4])},
              {"reduction_lo", last.has_value() ? RJson(RankedR(last.lo)) : Json()},
              {"reduction_hi", last.has_value() ? RJson(RankedR(last.hi)) : Json()},
              {"tasks_to_r10", JsonNumber(row[5])},
              {"tasks_to_r20", JsonNumber(row[6])},
              {"seconds", row[7]},
              {"learning_runs", JsonNumber(row[8])},
              {"model_per_plant_run", JsonNumber(row[9])},
              {"refinement", RefinementJson(rj)}};
}

// comparison.csv (deterministic: the same for any --jobs), comparison.md (with the
// wall-clock seconds, the intervals, the paired differences) and the table as JSON.
Json WriteComparisonTable(const std::string& out_dir, const Scene& scene,
                          const std::vector<CompareJob>& all, const ComparisonStats& stats) {
  const std::vector<std::vector<const RunResult*>> by_learner = ByLearner(scene, all);
  std::size_t refined = 0;
  for (const auto& runs : by_learner) refined = std::max(refined, RefinementMedians(runs).size());
  std::vector<std::vector<double>> rows;
  bool model = false;  // a learner of the comparison runs a model: the table shows its cost
  for (std::size_t l = 0; l < scene.compare_learners.size(); ++l) {
    rows.push_back(ComparisonRow(all, l));
    model = model || rows.back()[8] > 0;
  }
  std::ofstream md(out_dir + "/comparison.md");
  WriteTableHeader(md, scene, stats, refined, model);
  CsvWriter csv(out_dir + "/comparison.csv", TableColumns(refined));
  Json table = Json::array();
  for (std::size_t l = 0; l < scene.compare_learners.size(); ++l)
    table.push_back(
        WriteTableRow(l, scene, rows[l], by_learner[l], stats, refined, model, md, &csv));
  csv.Close();
  const std::vector<RunsSeries> series = ComparisonSeries(scene, by_learner, stats);
  md << "\nHeld-out R (median over seeds [95 % interval]) within a budget of learning runs:\n\n"
     << BudgetTable(series, [&](std::size_t l, double budget) {
          return IntervalCell(stats.WithinBudget(l, budget), 3);
        });
  md << "\nPaired differences (the same draws of seeds and held-out tasks for both learners): "
        "the ratio of their R and the probability that a does better than b on a seed's "
        "held-out task, P(a > b), with 95 % intervals; **not resolved** where the ratio's "
        "interval includes 1. A budget at which neither learner of a pair spent more than at the "
        "row above is left out (comparison_pairs.csv has every one):\n\n"
     << stats.WritePairs(out_dir, RunBudgets(series));
  PlotReductionAgainstRuns(
      out_dir, "comparison_runs",
      scene.name + ": held-out R (median over seeds, 95 % interval) against learning runs", series);
  return table;
}

// comparison_curves.csv and its plot: median and range over seeds of ‖Y(k)‖, smoothed
// over 10 tasks.
void WriteComparisonCurves(const std::string& out_dir, const Scene& scene,
                           const std::vector<CompareJob>& all, std::size_t seeds) {
  std::vector<std::string> header = {"k"};
  for (const LearnerSpec& spec : scene.compare_learners) {
    for (const char* s : {"_median", "_min", "_max"}) header.push_back(spec.label + s);
  }
  CsvWriter curves(out_dir + "/comparison_curves.csv", header);
  bool drawable = false;  // a finite ‖Y‖ to draw on the log axis
  std::vector<double> row(header.size());
  for (int k = 0; k < scene.task_count; ++k) {
    row[0] = k + 1;
    const int lo = std::max(0, k - 9);
    for (std::size_t l = 0; l < scene.compare_learners.size(); ++l) {
      std::vector<double> v;
      for (const CompareJob& job : all) {
        if (job.learner != l) continue;
        const std::vector<double>& y = job.result.online_norm_y;
        v.push_back(std::accumulate(y.begin() + lo, y.begin() + k + 1, 0.0) / (k - lo + 1));
      }
      MedianAndRange(std::move(v), &row[1 + 3 * l]);
    }
    for (std::size_t i = 1; i < row.size(); ++i) drawable = drawable || std::isfinite(row[i]);
    curves.Row(row.data());
  }
  curves.Close();
  std::ostringstream gp;
  gp << "set title "
     << GnuplotQuote(scene.name + ": online ‖Y‖ (10-task mean), median and range over " +
                     std::to_string(seeds) + " seeds")
     << "\nset xlabel 'task k'\nset ylabel '‖Y‖'\nset logscale y\nset grid\nset key outside right "
        "top\n"
     << "set style fill transparent solid 0.2 noborder\nplot "
     << BandPlot("comparison_curves.csv", scene.compare_learners, "lines");
  if (drawable) Plot(out_dir, "comparison_curves", gp.str());  // every task diverged: no picture
}

}  // namespace

std::string CompareRunName(const std::string& label, std::uint64_t seed) {
  return SafeName(label) + "_seed=" + std::to_string(seed);
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void MedianAndRange(std::vector<double> v, double* out) {
  out[1] = v.empty() ? NAN : *std::min_element(v.begin(), v.end());
  out[2] = v.empty() ? NAN : *std::max_element(v.begin(), v.end());
  out[0] = Median(std::move(v));
}

void PrecomputeOffline(const Scene& scene, int jobs, const std::string& cache_dir) {
  const std::unique_ptr<Plant> plant = MakePlant(scene.plant, 0);
  CheckComparison(scene, *plant);
  PrecomputeOfflineOn(scene, *plant, jobs, cache_dir);
}

Json WriteComparisonOfRuns(const Scene& scene, const std::string& out_dir,
                           const std::vector<std::vector<std::string>>& dirs) {
  std::vector<CompareJob> all;
  for (std::size_t l = 0; l < dirs.size(); ++l) {
    for (std::size_t s = 0; s < dirs[l].size(); ++s) {
      CompareJob job{l, s, LoadRunResult(dirs[l][s]), 0};
      job.seconds = job.result.timing.value("total_s", 0.0);
      all.push_back(std::move(job));
    }
  }
  std::vector<std::string> labels;
  std::vector<bool> oracle;
  for (const LearnerSpec& spec : scene.compare_learners) {
    labels.push_back(spec.label);
    oracle.push_back(TraitsOfLearner(spec.name).oracle);
  }
  const ComparisonStats stats(ByLearner(scene, all), labels, oracle, scene.compare_baseline);
  WriteHeldoutComparison(out_dir, scene, ByLearner(scene, all), stats);
  Json table = WriteComparisonTable(out_dir, scene, all, stats);
  stats.WriteProfile(out_dir,
                     scene.name + ": performance profiles at the last checkpoint, over " +
                         std::to_string(stats.seeds()) + " seeds",
                     LearnerColors(labels.size()));
  WriteComparisonCurves(out_dir, scene, all, dirs.front().size());
  return table;
}

}  // namespace taskff
