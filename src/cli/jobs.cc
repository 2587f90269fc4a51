// A sweep's job list for a cluster: a `taskff run … --continue` line per cell (the flags
// of the run subcommand, RunFlags), a Slurm job array over the lines and how to run them.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "src/cli/cli.h"
#include "src/experiments/experiment.h"
#include "src/io/files.h"
#include "src/io/text.h"

namespace taskff::cli {

namespace {

std::string Program() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

// The command line of a cell: every path absolute and every argument quoted for sh.
std::string CellCommand(const SweepPlan& plan, const SweepCell& cell, const SweepFolder& folder) {
  std::ostringstream s;
  s << ShellQuote(Program()) << " run " << ShellQuote(plan.scene_file);
  for (const std::string& setting : SettingsOf(plan, cell))
    s << " " << RunFlags::kSet << " " << ShellQuote(setting, "setting");
  s << " " << RunFlags::kOut << " " << ShellQuote(CellDir(folder.dir, cell)) << " "
    << RunFlags::kCache << " " << ShellQuote(folder.cache) << " " << RunFlags::kThreads << " 1"
    << (folder.plots ? "" : std::string(" ") + RunFlags::kNoPlots) << " " << RunFlags::kContinue
    << " > " << ShellQuote(CellDir(folder.dir, cell) + ".log") << " 2>&1";
  return s.str();
}

std::string SbatchScript(std::size_t lines, const std::string& dir) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# A Slurm job array over jobs.txt: array task i runs line i. Submit: sbatch slurm.sbatch\n"
    << "#SBATCH --job-name=taskff-sweep\n"
    << "#SBATCH --array=1-" << lines << "\n"
    << "#SBATCH --output=" << dir << "/slurm-%A_%a.out\n"
    << "# --- edit for your cluster: one cell is one single-threaded taskff run ---\n"
    << "#SBATCH --cpus-per-task=1   # EDIT\n"
    << "#SBATCH --mem=2G            # EDIT\n"
    << "#SBATCH --time=02:00:00     # EDIT\n"
    << "##SBATCH --partition=...    # EDIT (remove one #)\n"
    << "# ---\n"
    << "set -euo pipefail\n"
    << "line=$(sed -n \"${SLURM_ARRAY_TASK_ID}p\" " << ShellQuote(dir + "/jobs.txt") << ")\n"
    << "[ -n \"$line\" ] || { echo \"no line ${SLURM_ARRAY_TASK_ID} in jobs.txt\" >&2; exit 2; }\n"
    << "bash -c \"$line\"\n";
  return s.str();
}

std::string ReadmeText(const SweepPlan& plan, const SweepFolder& folder) {
  std::ostringstream s;
  s << "A taskff sweep of " << plan.scene_file << ": " << plan.cells.size()
    << " cells, one line of jobs.txt each.\n"
    << "Each line is self-contained and safe to run again: a finished cell is skipped, a killed\n"
    << "one resumes from its checkpoint, and a cell runs only once at a time (a lock).\n\n"
    << "Run the cells on this machine, N at a time:\n"
    << "  parallel -j N < " << folder.dir << "/jobs.txt\n"
    << "or over SSH on machines that share this folder (and have taskff at the same path):\n"
    << "  parallel --sshlogin 8/node1,8/node2 < " << folder.dir << "/jobs.txt\n"
    << "or as a Slurm job array (edit the lines marked EDIT first):\n"
    << "  sbatch " << folder.dir << "/slurm.sbatch\n"
    << "or let taskff run them:\n"
    << "  " << Program() << " sweep --resume " << folder.dir << " --jobs N\n"
    << "Then merge what has finished (sweep.csv, sweep.md, one plot per grid field):\n"
    << "  " << Program() << " collect " << folder.dir << "\n";
  return s.str();
}

}  // namespace

void WriteJobList(const SweepPlan& plan, const SweepFolder& folder) {
  std::string jobs;
  for (const SweepCell& cell : plan.cells) jobs += CellCommand(plan, cell, folder) + "\n";
  WriteFileDurably(folder.dir + "/jobs.txt", jobs);
  WriteFileDurably(folder.dir + "/slurm.sbatch", SbatchScript(plan.cells.size(), folder.dir));
  WriteFileDurably(folder.dir + "/README.txt", ReadmeText(plan, folder));
}

void WriteCombinedJobList(const std::string& dir, const std::vector<std::string>& sweeps,
                          const std::string& who) {
  std::string jobs;
  std::size_t lines = 0;
  for (const std::string& sweep : sweeps) {
    const std::string text = ReadTextFile(sweep + "/jobs.txt");
    jobs += text;
    lines += static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  }
  WriteFileDurably(dir + "/jobs.txt", jobs);
  WriteFileDurably(dir + "/slurm.sbatch", SbatchScript(lines, dir));
  std::ostringstream s;
  s << "The cells of a " << who << " (" << lines << " lines of jobs.txt, each self-contained and\n"
    << "safe to run again: a finished cell is skipped, a killed one resumes).\n\n"
    << "  parallel -j N < " << dir << "/jobs.txt\n"
    << "or (edit the lines marked EDIT first)\n  sbatch " << dir << "/slurm.sbatch\n"
    << "Then:\n  " << Program() << " collect " << dir << "\n";
  WriteFileDurably(dir + "/README.txt", s.str());
}

void WritePlanAndJobs(const SweepPlan& plan, const std::string& dir, const std::string& cache,
                      bool plots) {
  namespace fs = std::filesystem;
  const SweepFolder folder{fs::absolute(dir).lexically_normal().string(),
                           fs::absolute(cache).lexically_normal().string(), plots};
  WriteSweepPlan(plan, folder);
  WriteJobList(plan, folder);
  std::printf("%zu cells planned in %s (jobs.txt, slurm.sbatch, README.txt)\n", plan.cells.size(),
              dir.c_str());
  std::fflush(stdout);
}

int RunCellsAndCollect(const std::string& dir, int jobs) {
  const std::vector<std::string> failed = RunSweepCells(dir, WorkerThreads(jobs));
  ThrowIfStopped(dir);
  for (const std::string& f : failed)
    std::fprintf(stderr, "taskff sweep: cell %s failed (cells/%s.log)\n", f.c_str(), f.c_str());
  return Collect(dir);
}

}  // namespace taskff::cli
