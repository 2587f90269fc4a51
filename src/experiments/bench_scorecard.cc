// The bench's scorecard (bench.h): the scored learner's runs paired with the stored
// baselines of every arm, the aggregate over arms, the cost, the plots.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "src/experiments/bench.h"
#include "src/experiments/comparison.h"
#include "src/experiments/comparison_stats.h"
#include "src/experiments/run_folder.h"
#include "src/experiments/scene.h"
#include "src/experiments/sweep.h"
#include "src/io/csv.h"
#include "src/io/files.h"
#include "src/io/json_parse.h"
#include "src/io/plot.h"
#include "src/io/text.h"

namespace taskff {

namespace fs = std::filesystem;

namespace {

// One arm's runs: [learner][seed], the scored learner first, then the baselines.
struct ArmRuns {
  std::vector<std::string> labels;
  std::vector<bool> oracle;
  std::vector<std::vector<RunResult>> runs;
  std::string provenance;
  std::size_t ceiling = 0;  // the index of the per-task ceiling (0: none)
};

// A scene's plant section as a run's identity holds it: without the model file's path (the
// folder of a clone), whose content plant_parameters holds (its model_fnv1a64).
Json PlantSection(Json plant) {
  if (plant.is_object()) plant.erase("model_path");
  return plant;
}

// What must be the same for a run to be paired with a baseline's: the plant it ran, its
// task sequence, its held-out set and its seed.
Json Identity(const RunResult& r) {
  const Json& s = r.summary;
  const Json scene = s.value("scene", Json::object());
  return {{"plant", PlantSection(scene.value("plant", Json()))},
          {"plant_parameters", s.value("plant_parameters", Json())},
          {"tasks", scene.value("tasks", Json())},
          {"heldout", scene.value("heldout", Json())},
          {"seed", s.value("seed", Json())}};
}

std::string FirstDifference(const Json& a, const Json& b, const std::string& at = "") {
  if (a.is_object() && b.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) return at + k + " (absent from the baseline)";
      const std::string d = FirstDifference(v, b.at(k), at + k + ".");
      if (!d.empty()) return d;
    }
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) return at + k + " (absent from this run)";
    return "";
  }
  if (a == b) return "";
  return at.empty() ? "the value"
                    : at.substr(0, at.size() - 1) + " = " + a.dump() + " here, " + b.dump() +
                          " in the baseline";
}

}  // namespace

Json CheckedBaselineJson(const BenchProtocol& p, const BenchArm& arm) {
  const std::string file = p.BaselinesDir() + "/" + arm.name + "/baseline.json";
  if (!fs::is_regular_file(file))
    throw std::invalid_argument("bench: no stored baselines of arm '" + arm.name + "' (" + file +
                                "): make them with tools/bench_baselines.sh " + p.name);
  const Json b = ParseJson(ReadTextFile(file), "'" + file + "'");
  const Json want = {{"name", p.name}, {"version", p.version}, {"fnv1a64", p.checksum}};
  if (b.value("format", "") != "taskff-bench-baseline" || b.value("protocol", Json()) != want)
    throw std::invalid_argument("bench: the stored baselines '" + file + "' were made under " +
                                b.value("protocol", Json()).dump() + ", not this protocol " +
                                want.dump() + ": make them again (tools/bench_baselines.sh " +
                                p.name + ")");
  return b;
}

void CheckBaselinesStored(const BenchProtocol& p) {
  for (const BenchArm& arm : p.arms) {
    CheckedBaselineJson(p, arm);
    // The arm as its scene gives it now against the first baseline's first seed (the seed
    // apart: each cell has its own).
    const Scene scene = LoadScene(arm.scene, BenchSettings(p, arm, arm.baselines));
    const Json now = {{"plant", PlantSection(scene.json.value("plant", Json()))},
                      {"plant_parameters", MakePlant(scene.plant, 0)->parameters()},
                      {"tasks", scene.json.value("tasks", Json())},
                      {"heldout", scene.json.value("heldout", Json())}};
    const std::string cell =
        p.BaselinesDir() + "/" + arm.name + "/" +
        CompareRunName(arm.baselines.at(0).at("label").get<std::string>(), p.seeds.at(0));
    Json stored = Identity(LoadRunResult(cell));
    stored.erase("seed");
    const std::string d = FirstDifference(now, stored);
    if (!d.empty())
      throw std::invalid_argument("bench: arm '" + arm.name + "': the stored baselines (" + cell +
                                  ") are not on the arm's plant and tasks as its scene gives " +
                                  "them now: " + d +
                                  ": make them again (tools/bench_baselines.sh " + p.name + ")");
  }
}

namespace {

// The stored baselines of arm, checked against the protocol and the scored runs.
void ReadBaselines(const BenchProtocol& p, const BenchArm& arm, ArmRuns* a) {
  const std::string dir = p.BaselinesDir() + "/" + arm.name;
  const Json b = CheckedBaselineJson(p, arm);
  a->provenance = b.value("provenance", "");
  for (const Json& learner : arm.baselines) {
    a->labels.push_back(learner.at("label").get<std::string>());
    a->oracle.push_back(learner.value("name", "") == "ceiling");
    if (a->oracle.back()) a->ceiling = a->labels.size() - 1;
    a->runs.emplace_back();
    for (std::size_t s = 0; s < p.seeds.size(); ++s) {
      const std::string cell = dir + "/" + CompareRunName(a->labels.back(), p.seeds[s]);
      a->runs.back().push_back(LoadRunResult(cell));
      const std::string d = FirstDifference(Identity(a->runs[0][s]), Identity(a->runs.back()[s]));
      if (!d.empty())
        throw std::invalid_argument("bench: arm '" + arm.name + "', seed " +
                                    std::to_string(p.seeds[s]) + ": the run is not on the " +
                                    "baseline's plant and tasks (" + cell + "): " + d);
    }
  }
}

ArmRuns LoadArm(const BenchFolder& f, const BenchArm& arm, const std::string& out_dir) {
  ArmRuns a;
  const Json& learner = f.learners.at(0);
  a.labels.push_back(learner.at("label").get<std::string>());
  a.oracle.push_back(learner.value("name", "") == "ceiling");
  a.runs.emplace_back();
  const std::string dir = out_dir + "/" + arm.name;
  const SweepPlan plan = ReadSweepPlan(dir);  // its cells, by seed (one learner: no label)
  for (const std::uint64_t seed : f.protocol.seeds)
    for (const SweepCell& cell : plan.cells)
      if (cell.seed == seed) a.runs[0].push_back(LoadRunResult(CellDir(dir, cell)));
  if (a.runs[0].size() != f.protocol.seeds.size())
    throw std::invalid_argument("bench: '" + dir + "' does not hold a run of every seed");
  ReadBaselines(f.protocol, arm, &a);
  return a;
}

// rliable's interquartile mean: the mean of what is left after a quarter of the values (rounded
// down) is cut from each end; NaN if any is.
double Iqm(std::vector<double> v) {
  if (std::any_of(v.begin(), v.end(), [](double x) { return std::isnan(x); })) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t cut = v.size() / 4;
  double sum = 0;
  for (std::size_t i = cut; i + cut < v.size(); ++i) sum += v[i];
  return sum / static_cast<double>(v.size() - 2 * cut);
}

std::string Verdict(const Estimate& ratio) {
  const std::string r = Resolved(ratio);
  return r == "a better" ? "better" : r == "b better" ? "worse" : r;
}

std::string ScoreCell(const Estimate& e) { return IntervalCell(e, 3); }

// The head of an arm's table: a column per baseline's ratio.
std::string ArmTableHead(const BenchArm& arm, const ArmRuns& a) {
  std::ostringstream md;
  md << "\n### " << arm.name << "\n\n| at | R [95 %] | of the ceiling [95 %] |";
  for (std::size_t k = 1; k < a.labels.size(); ++k) md << " ÷ " << a.labels[k] << " |";
  md << "\n|---|---|---|";
  for (std::size_t k = 1; k < a.labels.size(); ++k) md << "---|";
  md << "\n";
  return md.str();
}

// One arm's part of the scorecard: its table (returned), its CSV rows, its profile plot and
// the fraction of the ceiling within each budget on every resample (into fractions[b]).
std::string ArmSection(const BenchProtocol& p, const BenchArm& arm, std::size_t index,
                       const ArmRuns& a, const std::string& out_dir, CsvWriter* csv,
                       std::vector<std::vector<std::vector<double>>>* fractions,
                       std::vector<std::vector<double>>* points) {
  std::vector<std::vector<const RunResult*>> runs;
  for (const auto& l : a.runs) {
    runs.emplace_back();
    for (const RunResult& r : l) runs.back().push_back(&r);
  }
  const ComparisonStats stats(runs, a.labels, a.oracle, 0, 2000, kBenchBootstrapSeed + index);
  std::ostringstream md;
  md << ArmTableHead(arm, a);
  for (std::size_t b = 0; b < BenchColumns(p); ++b) {
    const bool refined = b == p.budgets.size();
    const std::optional<double> budget =
        refined ? std::nullopt : std::optional<double>(p.budgets[b]);
    const std::string at = BenchColumnName(p, b);
    const Estimate r = refined ? stats.Refined(0, static_cast<std::size_t>(p.refine))
                               : stats.WithinBudget(0, *budget);
    const Estimate fraction =
        a.ceiling == 0 ? Estimate{NAN, NAN, NAN, "no ceiling"}
        : refined      ? stats.RefinedRatio(0, static_cast<std::size_t>(p.refine), a.ceiling)
                       : stats.RatioWithin(0, a.ceiling, budget);
    if (!refined) {
      (*fractions)[b].push_back(a.ceiling == 0
                                    ? std::vector<double>()
                                    : stats.RatioDistributionWithin(0, a.ceiling, budget));
      (*points)[b].push_back(fraction.value);
    }
    csv->Row({"score", arm.name, at, a.labels[0], FormatDoubleOrEmpty(r.value),
              FormatDoubleOrEmpty(r.lo), FormatDoubleOrEmpty(r.hi),
              FormatDoubleOrEmpty(fraction.value), FormatDoubleOrEmpty(fraction.lo),
              FormatDoubleOrEmpty(fraction.hi), "", "", "", "", r.note});
    md << "| " << at << " | " << ScoreCell(r) << " | " << ScoreCell(fraction) << " |";
    for (std::size_t k = 1; k < a.labels.size(); ++k) {
      const Estimate ratio = refined ? stats.RefinedRatio(0, static_cast<std::size_t>(p.refine), k)
                                     : stats.RatioWithin(0, k, budget);
      const Estimate pi =
          refined ? Estimate{NAN, NAN, NAN, ""} : stats.ImprovementWithin(0, k, budget);
      csv->Row({"pair", arm.name, at, a.labels[k], FormatDoubleOrEmpty(ratio.value),
                FormatDoubleOrEmpty(ratio.lo), FormatDoubleOrEmpty(ratio.hi), "", "", "",
                FormatDoubleOrEmpty(pi.value), FormatDoubleOrEmpty(pi.lo),
                FormatDoubleOrEmpty(pi.hi), Verdict(ratio), ratio.note});
      md << " " << ScoreCell(ratio) << " " << Verdict(ratio) << " |";
    }
    md << "\n";
  }
  const std::string profiles = out_dir + "/profiles/" + arm.name;
  fs::create_directories(profiles);
  std::vector<std::string> colors;
  for (std::size_t k = 0; k < a.labels.size(); ++k) colors.push_back(SeriesColor(k));
  stats.WriteProfile(profiles, "performance profile, " + arm.name + " (last checkpoint)", colors);
  md << "\nPerformance profile: [profiles/" << arm.name << "/comparison_profile.png](profiles/"
     << arm.name << "/comparison_profile.png). Baselines: " << a.provenance << "\n";
  return md.str();
}

// The cost of the scored learner on an arm: median learning and held-out runs over seeds,
// model runs and seconds of one core summed over seeds.
std::string CostRow(const BenchArm& arm, const ArmRuns& a) {
  std::vector<double> learning, heldout;
  double model = 0, seconds = 0;
  for (const RunResult& r : a.runs[0]) {
    learning.push_back(static_cast<double>(r.plant_runs.learning.total()));
    heldout.push_back(static_cast<double>(r.plant_runs.heldout));
    model += static_cast<double>(r.plant_runs.learning.model);
    seconds += r.timing.value("total_s", 0.0);
  }
  return "| " + arm.name + " | " + FormatCount(Median(learning)) + " | " +
         FormatCount(Median(heldout)) + " | " + FormatCount(model) + " | " +
         FormatSignificant(seconds, 3) + " |\n";
}

// The aggregate over arms within each budget: the IQM of the fraction of the ceiling.
std::string Aggregate(const BenchProtocol& p,
                      const std::vector<std::vector<std::vector<double>>>& fractions,
                      const std::vector<std::vector<double>>& points, CsvWriter* csv) {
  std::ostringstream md;
  md << "| within | IQM over arms of the fraction of the ceiling [95 %] | median over arms |\n"
        "|---|---|---|\n";
  for (std::size_t b = 0; b < p.budgets.size(); ++b) {
    Estimate e{Iqm(points[b]), NAN, NAN, ""};
    const bool whole = std::all_of(fractions[b].begin(), fractions[b].end(),
                                   [](const std::vector<double>& d) { return !d.empty(); });
    if (whole && !std::isnan(e.value)) {
      std::vector<double> draws;
      for (std::size_t r = 0; r < fractions[b][0].size(); ++r) {
        std::vector<double> v;
        for (const auto& arm : fractions[b]) v.push_back(arm[r]);
        const double x = Iqm(v);
        if (!std::isnan(x)) draws.push_back(x);
      }
      PercentileInterval(&draws, &e.lo, &e.hi);
    }
    const std::string at = FormatCount(p.budgets[b]) + " learning runs";
    csv->Row({"aggregate", "all", "within " + at, "iqm", "", "", "", FormatDoubleOrEmpty(e.value),
              FormatDoubleOrEmpty(e.lo), FormatDoubleOrEmpty(e.hi), "", "", "", "", ""});
    md << "| " << at << " | " << ScoreCell(e) << " | " << FormatSignificant(Median(points[b]), 3)
       << " |\n";
  }
  return md.str();
}

void PlotFractions(const BenchProtocol& p, const std::vector<std::vector<double>>& points,
                   const std::string& out_dir) {
  std::ostringstream data, script;
  for (std::size_t b = 0; b < p.budgets.size(); ++b) {
    data << p.budgets[b];
    for (const double x : points[b]) data << "," << (std::isnan(x) ? "NaN" : FormatDouble(x));
    data << "\n";
  }
  WriteFileDurably(out_dir + "/scorecard_fraction.dat", data.str());
  script << "set logscale x\nset xlabel 'learning runs (budget)'\n"
         << "set ylabel 'R / R of the per-task ceiling'\nset key outside right\nset grid\n"
         << "set yrange [0:*]\nplot ";
  for (std::size_t k = 0; k < p.arms.size(); ++k)
    script << (k ? ", " : "") << "'scorecard_fraction.dat' using 1:" << k + 2
           << " with linespoints lw 2 lc " << SeriesColor(k + 1) << " title "
           << GnuplotQuote(p.arms[k].name);
  script << "\n";
  Plot(out_dir, "scorecard_fraction", script.str());
}

}  // namespace

std::string WriteScorecard(const BenchFolder& f, const std::string& out_dir) {
  const BenchProtocol& p = f.protocol;
  std::vector<ArmRuns> arms;
  for (const BenchArm& arm : p.arms) arms.push_back(LoadArm(f, arm, out_dir));
  CsvWriter csv(out_dir + "/scorecard.csv",
                {"kind", "arm", "at", "learner", "value", "lo", "hi", "fraction_of_ceiling",
                 "fraction_lo", "fraction_hi", "p_improvement", "p_lo", "p_hi", "verdict", "note"});
  std::vector<std::vector<std::vector<double>>> fractions(p.budgets.size());
  std::vector<std::vector<double>> points(p.budgets.size());
  std::string sections, cost;
  for (std::size_t k = 0; k < arms.size(); ++k) {
    sections += ArmSection(p, p.arms[k], k, arms[k], out_dir, &csv, &fractions, &points);
    cost += CostRow(p.arms[k], arms[k]);
  }
  const std::string aggregate = Aggregate(p, fractions, points, &csv);
  csv.Close();
  PlotFractions(p, points, out_dir);
  std::ostringstream md;
  md << "# Scorecard: " << arms[0].labels[0] << " on the bench protocol " << p.name << " v"
     << p.version << "\n\n"
     << "Protocol " << p.name << " version " << p.version << " (" << p.file << ", FNV-1a 64 "
     << p.checksum << "): seeds " << Json(p.seeds).dump() << ", " << p.heldout_count
     << " held-out tasks per arm, checkpoints at " << Json(p.checkpoints).dump() << " tasks.\n\n"
     << SeedsNote(static_cast<int>(p.seeds.size()))
     << "R is the held-out mean ‖Y‖ with zero feedforward over that with the learner's, the "
        "median over seeds, at each seed's last checkpoint within the budget, with "
     << kSeedIntervalsText
     << "; ratios are paired on the same draws. \"better\" / \"worse\": the ratio's interval "
        "lies above / below 1.\n\n"
     << "## Over the arms\n\n"
     << aggregate << "\n![fraction of the ceiling against the budget](scorecard_fraction.png)\n\n"
     << "## Per arm\n"
     << sections << "\n## Cost of " << arms[0].labels[0]
     << "\n\n| arm | learning runs (median over seeds) | held-out runs | model runs (sum) | "
        "seconds of one core (sum) |\n|---|---|---|---|---|\n"
     << cost;
  WriteFileDurably(out_dir + "/scorecard.md", md.str());
  return md.str();
}

}  // namespace taskff
