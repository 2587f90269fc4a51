// The table of a bench protocol's stored baselines (bench.h): each baseline's R within every
// budget and R_J, and its fraction of the arm's per-task ceiling, from the stored runs alone
// (nothing is run): what a scorecard pairs a learner with, at the protocol's own budgets.
#include <cmath>
#include <optional>
#include <sstream>

#include "src/experiments/bench.h"
#include "src/experiments/comparison_stats.h"
#include "src/experiments/run_folder.h"
#include "src/io/csv.h"
#include "src/io/files.h"
#include "src/io/text.h"

namespace taskff {

namespace {

// The stored runs of arm's baselines: [baseline][seed].
std::vector<std::vector<RunResult>> StoredRuns(const BenchProtocol& p, const BenchArm& arm) {
  std::vector<std::vector<RunResult>> runs;
  for (const Json& learner : arm.baselines) {
    runs.emplace_back();
    for (const std::uint64_t seed : p.seeds)
      runs.back().push_back(LoadRunResult(p.BaselinesDir() + "/" + arm.name + "/" +
                                          CompareRunName(learner.at("label"), seed)));
  }
  return runs;
}

// One arm's rows of both tables (R, fraction of the ceiling) and of the CSV.
void ArmRows(const BenchProtocol& p, std::size_t index, std::ostream& r_md,
             std::ostream& fraction_md, CsvWriter* csv) {
  const BenchArm& arm = p.arms[index];
  const std::vector<std::vector<RunResult>> stored = StoredRuns(p, arm);
  std::vector<std::vector<const RunResult*>> runs;
  std::vector<std::string> labels;
  std::vector<bool> oracle;
  std::optional<std::size_t> ceiling;
  for (std::size_t k = 0; k < stored.size(); ++k) {
    runs.emplace_back();
    for (const RunResult& r : stored[k]) runs.back().push_back(&r);
    labels.push_back(arm.baselines[k].at("label"));
    oracle.push_back(arm.baselines[k].value("name", "") == "ceiling");
    if (oracle.back()) ceiling = k;
  }
  const ComparisonStats stats(runs, labels, oracle, 0, 2000, kBenchBootstrapSeed + index);
  const auto j = static_cast<std::size_t>(p.refine);
  for (std::size_t k = 0; k < labels.size(); ++k) {
    r_md << "| " << arm.name << " | " << labels[k] << " |";
    fraction_md << "| " << arm.name << " | " << labels[k] << " |";
    for (std::size_t b = 0; b < BenchColumns(p); ++b) {
      const bool refined = b == p.budgets.size();
      const Estimate r = refined ? stats.Refined(k, j) : stats.WithinBudget(k, p.budgets[b]);
      const Estimate fraction = !ceiling  ? Estimate{NAN, NAN, NAN, "no ceiling"}
                                : refined ? stats.RefinedRatio(k, j, *ceiling)
                                          : stats.RatioWithin(k, *ceiling, p.budgets[b]);
      r_md << " " << IntervalCell(r) << " |";
      fraction_md << " " << IntervalCell(fraction) << " |";
      csv->Row({arm.name, labels[k], BenchColumnName(p, b), FormatDoubleOrEmpty(r.value),
                FormatDoubleOrEmpty(r.lo), FormatDoubleOrEmpty(r.hi),
                FormatDoubleOrEmpty(fraction.value), FormatDoubleOrEmpty(fraction.lo),
                FormatDoubleOrEmpty(fraction.hi), r.note});
    }
    r_md << "\n";
    fraction_md << "\n";
  }
}

}  // namespace

std::string WriteBaselinesTable(const BenchProtocol& p, const std::string& out_dir) {
  CheckBaselinesStored(p);
  std::ostringstream head, r_md, fraction_md;
  head << "| arm | learner |";
  for (std::size_t b = 0; b < BenchColumns(p); ++b) head << " " << BenchColumnName(p, b) << " |";
  head << "\n|---|---|";
  for (std::size_t b = 0; b < BenchColumns(p); ++b) head << "---|";
  head << "\n";
  CsvWriter csv(out_dir + "/baselines.csv",
                {"arm", "learner", "at", "value", "lo", "hi", "fraction_of_ceiling", "fraction_lo",
                 "fraction_hi", "note"});
  std::string provenance;
  for (std::size_t k = 0; k < p.arms.size(); ++k) {
    ArmRows(p, k, r_md, fraction_md, &csv);
    provenance = CheckedBaselineJson(p, p.arms[k]).value("provenance", "");
  }
  csv.Close();
  std::ostringstream md;
  md << "# The stored baselines of the bench protocol " << p.name << " v" << p.version << "\n\n"
     << "Protocol " << p.name << " version " << p.version << " (" << p.file << ", FNV-1a 64 "
     << p.checksum << "): seeds " << Json(p.seeds).dump() << ", " << p.heldout_count
     << " held-out tasks per arm. Made by: " << provenance << "\n\n"
     << SeedsNote(static_cast<int>(p.seeds.size()))
     << "R: the held-out mean ‖Y‖ with zero feedforward over that with the learner's, the "
        "median over seeds, at each seed's last checkpoint within the budget (— where a seed "
        "had spent more by its first), with "
     << kSeedIntervalsText << "; R_" << p.refine << " after " << p.refine
     << " runs on each new held-out task. The ceiling is an oracle (each held-out task solved "
        "on its own): its R is the same at every budget.\n\n"
     << head.str() << r_md.str() << "\nThe fraction of the per-task ceiling, paired on the "
     << "same draws:\n\n"
     << head.str() << fraction_md.str();
  WriteFileDurably(out_dir + "/baselines.md", md.str());
  return md.str();
}

}  // namespace taskff
