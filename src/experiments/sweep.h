// Sweeps: the Cartesian product of scene fields (--grid FIELD=v1,v2,…), the learners of
// the scene's compare section (or its one learner) and seeds, one run per cell.
//
// A sweep folder DIR holds
//   sweep.json        the plan: the scene, the grid, every cell's name and settings, the
//                     cache the cells share and whether they draw plots
//   cells/NAME/       a normal run's files; cells/NAME.log what the cell's run said
//   sweep.csv, sweep.md, sweep_<field>.png   written by CollectSweep
// and, from the program (src/cli/: it owns the command line), the cells' job list for a
// cluster: jobs.txt, slurm.sbatch and README.txt.
// A cell is done when its summary.json and timing.json (each written whole, by rename)
// are there and the summary's scene equals the cell's scene; a killed cell resumes from
// its checkpoint. A cell runs under a lock on its folder (cells/NAME/.taskff.lock, flock), taken
// by RunSweepCell here and by `taskff run --continue` for a job line, so that two sweeps
// started at once on one folder run every cell once and never write one folder twice.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "src/experiments/run.h"
#include "src/experiments/scene.h"
#include "src/io/enum_names.h"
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
/// The most cells a sweep plans (grid values × learners × seeds), checked before any is
/// made: a plan of this many cells is a sweep.json of about 50 MB.
inline constexpr std::uint64_t kMaxSweepCells = 100000;
inline constexpr std::size_t kMaxSweepPlanBytes = std::size_t{256} << 20;  // sweep.json

struct SweepCell {
  std::string name;                   // its folder under cells/
  std::vector<std::string> settings;  // the --set assignments of the cell (grid, learner, seed)
  std::vector<std::string> values;    // one per grid field, as written
  std::string learner;                // the learner's label
  std::uint64_t seed = 0;
};

struct SweepPlan {
  std::string scene_file;                  // absolute (or the name a scene without a file has)
  Json scene;                              // the scene as the file holds it, before any setting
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
/// The same for a scene held in memory (Python's), named scene.file in its runs.
SweepPlan MakeSweepPlanOf(const Scene& scene, const std::vector<GridField>& grid,
                          std::vector<std::uint64_t> seeds);
/// The scene of a cell: the plan's scene with the plan's and the cell's settings.
Scene CellScene(const SweepPlan& plan, const SweepCell& cell);

/// The held-out set for choosing hyperparameters (sweep --validation): its settings, seed
/// 9001 and 100 tasks, never the reporting set (seed 777).
std::vector<std::string> ValidationSettings();

struct SweepFolder {
  std::string dir;     // the sweep folder (absolute)
  std::string cache;   // the offline cache every cell shares (absolute)
  bool plots = false;  // cells draw their plots
};

/// Writes sweep.json into folder.dir (with the cache and plots), whole (by rename), and
/// creates cells/: two sweeps may write it at once.
void WriteSweepPlan(const SweepPlan& plan, const SweepFolder& folder);
/// The folder of DIR/sweep.json (its cache and plots).
SweepFolder ReadSweepFolder(const std::string& dir);

/// A run that continues what its folder holds (`taskff run --continue`, a sweep cell):
/// under the folder's lock (waiting while another process or thread holds it), a folder
/// with this scene's finished results is left as it is (returns false), one with its
/// checkpoint is resumed, else the run starts; *result receives what it ran.
bool ContinueRun(const Scene& scene, RunOptions options, RunResult* result);

/// Throws RunInterrupted naming the sweep folder if a stop was requested (stop.h): what a
/// sweep's driver calls after its cells.
void ThrowIfStopped(const std::string& dir);

/// Runs one cell in this process, as its job line (`taskff run --continue`) would: under
/// the cell's lock, a done cell is skipped and a killed one resumed from its checkpoint; the
/// run's outcome goes to cells/NAME.log (its last line "taskff: …" if it failed). Returns
/// true if the cell is done.
bool RunSweepCell(const SweepFolder& folder, const SweepPlan& plan, const SweepCell& cell);

/// Runs every cell of the folder's plan that is not done, `jobs` at a time in this process
/// (RunSweepCell), with a progress line. Returns the cells that failed.
std::vector<std::string> RunSweepCells(const std::string& dir, int jobs);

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

/// A comparison (every learner of scene.compare × its seeds, on the same tasks) run in this
/// process as a sweep into out_dir, `jobs` cells at a time, planned from the scene in memory
/// (MakeSweepPlanOf: its runs name its file as it does), the learners' offline work done once
/// first, the cells run (RunSweepCells) and are collected (the comparison files). Returns
/// the comparison table. Throws std::invalid_argument for a scene without compare learners,
/// std::runtime_error naming the cells that failed.
Json RunComparison(const Scene& scene, const std::string& out_dir, int jobs,
                   const std::string& cache_dir);

/// An output folder against the scene it should hold (`taskff run --continue`): done
/// (sealed, its summary.json and timing.json whole and of this scene), resumable (a
/// checkpoint of this scene), or fresh (nothing of a run). A folder with another scene's
/// results is std::runtime_error naming it: it is never overwritten. *damage (if given)
/// receives why a sealed run is not done (a file cut or changed since), else stays. A
/// finished run of this scene made from other contents of the files its plants are built
/// from (summary.json's input_files: a model file or one it includes edited since) is not
/// done: fresh, and *stale (if given) says which file changed.
enum class RunStatus { kDone, kResumable, kFresh };
RunStatus StatusOfRun(const std::string& out_dir, const Scene& scene, std::string* damage = nullptr,
                      std::string* stale = nullptr);

/// A cell, for collect: done; missing (no folder); failed (not done, and its log ends
/// in taskff's error line); unfinished (half-written: killed, or still running).
enum class CellStatus { kDone, kMissing, kFailed, kUnfinished };
inline constexpr EnumName<CellStatus> kCellStatusNames[] = {
    {CellStatus::kDone, "done"},
    {CellStatus::kMissing, "missing"},
    {CellStatus::kFailed, "failed"},
    {CellStatus::kUnfinished, "unfinished"}};
const char* ToString(CellStatus status);

struct CollectReport {
  int done = 0;
  int diverged = 0;  // done cells whose final R diverged (no number: RankedR)
  std::vector<std::pair<std::string, CellStatus>> left_out;  // cell name and why
  Json comparison;  // the comparison table, for a sweep of learners × seeds all done (else null)
};

/// `taskff collect DIR`: sweep.csv (a row per finished cell: settings, seed, R at every
/// checkpoint, online figures, time), sweep.md (median, min and max over seeds per
/// setting) and sweep_<field>.png per grid field (median final R, min–max band, against
/// the value). Cells not done are listed in the report and in sweep.md, never counted.
/// A sweep of learners × seeds alone (no grid) is a comparison: when every cell is done,
/// also the comparison files of `taskff compare` (WriteComparisonOfRuns).
CollectReport CollectSweep(const std::string& dir);

}  // namespace taskff
