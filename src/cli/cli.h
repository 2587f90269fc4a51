// The program taskff (src/cli/, the top layer): one file per subcommand, each a Command
// that adds its flags to the program (CLI11) and runs them with the layers below, and
// main.cc, which maps what those layers throw to the exit codes:
//   0  success
//   1  internal error (a bug in taskff)
//   2  bad input: usage, options, scene field, model file, task outside the box,
//      unwritable or busy folder, bad state file
//   3  the task failed: the simulation diverged (sweep and collect: a cell is not done)
// The program owns its flags and its command lines: the sweep's job list (jobs.cc) is
// written from the flags the run subcommand defines (RunFlags), so renaming one changes
// both at build time.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace taskff {
struct SweepPlan;
struct SweepFolder;
}  // namespace taskff

namespace taskff::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitTaskFailed = 3;

/// A subcommand of the program.
class Command {
 public:
  virtual ~Command() = default;
  /// Adds the subcommand and its flags to the program; returns it.
  virtual CLI::App* Add(CLI::App& app) = 0;
  /// Runs it with its flags parsed; returns the exit code (or throws, see main.cc).
  virtual int Run() = 0;
};

std::unique_ptr<Command> SimulateCommand();
std::unique_ptr<Command> RunCommand();
std::unique_ptr<Command> CompareCommand();
std::unique_ptr<Command> SweepCommand();
std::unique_ptr<Command> CollectCommand();
std::unique_ptr<Command> EvalCommand();
std::unique_ptr<Command> ReportCommand();
std::unique_ptr<Command> RenderCommand();  // a notice where the render library is not built
std::unique_ptr<Command> ListCommand();
std::unique_ptr<Command> BenchCommand();

/// `taskff collect` of a bench folder (bench.json): every arm's comparison collected, then
/// the scorecard (or a store's baselines stored); kExitTaskFailed while cells are not done.
int CollectBench(const std::string& dir);

/// The flags of `taskff run` that a sweep's job line gives (jobs.cc).
struct RunFlags {
  static constexpr const char* kSet = "--set";
  static constexpr const char* kOut = "--out";
  static constexpr const char* kCache = "--cache";
  static constexpr const char* kThreads = "--threads";
  static constexpr const char* kNoPlots = "--no-plots";
  static constexpr const char* kContinue = "--continue";
};

/// jobs.txt (one `taskff run … --continue` line per cell, every path absolute and every
/// argument quoted for sh, its output into cells/NAME.log), slurm.sbatch (a job array over
/// its lines) and README.txt (how to run them) in folder.dir.
void WriteJobList(const SweepPlan& plan, const SweepFolder& folder);

/// One job list of several sweep folders' cells in `dir` (jobs.txt, the lines of each
/// folder's own jobs.txt in turn; slurm.sbatch over it; README.txt), for `who`.
void WriteCombinedJobList(const std::string& dir, const std::vector<std::string>& sweeps,
                          const std::string& who);

/// A sweep's plan written into `dir` (sweep.json, and the job list) with a line saying so.
void WritePlanAndJobs(const SweepPlan& plan, const std::string& dir, const std::string& cache,
                      bool plots);

/// Runs the cells of a sweep folder that are not done, then collects; prints the table.
int RunCellsAndCollect(const std::string& dir, int jobs);

/// Prints a sweep folder's table (comparison.md when it is a comparison, else sweep.md)
/// after collecting it; kExitTaskFailed while cells are not done.
int Collect(const std::string& dir);

Eigen::VectorXd ToVector(const std::vector<double>& v);

}  // namespace taskff::cli
