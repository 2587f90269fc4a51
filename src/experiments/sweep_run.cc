// Running sweep cells: a cell's status from its folder, a run continued under its folder's
// lock, and the cells of a sweep or a comparison on a pool of threads (sweep.h).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "src/experiments/experiment.h"
#include "src/experiments/scene.h"
#include "src/experiments/sweep.h"
#include "src/io/files.h"
#include "src/io/output_folder.h"
#include "src/io/stop.h"
#include "src/io/text.h"

namespace taskff {

namespace fs = std::filesystem;

namespace {

// Why a finished run's summary is not of the files the scene's plants are built from now
// (the first file that differs, by content), or "".
std::string StaleInputs(const Json& summary, const Scene& scene) {
  const std::map<std::string, std::string> now = scene.InputFiles();
  if (!summary.contains("input_files") || !summary["input_files"].is_object())
    return "its summary.json records no input files";
  const Json& then = summary["input_files"];
  for (const auto& [path, hash] : now) {
    const std::string was = then.contains(path) && then[path].is_string()
                                ? then[path].get<std::string>()
                                : std::string("not used");
    if (was != hash)
      return "the file '" + path + "' it is built from has changed since it ran (FNV-1a 64 " + was +
             ", now " + hash + ")";
  }
  if (then.size() != now.size()) return "it was built from files the scene no longer uses";
  return "";
}

}  // namespace

RunStatus StatusOfRun(const std::string& out_dir, const Scene& scene, std::string* damage,
                      std::string* stale) {
  const Json& scene_json = scene.json;
  const std::string checkpoint = out_dir + "/checkpoint.json";
  Json s;
  std::optional<OutputMarker> marker;
  try {  // done: sealed, and its summary of this scene
    marker = ReadOutputMarker(out_dir, OutputKind::kRun);
    ReadSealedFile(out_dir, "timing.json", *marker);
    s = ParseJson(ReadSealedFile(out_dir, "summary.json", *marker),
                  "'" + out_dir + "/summary.json'");
  } catch (const std::invalid_argument& e) {  // not finished, damaged or not a run's: not done
    if (damage != nullptr && marker && !marker->sealed.is_null()) *damage = e.what();
  }
  if (s.is_object() && s.contains("scene") && SameRun(s["scene"], scene_json)) {
    const std::string why = StaleInputs(s, scene);
    if (why.empty()) return RunStatus::kDone;
    if (stale != nullptr) *stale = why;
    return RunStatus::kFresh;  // run again, over the stale results
  }
  if (fs::exists(checkpoint)) {
    if (SameRun(OpenCheckpoint(out_dir).at("scene"), scene_json)) return RunStatus::kResumable;
    throw std::runtime_error(
        "folder '" + out_dir +
        "' holds a run of another scene (its checkpoint.json): use another --out");
  }
  return RunStatus::kFresh;
}

namespace {

// A cell's outcome, as the last lines of its log: the run's figures, or taskff's error line.
void LogCell(const std::string& log, const std::string& text) {
  std::FILE* out = OpenForAppend(log, /*create=*/true);
  std::fputs(text.c_str(), out);
  std::fclose(out);
}

}  // namespace

bool ContinueRun(const Scene& scene, RunOptions options, RunResult* result) {
  OutputFolder folder(options.out_dir, OutputKind::kRun, FolderLock::Mode::kWait);
  std::string stale;
  const RunStatus status = StatusOfRun(options.out_dir, scene, nullptr, &stale);
  if (!stale.empty())
    std::fprintf(stderr, "taskff: the finished run in '%s' is run again: %s\n",
                 options.out_dir.c_str(), stale.c_str());
  if (status == RunStatus::kDone) return false;
  options.resume = status == RunStatus::kResumable;
  options.folder = &folder;  // claimed here
  *result = RunScene(scene, options);
  return true;
}

void ThrowIfStopped(const std::string& dir) {
  if (StopRequested() != 0) {
    throw RunInterrupted("the sweep in " + dir +
                         " was stopped, its running cells with their checkpoints (resume it "
                         "from there)");
  }
}

bool RunSweepCell(const SweepFolder& folder, const SweepPlan& plan, const SweepCell& cell) {
  const std::string out = CellDir(folder.dir, cell), log = out + ".log";
  try {
    const Scene scene = CellScene(plan, cell);
    RunOptions o;
    o.out_dir = out;
    o.cache_dir = folder.cache;
    o.threads = 1;
    o.progress = false;
    o.plots = folder.plots;
    RunResult r;
    if (ContinueRun(scene, o, &r)) LogCell(log, RunSummaryText(scene, r, out));
    return true;
  } catch (const RunInterrupted& e) {  // stopped with its checkpoint: not a failure
    LogCell(log, std::string("taskff: ") + e.what() + "\n");
    return true;
  } catch (const std::exception& e) {
    LogCell(log, std::string("taskff: ") + e.what() + "\n");
    return false;
  }
}

Json RunComparison(const Scene& scene, const std::string& out_dir, int jobs,
                   const std::string& cache_dir) {
  if (scene.compare_learners.empty()) {
    throw std::invalid_argument("scene '" + scene.file +
                                "': field 'compare.learners' is required by a comparison");
  }
  const OutputFolder folder(out_dir, OutputKind::kSweep);  // one writer, only a sweep's folder
  const std::string dir = fs::absolute(out_dir).lexically_normal().string();
  const SweepPlan plan = MakeSweepPlanOf(scene, {}, {});
  const std::string cache =
      cache_dir.empty() ? "" : fs::absolute(cache_dir).lexically_normal().string();
  WriteSweepPlan(plan, {dir, cache, false});
  PrecomputeOffline(scene, jobs, cache);  // once, on every job's core, before the cells
  const std::vector<std::string> failed = RunSweepCells(dir, jobs);
  ThrowIfStopped(dir);
  if (!failed.empty()) {
    std::string names;
    for (const std::string& f : failed) names += (names.empty() ? "" : ", ") + f;
    throw std::runtime_error("compare: the runs " + names + " failed (see " + dir +
                             "/cells/NAME.log)");
  }
  return CollectSweep(dir).comparison;
}

std::vector<std::string> RunSweepCells(const std::string& dir, int jobs) {
  const SweepPlan plan = ReadSweepPlan(dir);
  const SweepFolder folder = ReadSweepFolder(dir);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.cells.size(); ++i) {
    const Scene scene = CellScene(plan, plan.cells[i]);
    if (StatusOfRun(CellDir(dir, plan.cells[i]), scene) != RunStatus::kDone) todo.push_back(i);
  }
  std::fprintf(stderr, "taskff sweep: %zu cells, %zu done before, running %zu, %d at a time\n",
               plan.cells.size(), plan.cells.size() - todo.size(), todo.size(), jobs);
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::vector<std::string> failed;
  std::size_t finished = 0;
  const auto start = std::chrono::steady_clock::now();
  // "…; 3 min 20 s elapsed, about 5 min left" (the cells so far at the rate so far).
  const auto times = [&](std::size_t done) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t left = todo.size() - done;
    return FormatDuration(elapsed) + " elapsed" +
           (left > 0 ? ", about " +
                           FormatDuration(elapsed / static_cast<double>(done) *
                                          static_cast<double>(left)) +
                           " left"
                     : "");
  };
  auto worker = [&] {
    for (std::size_t k; StopRequested() == 0 && (k = next++) < todo.size();) {
      const SweepCell& cell = plan.cells[todo[k]];
      const bool done = RunSweepCell(folder, plan, cell);
      std::lock_guard<std::mutex> lock(mutex);
      if (!done) failed.push_back(cell.name);
      ++finished;
      std::fprintf(stderr, "taskff sweep: %zu/%zu cells run (%s: %s; %s)\n", finished, todo.size(),
                   cell.name.c_str(),
                   StopRequested() != 0 ? "stopped"
                   : done               ? "done"
                                        : ("failed, see cells/" + cell.name + ".log").c_str(),
                   times(finished).c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, jobs); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  return failed;
}

}  // namespace taskff
