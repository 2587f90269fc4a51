#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "src/experiments/comparison.h"
#include "src/experiments/comparison_stats.h"
#include "src/experiments/run_folder.h"
#include "src/experiments/scene.h"
#include "src/experiments/sweep.h"
#include "src/io/files.h"
#include "src/io/plot.h"
#include "src/io/text.h"

// taskff collect: the figures of the finished cells of a sweep folder, as sweep.csv,
// sweep.md and a plot per grid field (and the comparison files for learners × seeds).
namespace taskff {

namespace fs = std::filesystem;

namespace {

// What collect reads of a finished cell, checked once.
struct CellResult {
  const SweepCell* cell;
  std::map<int, double> reduction_at;  // held-out R by checkpoint
  double reduction, first10,
      last50;  // the final R, the online mean ‖Y‖ of the first 10 and last 50 tasks
  double total_s;
  LearningRuns runs;               // what the learner spent in all (an oracle too)
  std::vector<double> refinement;  // R_1 … R_J of the new-task refinement, if any
  std::vector<double> final_y0 = {}, final_y = {};  // ‖Y‖ per held-out task, last checkpoint
};

// A figure of summary.json: a number, or "nan", "inf", "-inf" as the run writes them.
double Figure(const Json& j) {
  if (j.is_number()) return j.get<double>();
  if (j == "nan") return NAN;
  if (j == "inf") return INFINITY;
  if (j == "-inf") return -INFINITY;
  throw std::invalid_argument("not a number: " + j.dump());
}

// The figures of a done cell; a damaged summary.json or timing.json is an input error
// naming the cell, not an internal one.
CellResult ReadCell(const std::string& dir, const SweepCell& cell, const Json& summary) {
  const std::string what = "sweep cell '" + cell.name + "'";
  try {
    CellResult r{&cell, {}, RankedR(Figure(summary.at("reduction"))), 0, 0, 0, {}, {}};
    r.runs = LearningRuns::FromJson(summary.at("plant_runs"));
    const Json refinement = summary.at("heldout").value("refinement", Json::object());
    for (std::size_t j = 1; j <= refinement.size(); ++j)
      r.refinement.push_back(RankedR(Figure(refinement.at(std::to_string(j)))));
    for (const auto& kv : summary.at("reduction_at").items()) {
      double at = 0;
      if (!ParseDouble(kv.key(), &at) || at < 0 || at != std::floor(at) || at > 1e9)
        throw std::invalid_argument("a checkpoint named " + kv.key());
      r.reduction_at[static_cast<int>(at)] = RankedR(Figure(kv.value()));
    }
    const Json& on = summary.at("online");
    r.first10 = Figure(on.at("mean_norm_y_first10"));
    r.last50 = Figure(on.at("mean_norm_y_last50"));
    const RunResult run = LoadRunResult(CellDir(dir, cell));  // every file checked against its seal
    r.total_s = Figure(run.timing.at("total_s"));
    r.final_y0 = run.checkpoints.back().norm_y0;
    r.final_y = run.checkpoints.back().norm_y;
    return r;
  } catch (const Json::exception& e) {
    throw std::invalid_argument(what + ": summary.json or timing.json is damaged (" + e.what() +
                                ")");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": summary.json or timing.json is damaged (" + e.what() +
                                ")");
  }
}

// A CSV field: quoted, its quotes doubled, when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

CellStatus StatusOfCell(const std::string& dir, const SweepPlan& plan, const SweepCell& cell,
                        Json* summary) {
  const std::string out = CellDir(dir, cell);
  const Scene scene = CellScene(plan, cell);
  std::string damage, stale;
  if (fs::exists(out) && StatusOfRun(out, scene, &damage, &stale) == RunStatus::kDone) {
    *summary = Json::parse(ReadRunFile(out, "summary.json"));  // checked by StatusOfRun already
    return CellStatus::kDone;
  }
  if (!damage.empty()) throw std::invalid_argument("sweep cell '" + cell.name + "': " + damage);
  if (!stale.empty())
    throw std::invalid_argument("sweep cell '" + cell.name + "' is not of the arm it names: " +
                                stale + "; run the sweep again to redo it");
  if (LogEndsInError(out + ".log")) return CellStatus::kFailed;
  return fs::exists(out) || fs::exists(out + ".log") ? CellStatus::kUnfinished
                                                     : CellStatus::kMissing;
}

std::vector<int> CheckpointsOf(const std::vector<CellResult>& done) {
  std::set<int> at;
  for (const CellResult& r : done) {
    for (const auto& kv : r.reduction_at) at.insert(kv.first);
  }
  return {at.begin(), at.end()};
}

// The most refinement runs of any cell (0: none refined).
std::size_t RefinementsOf(const std::vector<CellResult>& done) {
  std::size_t j = 0;
  for (const CellResult& r : done) j = std::max(j, r.refinement.size());
  return j;
}

void WriteSweepCsv(const std::string& dir, const SweepPlan& plan,
                   const std::vector<CellResult>& done) {
  const std::vector<int> at = CheckpointsOf(done);
  std::ostringstream s;
  s << "cell";
  for (const GridField& g : plan.grid) s << "," << g.field;
  s << ",learner,seed";
  for (int t : at) s << ",R_at_" << t;
  s << ",R_final,online_mean_norm_y_first10,online_mean_norm_y_last50";
  s << ",runs_online,runs_probe,runs_offline,runs_model";
  const std::size_t refined = RefinementsOf(done);
  for (std::size_t j = 1; j <= refined; ++j) s << ",R_refined_" << j;
  s << ",total_s\n";  // last: the one column that differs between two runs of a cell
  for (const CellResult& r : done) {
    s << r.cell->name;
    for (const std::string& v : r.cell->values) s << "," << CsvField(v);
    s << "," << CsvField(r.cell->learner) << "," << r.cell->seed;
    for (int t : at) s << "," << (r.reduction_at.count(t) ? RField(r.reduction_at.at(t)) : "");
    s << "," << RField(r.reduction) << "," << FormatDouble(r.first10) << ","
      << FormatDouble(r.last50);
    s << "," << r.runs.online << "," << r.runs.probe << "," << r.runs.offline << ","
      << r.runs.model;
    for (std::size_t j = 0; j < refined; ++j)
      s << "," << (j < r.refinement.size() ? RField(r.refinement[j]) : "");
    s << "," << FormatDouble(r.total_s) << "\n";
  }
  WriteFileDurably(dir + "/sweep.csv", s.str());
}

// Groups the finished cells by key (in plan order); each group's final R.
template <class Key>
std::vector<std::pair<Key, std::vector<const CellResult*>>> GroupBy(
    const std::vector<CellResult>& done, Key (*key)(const CellResult&)) {
  std::vector<std::pair<Key, std::vector<const CellResult*>>> groups;
  for (const CellResult& r : done) {
    const Key k = key(r);
    auto it =
        std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == k; });
    if (it == groups.end()) it = groups.insert(groups.end(), {k, {}});
    it->second.push_back(&r);
  }
  return groups;
}

std::vector<std::string> SettingKey(const CellResult& r) {
  std::vector<std::string> k = r.cell->values;
  k.push_back(r.cell->learner);
  return k;
}

std::vector<double> FinalR(const std::vector<const CellResult*>& cells, int at = -1) {
  std::vector<double> r;
  for (const CellResult* c : cells) {
    if (at < 0)
      r.push_back(c->reduction);
    else if (c->reduction_at.count(at))
      r.push_back(c->reduction_at.at(at));
  }
  return r;
}

// The median learning runs of cells (a whole number when the cells agree).
std::string RunsCell(const std::vector<const CellResult*>& cells) {
  std::vector<double> runs;
  for (const CellResult* c : cells) runs.push_back(static_cast<double>(c->runs.total()));
  return FormatCount(Median(runs));
}

// R_j of the cells that were refined that far.
std::vector<double> RefinedR(const std::vector<const CellResult*>& cells, std::size_t j) {
  std::vector<double> r;
  for (const CellResult* c : cells)
    if (c->refinement.size() >= j) r.push_back(c->refinement[j - 1]);
  return r;
}

// The final R of a group of cells (its seeds) with its 95 % interval (comparison_stats.h),
// or no interval where the cells' held-out sets differ in size.
std::string FinalRCell(const std::vector<const CellResult*>& cells) {
  const std::size_t n = cells.front()->final_y.size();
  for (const CellResult* c : cells)
    if (c->final_y.size() != n || c->final_y0.size() != n || n == 0) return "—";
  HeldoutCells h{
      Eigen::MatrixXd(static_cast<Eigen::Index>(cells.size()), static_cast<Eigen::Index>(n)),
      Eigen::MatrixXd(static_cast<Eigen::Index>(cells.size()), static_cast<Eigen::Index>(n))};
  for (std::size_t s = 0; s < cells.size(); ++s)
    for (std::size_t t = 0; t < n; ++t) {
      h.y0(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(t)) = cells[s]->final_y0[t];
      h.y(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(t)) = cells[s]->final_y[t];
    }
  return IntervalCell(
      PairedBootstrap(static_cast<int>(cells.size()), static_cast<int>(n)).Reduction(h));
}

void WriteSweepMd(const std::string& dir, const SweepPlan& plan,
                  const std::vector<CellResult>& done, const CollectReport& report) {
  const std::vector<int> at = CheckpointsOf(done);
  std::string table = "|";
  for (const GridField& g : plan.grid) table += " " + g.field + " |";
  table += " learner | seeds | R final, median [95 %] | R min–max | learning runs (median) |";
  const std::size_t refined = RefinementsOf(done);
  for (std::size_t j = 2; j <= refined; ++j) table += " R_" + std::to_string(j) + " (median) |";
  for (int t : at) table += " R at " + std::to_string(t) + " (median) |";
  table += "\n|";
  for (std::size_t i = 0; i < plan.grid.size() + 5 + (refined > 1 ? refined - 1 : 0) + at.size();
       ++i)
    table += "---|";
  table += "\n";
  for (const auto& g : GroupBy(done, &SettingKey)) {
    double r[3];
    MedianAndRange(FinalR(g.second), r);
    std::ostringstream row;
    row << "|";
    for (std::size_t f = 0; f < plan.grid.size(); ++f) row << " " << g.first[f] << " |";
    row << " " << g.first.back() << " | " << g.second.size() << " | " << FinalRCell(g.second)
        << " | " << RCell(r[1], 2) << "–" << RCell(r[2], 2) << " | " << RunsCell(g.second) << " |";
    for (std::size_t j = 2; j <= refined; ++j)
      row << " " << RCell(Median(RefinedR(g.second, j)), 2) << " |";
    for (int t : at) row << " " << RCell(Median(FinalR(g.second, t)), 2) << " |";
    table += row.str() + "\n";
  }
  table += std::string("\nR final: the median over the seeds of a setting, with ") +
           kSeedIntervalsText + "; fewer than five seeds make it unreliable.\n";
  table += "\n" + std::to_string(report.done) + " of " + std::to_string(plan.cells.size()) +
           " cells done.";
  if (!report.left_out.empty()) {
    table += " Left out (not counted):\n";
    for (const auto& l : report.left_out)
      table += "- " + l.first + ": " + ToString(l.second) + "\n";
  } else {
    table += "\n";
  }
  WriteFileDurably(dir + "/sweep.md", table);
}

bool IsNumber(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// The rows "value,median,min,max" of one learner's finished cells along grid field f.
std::string FieldRows(const SweepPlan& plan, const std::vector<CellResult>& done, std::size_t f,
                      const std::string& learner, bool numeric) {
  const GridField& g = plan.grid[f];
  std::ostringstream rows;
  for (std::size_t i = 0; i < g.values.size(); ++i) {
    std::vector<const CellResult*> cells;
    for (const CellResult& r : done) {
      if (r.cell->values[f] == g.values[i] && r.cell->learner == learner) cells.push_back(&r);
    }
    if (cells.empty()) continue;
    double r[3];
    MedianAndRange(FinalR(cells), r);
    rows << (numeric ? g.values[i] : std::to_string(i)) << "," << RField(r[0]) << ","
         << RField(r[1]) << "," << RField(r[2]) << "\n";
  }
  return rows.str();
}

// sweep_<field>.csv/.gp/.png: median final R and its min–max band against the field's
// value, one line per learner, over every other field and seed. The band pools settings, so
// it is a range, not an interval: each setting's interval over its seeds is in sweep.md.
void PlotField(const std::string& dir, const SweepPlan& plan, const std::vector<CellResult>& done,
               std::size_t f) {
  const GridField& g = plan.grid[f];
  const bool numeric = std::all_of(g.values.begin(), g.values.end(), IsNumber);
  const std::string name = "sweep_" + SafeName(g.field);
  std::ostringstream data, script;
  script << "set title " << GnuplotQuote(g.field) << " noenhanced\nset xlabel "
         << GnuplotQuote(g.field) << " noenhanced\n"
         << "set ylabel 'held-out R (median, min–max over seeds"
         << (plan.grid.size() > 1 ? " and the other fields" : "")
         << "; intervals per setting: sweep.md)'\nset key top left noenhanced\n"
         << "set style fill transparent solid 0.2 noborder\nset offsets graph 0.05, graph 0.05, 0, "
            "0\n";
  if (numeric && std::all_of(g.values.begin(), g.values.end(),
                             [](const std::string& v) { return std::stod(v) > 0; })) {
    script << "set logscale x\nset format x '%g'\n";
  }
  if (!numeric) {
    script << "set xtics (";
    for (std::size_t i = 0; i < g.values.size(); ++i)
      script << (i ? ", " : "") << GnuplotQuote(g.values[i]) << " " << i;
    script << ")\nset xrange [-0.5:" << g.values.size() - 0.5 << "]\n";
  }
  // One data block per learner with results, indexed in the order written: gnuplot merges
  // the separators of an empty block (and skips comment lines), so a block left empty
  // would shift every later learner's data under the earlier one's title.
  int blocks = 0;
  for (std::size_t l = 0; l < plan.learners.size(); ++l) {
    const std::string rows = FieldRows(plan, done, f, plan.learners[l], numeric);
    if (rows.empty()) continue;            // no finished cell of this learner: not drawn
    data << "# learner " << l + 1 << "\n"  // a comment line: a label with a newline must not end it
         << rows << "\n\n";
    script << (blocks ? ", " : "plot ") << GnuplotQuote(name + ".dat") << " index " << blocks
           << " using 1:3:4 with filledcurves lc " << l + 1 << " notitle, '' index " << blocks
           << " using 1:2 with linespoints lw 2 lc " << l + 1 << " title "
           << GnuplotQuote(plan.learners[l]);
    ++blocks;
  }
  if (blocks == 0) return;  // nothing finished to draw
  WriteFileDurably(dir + "/" + name + ".dat", data.str());
  Plot(dir, name, script.str() + "\n");
}

// A sweep over learners × seeds alone is a comparison: once every cell is done, the
// comparison files of `taskff compare` too.
void WriteComparisonIfComplete(const std::string& dir, const SweepPlan& plan,
                               CollectReport* report) {
  const Scene scene = SceneWith(plan.scene, plan.base_settings, plan.scene_file);
  if (!plan.grid.empty() || scene.compare_learners.empty() || !report->left_out.empty()) return;
  std::vector<std::vector<std::string>> dirs(plan.learners.size());
  for (std::size_t i = 0; i < plan.cells.size(); ++i)
    dirs[i / plan.seeds.size()].push_back(CellDir(dir, plan.cells[i]));
  report->comparison = WriteComparisonOfRuns(scene, dir, dirs);
}

}  // namespace

CollectReport CollectSweep(const std::string& dir) {
  const SweepPlan plan = ReadSweepPlan(dir);
  CollectReport report;
  std::vector<CellResult> done;
  for (const SweepCell& cell : plan.cells) {
    Json summary;
    const CellStatus status = StatusOfCell(dir, plan, cell, &summary);
    if (status != CellStatus::kDone) {
      report.left_out.emplace_back(cell.name, status);
      continue;
    }
    done.push_back(ReadCell(dir, cell, summary));
  }
  report.done = static_cast<int>(done.size());
  for (const CellResult& r : done) report.diverged += r.reduction == kDivergedR ? 1 : 0;
  WriteSweepCsv(dir, plan, done);
  WriteSweepMd(dir, plan, done, report);
  if (!done.empty()) {
    for (std::size_t f = 0; f < plan.grid.size(); ++f) PlotField(dir, plan, done, f);
  }
  WriteComparisonIfComplete(dir, plan, &report);
  return report;
}

}  // namespace taskff
