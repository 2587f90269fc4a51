// Sweeps: the Cartesian product of scene fields (--grid FIELD=v1,v2,…), the learners of
// the scene's compare section (or its one learner) and seeds, one `taskff run` per cell.
//
// A sweep folder DIR holds
//   sweep.json        the plan: the scene, the grid, every cell's name and settings
//   jobs.txt          one self-contained command line per cell (absolute paths)
//   slurm.sbatch      a Slurm job array over jobs.txt (line SLURM_ARRAY_TASK_ID)
//   README.txt        how to run the lines (GNU parallel, over SSH, Slurm) and collect
//   cells/NAME/       a normal run's files; cells/NAME.log its output
//   sweep.csv, sweep.md, sweep_<field>.png   written by CollectSweep
// A cell is done when its summary.json and timing.json (each written whole, by rename)
// are there and the summary's scene equals the cell's scene; a killed cell resumes from
// its checkpoint. Each line runs `taskff run --continue`, which holds a lock on the
// cell (cells/NAME.lock, flock) so that two sweeps started at once on one folder run
// every cell once and never write one folder twice.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "src/io/json_util.h"

namespace taskff {

struct GridField {
  std::string field;                // a scene field, as --set takes it
  std::vector<std::string> values;  // the values as written (JSON text, or a bare string)
};

/// "FIELD=v1,v2,…"; commas inside [] or {} do not split ("plant.stiffness=[160,200],180").
/// Throws std::invalid_argument naming the text (no '=', empty field, empty list or value).
GridField ParseGrid(const std::string& text);
/// "1-5", "1,2,7" or a mix ("1-3,9"). Throws std::invalid_argument naming the text.
/// At most kMaxSeeds seeds, each in [0, kMaxSeed], none twice.
std::vector<std::uint64_t> ParseSeeds(const std::string& text);
inline constexpr std::uint64_t kMaxSeeds = 10000;

struct SweepCell {
  std::string name;                   // its folder under cells/
  std::vector<std::string> settings;  // the --set assignments of the cell (grid, learner, seed)
  std::vector<std::string> values;    // one per grid field, as written
  std::string learner;                // the learner's label
  std::uint64_t seed = 0;
};

struct SweepPlan {
  std::string scene_file;                  // absolute
  std::vector<std::string> base_settings;  // --set of every cell
  std::vector<GridField> grid;
  std::vector<std::string> learners;  // labels, in the scene's order
  std::vector<std::uint64_t> seeds;
  std::vector<SweepCell> cells;  // grid values (first field slowest) × learners × seeds
  Json ToJson() const;
  static SweepPlan FromJson(const Json& j, const std::string& what);
};

/// Every cell's scene is loaded and checked before anything is written: a bad grid field
/// or value is std::invalid_argument naming the --grid and the scene's message. seeds
/// empty: the compare section's seeds, else the scene's seed.
SweepPlan MakeSweepPlan(const std::string& scene_file,
                        const std::vector<std::string>& base_settings,
                        const std::vector<GridField>& grid, std::vector<std::uint64_t> seeds);

struct SweepPaths {
  std::string dir;     // the sweep folder
  std::string taskff;  // the program the lines run
  std::string cache;   // the offline cache every cell shares
  bool plots = false;  // cells draw their plots
};

/// The command line of a cell: `taskff run … --continue > cells/NAME.log 2>&1`, every
/// path absolute and every argument quoted for sh.
std::string CellCommand(const SweepPlan& plan, const SweepCell& cell, const SweepPaths& paths);

/// Writes sweep.json, jobs.txt, slurm.sbatch and README.txt into paths.dir (and creates
/// cells/). Each file whole (by rename), so two sweeps may write them at once.
void WriteSweepPlan(const SweepPlan& plan, const SweepPaths& paths);

/// Runs every cell of the folder's plan that is not done, `jobs` at a time, each as its
/// line of jobs.txt through /bin/sh, with a progress line. Returns the cells that failed.
std::vector<std::string> RunSweepJobs(const std::string& dir, int jobs);

// The sweep folder, as the runner (sweep.cc) and collect (sweep_collect.cc) read it.
/// DIR/sweep.json; std::invalid_argument naming it if it is missing, truncated or of
/// another shape.
SweepPlan ReadSweepPlan(const std::string& dir);
/// DIR/cells/NAME, the cell's run folder (its log is that path + ".log").
std::string CellDir(const std::string& dir, const SweepCell& cell);
/// The --set assignments of a cell's run: the plan's own, then the cell's.
std::vector<std::string> SettingsOf(const SweepPlan& plan, const SweepCell& cell);
/// True if the last non-empty line of a cell's log is taskff's error line.
bool LogEndsInError(const std::string& log);

/// An output folder against the scene it should hold (`taskff run --continue`): done
/// (summary.json and timing.json of this scene), resumable (a checkpoint of this scene),
/// or fresh (nothing of a run). A folder with another scene's results is
/// std::runtime_error naming it: it is never overwritten.
enum class RunStatus { kDone, kResumable, kFresh };
RunStatus StatusOfRun(const std::string& out_dir, const Json& scene_json);

/// A cell, for collect: done; missing (no folder); failed (not done, and its log ends
/// in taskff's error line); unfinished (half-written: killed, or still running).
enum class CellStatus { kDone, kMissing, kFailed, kUnfinished };
const char* ToString(CellStatus status);

struct CollectReport {
  int done = 0;
  std::vector<std::pair<std::string, CellStatus>> left_out;  // cell name and why
};

/// `taskff collect DIR`: sweep.csv (a row per finished cell: settings, seed, R at every
/// checkpoint, online figures, time), sweep.md (median, min and max over seeds per
/// setting) and sweep_<field>.png per grid field (median final R, min–max band, against
/// the value). Cells not done are listed in the report and in sweep.md, never counted.
/// A sweep of learners × seeds alone (no grid) is a comparison: when every cell is done,
/// also the comparison files of `taskff compare` (WriteComparisonOfRuns).
CollectReport CollectSweep(const std::string& dir);

}  // namespace taskff
