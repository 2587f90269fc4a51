// The bench (docs/bench.md): one learner scored on a fixed, versioned protocol — the arms of
// the family, seeds, a held-out set, checkpoints and budgets of learning runs — against
// stored baselines of the shipped learners on the same tasks, with paired statistics.
//
// A protocol is a file (docs/results/bench/NAME/protocol.json): its name and version, the
// seeds, the held-out tasks per arm, the checkpoints (tasks) and budgets (learning runs),
// the refinement runs per new task, and per arm its scene (plant, task generator, held-out
// seed) and its baseline learners. Every run of the bench is a cell of a comparison per arm
// (sweep.h): the arm's scene with the protocol's settings and the learners to score; so
// cells resume, run on GNU parallel or Slurm from a job list, and are collected as any
// comparison's. A learner scores R within each budget (the last checkpoint within it),
// its fraction of the per-task ceiling, its R_J after J runs on each new held-out task, and
// its ratio to every baseline with a 95 % crossed-bootstrap interval (bootstrap.h), each
// arm's draws its own.
//
// The stored baselines are, per arm, the baseline learners' run folders (the files a
// comparison reads, under the run's seal) and baseline.json: the protocol's name, version
// and checksum they were made under, the plant each seed ran (summary.json's
// plant_parameters and scene), the commit and the command that made them. A scorecard
// never runs a baseline, and refuses one made under another protocol or on another plant.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "src/io/json_util.h"

namespace taskff {

struct BenchArm {
  std::string name;   // a word: the folder of its runs and its baselines
  std::string scene;  // its scene file, absolute
  Json baselines;     // the learner objects of its stored baselines ({label, name, options})
};

struct BenchProtocol {
  std::string file;  // protocol.json, absolute
  std::string name;
  int version = 0;
  std::string checksum;  // FNV-1a 64 of the file's text
  std::vector<std::uint64_t> seeds;
  int heldout_count = 0;
  std::vector<int> checkpoints;  // tasks (0 among them); the last is tasks.count
  std::vector<double> budgets;   // learning runs
  int refine = 1;                // runs per new held-out task at the last checkpoint (R_J)
  std::vector<BenchArm> arms;

  /// The folder of the protocol's stored baselines: per arm, DIR/<arm>/.
  std::string BaselinesDir() const;
};

/// A protocol by name (a folder of bench_dir holding protocol.json) or by the path of its
/// file. Throws std::invalid_argument naming the file and the field for anything out of
/// shape or range (and an unknown name, with the known ones).
BenchProtocol ReadBenchProtocol(const std::string& name_or_file, const std::string& bench_dir);

/// A learner to score: a learner object (JSON text: {"name", "options", "label", "model",
/// "per_arm"}; the label defaults to the name; per_arm: {ARM: options}, added to the options
/// on that arm) or a scene file whose learner it is (labelled by the scene's name).
/// Throws std::invalid_argument naming what is wrong.
Json BenchLearner(const std::string& object_or_scene);

/// The --set settings of arm's comparison of `learners` under the protocol: its seeds,
/// tasks, held-out set, checkpoints, refinement and compare section.
std::vector<std::string> BenchSettings(const BenchProtocol& protocol, const BenchArm& arm,
                                       const Json& learners);

/// What a bench folder (bench.json) holds: the protocol, the learners run and whether they
/// are the protocol's baselines (a store) or learners to score.
struct BenchFolder {
  BenchProtocol protocol;
  Json learners;  // the scored learner objects (one), or null for a store of the baselines
  bool store = false;
  std::string provenance;  // a store's: the commit and command that made it
  Json ToJson() const;
  static BenchFolder FromJson(const Json& j, const std::string& what, const std::string& bench_dir);
};

/// Where a bench writes when no --out is given: out/bench_<protocol>_<label> (the scored
/// learner's label, or "baselines" for a store).
std::string DefaultBenchOut(const BenchFolder& folder);

/// The learner objects the folder's arms run: its learner (with its per_arm options of this
/// arm), or the arm's baselines.
Json BenchLearnersOf(const BenchFolder& folder, const BenchArm& arm);

/// Writes out_dir/bench.json, or checks that the one there is this bench's (else
/// std::invalid_argument: the folder holds another bench).
void WriteBenchJson(const BenchFolder& folder, const std::string& out_dir);

/// The bench run in this process (Python's, with its learners): out_dir claimed, bench.json,
/// every arm's comparison run `jobs` cells at a time (RunComparison: done cells skipped),
/// then the store's baselines stored (returns "") or the scorecard written (returned).
std::string RunBench(const BenchFolder& folder, const std::string& out_dir, int jobs,
                     const std::string& cache_dir);

/// Writes a store's baselines: for every arm, the baseline runs of `out_dir/<arm>/` (every
/// cell done) copied into protocol.BaselinesDir()/<arm>/ with baseline.json; an arm folder
/// there that is not a store's is never written; each run's summary.json names its scene
/// and model files relative to the folder that holds scenes/ (StoreRunRelativeTo). Throws
/// std::invalid_argument naming a cell that is not done.
void StoreBaselines(const BenchFolder& folder, const std::string& out_dir);

/// A stored run's summary.json with every path under `root` made relative to it, and the
/// run folder's seal made again for it; every run file is checked against the old seal first
/// (std::invalid_argument naming a file that is changed or cut).
void StoreRunRelativeTo(const std::string& run_dir, const std::string& root);

/// Arm's baseline.json, checked: there, and of this protocol's name, version and checksum;
/// std::invalid_argument naming the file and what to run otherwise.
Json CheckedBaselineJson(const BenchProtocol& protocol, const BenchArm& arm);
/// Every arm's baselines stored for this protocol (CheckedBaselineJson) and on the plant,
/// tasks and held-out set the arm's scene gives now (a model file by its content): checked
/// before a learner is run, so that a bench never runs for hours to be refused at its
/// scorecard.
void CheckBaselinesStored(const BenchProtocol& protocol);

/// The columns of a protocol's tables: its budgets, then R_J where it refines (refine ≥ 2).
std::size_t BenchColumns(const BenchProtocol& protocol);
/// Column b's name: "within 50 learning runs", or "R_3 (new tasks)" past the budgets.
std::string BenchColumnName(const BenchProtocol& protocol, std::size_t b);

/// The bootstrap of arm k of a protocol draws with this seed + k (a scorecard, the table of
/// the baselines).
inline constexpr std::uint64_t kBenchBootstrapSeed = 20211206;

/// The scorecard of a bench folder whose cells are done: scorecard.md (returned), .csv and
/// its plots in out_dir. Throws std::invalid_argument naming a stored baseline that is
/// missing, of another protocol version or checksum, or of another plant or held-out set.
std::string WriteScorecard(const BenchFolder& folder, const std::string& out_dir);

/// The stored baselines' table (CheckBaselinesStored first; nothing is run): each baseline's
/// R within every budget of the protocol and R_J, and its fraction of the per-task ceiling,
/// with intervals, into out_dir/baselines.md (returned) and baselines.csv.
std::string WriteBaselinesTable(const BenchProtocol& protocol, const std::string& out_dir);

}  // namespace taskff
