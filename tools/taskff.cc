// taskff: the project's one program. Subcommands:
//   simulate   run one task of the arm and print Y and ‖Y‖
//   run        run an experiment from a scene; write curve, held-out, summary, state, plots
//   compare    several learners × several seeds on the same tasks; a table and a plot
//   sweep      a grid of scene fields × learners × seeds, one run per cell (or its job list)
//   collect    merge a sweep's finished cells into sweep.csv, sweep.md and plots
//   eval       evaluate a saved learner state on given tasks
//   report     finished runs of the same tasks side by side (tools/report_command.cc)
//   render     render a task's motion to PNG frames or a video (OSMesa or EGL, no display)
//
// Exit codes (scripts rely on them):
//   0  success
//   1  internal error (a bug in taskff)
//   2  bad input: usage, options, model file, task outside the box
//   3  the task failed: the simulation diverged
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "src/experiments/experiment.h"
#include "src/experiments/scene.h"
#include "src/experiments/sweep.h"
#include "src/plants/arm_plant.h"
#ifdef TASKFF_WITH_RENDER
#include "src/rendering/render_motion.h"
#include "src/rendering/video_pipe.h"
#endif
#include "src/io/csv.h"
#include "src/plants/trajectory.h"
#include "tools/report_command.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitTaskFailed = 3;

Eigen::VectorXd ToVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

struct SimulateArgs {
  std::vector<double> task;
  std::vector<double> u;
  std::optional<double> payload;
  std::string trajectory;
  std::string model = taskff::DefaultArmModelPath();
  bool allow_extrapolation = false;
  int degree = 1;
  double noise = 0;
  unsigned long long seed = 0;
  std::vector<double> stiffness;
  std::optional<double> max_timestep;
  std::string integrator = "RK4";
};

void AddSimulate(CLI::App& app, SimulateArgs* a) {
  CLI::App* sim = app.add_subcommand(
      "simulate", "Run one task of the flexible arm; print Y (full precision) and ‖Y‖.");
  sim->add_option("--task", a->task,
                  "Task parameters p1,p2,p3[,mu] in radians: elbow start, elbow goal, shoulder "
                  "increment (default: the papers' test motion)")
      ->delimiter(',');
  sim->add_option("--u", a->u, "Feedforward weights U (default: zeros)")->delimiter(',');
  sim->add_option("--payload", a->payload, "Tip payload mass mu (default 0)");
  sim->add_option("--trajectory", a->trajectory,
                  "Write the trajectory (t, q, gamma, q_d, u, tau) to this CSV file");
  sim->add_option("--model", a->model, "MJCF model file")->capture_default_str();
  sim->add_flag("--allow-extrapolation", a->allow_extrapolation, "Run tasks outside the task box");
  sim->add_option("--degree", a->degree, "B-spline degree of the feedforward: 0, 1, 2 or 3")
      ->capture_default_str();
  sim->add_option("--noise", a->noise, "Measurement noise stddev on Y")->capture_default_str();
  sim->add_option("--seed", a->seed, "Seed of the measurement noise")->capture_default_str();
  sim->add_option("--stiffness", a->stiffness, "Joint stiffness K (one value, or K1,K2)")
      ->delimiter(',');
  sim->add_option("--max-timestep", a->max_timestep, "Largest integrator step");
  sim->add_option("--integrator", a->integrator, "RK4, Euler or implicit")->capture_default_str();
}

int RunSimulate(const SimulateArgs& a) {
  taskff::ArmOptions options;
  options.model_path = a.model;
  options.spline_degree = a.degree;
  options.integrator = a.integrator;
  if (a.payload) options.payload = *a.payload;
  if (a.max_timestep) options.max_timestep = *a.max_timestep;
  if (a.stiffness.size() == 1)
    options.stiffness.setConstant(a.stiffness[0]);
  else if (a.stiffness.size() == 2)
    options.stiffness << a.stiffness[0], a.stiffness[1];
  else if (!a.stiffness.empty())
    throw std::invalid_argument("--stiffness: expected 1 or 2 values, got " +
                                std::to_string(a.stiffness.size()));
  if (a.task.size() == 4) options.payload_is_task_parameter = true;
  taskff::ArmPlant plant(options);
  plant.set_allow_extrapolation(a.allow_extrapolation);
  plant.SetMeasurementNoise(a.noise, a.seed);
  const Eigen::VectorXd p = a.task.empty() ? plant.TestMotion() : ToVector(a.task);
  const Eigen::VectorXd u = a.u.empty() ? Eigen::VectorXd::Zero(plant.nu()) : ToVector(a.u);
  taskff::Trajectory trajectory;
  const taskff::TaskResult result = plant.Run(p, u, a.trajectory.empty() ? nullptr : &trajectory);
  if (!result.ok()) {
    std::cerr << "taskff simulate: task failed: " << result.message << "\n";
    return kExitTaskFailed;
  }
  std::cout << "Y:";
  for (Eigen::Index i = 0; i < result.y.size(); ++i) {
    std::cout << ' ' << taskff::FormatDouble(result.y[i]);
  }
  std::cout << "\nnorm_Y: " << taskff::FormatDouble(result.y.norm()) << "\n";
  if (!a.trajectory.empty()) taskff::WriteTrajectoryCsv(trajectory, a.trajectory);
  return kExitOk;
}

std::string DefaultCacheDir() {
  if (const char* env = std::getenv("TASKFF_CACHE")) return env;
  if (const char* home = std::getenv("HOME")) return std::string(home) + "/.cache/taskff";
  return ".taskff_cache";
}

struct RunArgs {
  std::string scene;
  std::string out;
  std::string resume;
  std::optional<unsigned long long> seed;
  std::vector<std::string> set;
  std::string cache = DefaultCacheDir();
  int threads = 0;
  bool no_plots = false;
  bool keep_going = false;  // --continue
};

void AddRun(CLI::App& app, RunArgs* a) {
  CLI::App* run = app.add_subcommand("run", "Run the experiment of a scene file.");
  run->add_option("scene", a->scene, "Scene file (JSON); not needed with --resume");
  run->add_option("--out", a->out, "Output folder (default: out/<scene name>)");
  run->add_option("--resume", a->resume,
                  "Continue the interrupted run in this folder (its checkpoint.json)");
  run->add_option("--seed", a->seed, "Override the scene's seed");
  run->add_option("--set", a->set, "Override a scene field: key.path=value (JSON value)");
  run->add_option("--cache", a->cache, "Folder for offline node optima")->capture_default_str();
  run->add_option("--threads", a->threads, "Worker threads (0: all cores; at most 256)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  run->add_flag("--no-plots", a->no_plots, "Do not draw PNG plots");
  run->add_flag(
      "--continue", a->keep_going,
      "A sweep cell: skip if --out holds this scene's finished results, resume from its checkpoint "
      "if it has one, else start; one process at a time per folder (a lock)");
}

taskff::Scene LoadWith(const std::string& path, const std::vector<std::string>& set,
                       const std::optional<unsigned long long>& seed) {
  std::vector<std::string> settings = set;
  if (seed && *seed > static_cast<unsigned long long>(taskff::kMaxSeed)) {
    throw std::invalid_argument("--seed " + std::to_string(*seed) + ": must be an integer in [0, " +
                                std::to_string(taskff::kMaxSeed) + "]");
  }
  if (seed) settings.push_back("seed=" + std::to_string(*seed));
  return taskff::LoadScene(path, settings);
}

// The scene of an interrupted run, from its checkpoint (checked again on resume).
taskff::Scene SceneOfCheckpoint(const std::string& dir) {
  const taskff::Json cp = taskff::OpenCheckpoint(dir);
  return taskff::ParseScene(cp.at("scene"), cp.value("scene_file", dir + "/checkpoint.json"));
}

// motion_strip.png: the test motion as recorded by the run (test_motion_*.csv), learned
// above zero feedforward. A picture, not a result: if it cannot be drawn, a one-line
// notice says why and the run still succeeds.
void WriteMotionStrip(const taskff::Scene& scene, const std::string& dir) {
#ifdef TASKFF_WITH_RENDER
  try {
    taskff::WriteRunStrip(*taskff::MakePlant(scene.plant, 0), dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "taskff run: no motion_strip.png: %s\n", e.what());
  }
#else
  (void)scene;
  (void)dir;
  std::fprintf(stderr,
               "taskff run: built without the render library (TASKFF_BUILD_RENDER=OFF): no "
               "motion_strip.png\n");
#endif
}

// Holds an exclusive lock on DIR.lock until the process ends (flock: released on exit,
// also when killed), so that one folder is written by one run at a time.
void LockFolder(const std::string& dir) {
  const std::string lock = std::filesystem::path(dir).lexically_normal().string() + ".lock";
  const std::filesystem::path parent = std::filesystem::path(lock).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  const int fd = open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd < 0 || flock(fd, LOCK_EX) != 0) throw std::runtime_error("cannot lock '" + lock + "'");
}

// run's arguments that exclude each other.
void CheckRunArgs(const RunArgs& a) {
  if (a.resume.empty() && a.scene.empty())
    throw std::invalid_argument("taskff run: a scene file or --resume DIR is required");
  if (!a.resume.empty() && !a.scene.empty()) {
    throw std::invalid_argument(
        "--resume continues the run of its checkpoint, with its scene: give no scene file (got '" +
        a.scene + "')");
  }
  if (!a.resume.empty() && (!a.set.empty() || a.seed || !a.out.empty())) {
    throw std::invalid_argument(
        "--resume continues a run as it was: no --set, --seed or --out with it");
  }
  if (!a.resume.empty() && a.keep_going)
    throw std::invalid_argument("--continue is for a scene and --out, not --resume");
}

// The run's R at every checkpoint, its time split and where its results are.
void PrintRun(const taskff::Scene& scene, const taskff::RunResult& r, const std::string& dir) {
  std::printf("scene %s, seed %llu, %d tasks of learner %s\n", scene.name.c_str(),
              static_cast<unsigned long long>(scene.seed), scene.task_count,
              scene.learner.name.c_str());
  for (const taskff::Checkpoint& cp : r.checkpoints) {
    std::printf("  after %4d tasks: held-out mean |Y| %.5f (U = 0: %.5f), R = %.2f%s\n", cp.tasks,
                cp.mean_y, cp.mean_y0, cp.reduction,
                cp.diverged ? (" (" + std::to_string(cp.diverged) + " diverged)").c_str() : "");
  }
  const taskff::Json& t = r.timing;
  std::printf(
      "  time %.1f s (offline %.1f s, physics %.1f s, learner %.3f s); ratio to physics %.3f\n",
      t["total_s"].get<double>(), t["offline_s"].get<double>(), t["physics_s"].get<double>(),
      t["learner_s"].get<double>(), t["ratio_to_physics"].get<double>());
  std::printf("  results in %s\n", dir.c_str());
}

int RunRun(const RunArgs& a) {
  CheckRunArgs(a);
  const taskff::Scene scene =
      a.resume.empty() ? LoadWith(a.scene, a.set, a.seed) : SceneOfCheckpoint(a.resume);
  taskff::RunOptions options;
  options.out_dir = !a.resume.empty() ? a.resume
                    : a.out.empty()   ? "out/" + taskff::FolderName(scene.name)
                                      : a.out;
  options.resume = !a.resume.empty();
  if (a.keep_going) {
    LockFolder(options.out_dir);
    const taskff::RunStatus status = taskff::StatusOfRun(options.out_dir, scene.json);
    if (status == taskff::RunStatus::kDone) {
      std::printf("scene %s: finished before, results in %s\n", scene.name.c_str(),
                  options.out_dir.c_str());
      return kExitOk;
    }
    options.resume = status == taskff::RunStatus::kResumable;
  }
  options.cache_dir = a.cache;
  options.threads = a.threads;
  options.plots = !a.no_plots;
  const taskff::RunResult r = taskff::RunScene(scene, options);
  if (options.plots && scene.plots) WriteMotionStrip(scene, options.out_dir);
  PrintRun(scene, r, options.out_dir);
  const taskff::Checkpoint& last = r.checkpoints.back();
  if (!std::isfinite(last.reduction)) {
    std::fprintf(
        stderr,
        "taskff: the run's held-out R is %s (%d of %zu held-out tasks diverged): not a result\n",
        taskff::FormatDouble(last.reduction).c_str(), last.diverged,
        static_cast<std::size_t>(scene.heldout_count));
    return kExitTaskFailed;
  }
  return kExitOk;
}

struct CompareArgs {
  std::string scene;
  std::string out;
  std::vector<std::string> set;
  std::string cache = DefaultCacheDir();
  int jobs = 0;
  bool plan = false;
};

void AddCompare(CLI::App& app, CompareArgs* a) {
  CLI::App* c =
      app.add_subcommand("compare", "Run every learner × seed of a scene's compare section.");
  c->add_option("scene", a->scene, "Scene file (JSON) with a compare section")->required();
  c->add_option("--out", a->out, "Output folder (default: out/<scene name>)");
  c->add_option("--jobs", a->jobs, "Runs at once (0: all cores; at most 256)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  c->add_option("--set", a->set, "Override a scene field: key.path=value");
  c->add_option("--cache", a->cache, "Folder for offline node optima")->capture_default_str();
  c->add_flag("--plan", a->plan,
              "Only write the sweep's jobs.txt, slurm.sbatch and README.txt; run nothing");
}

struct SweepArgs {
  std::string scene;
  std::string resume;
  std::vector<std::string> grid;
  std::string seeds;
  std::vector<std::string> set;
  bool validation = false;
  std::string out;
  std::string cache = DefaultCacheDir();
  int jobs = 0;
  bool plan = false;
  bool plots = false;
};

void AddSweep(CLI::App& app, SweepArgs* a) {
  CLI::App* s = app.add_subcommand(
      "sweep", "Run a grid of scene fields × learners × seeds, or write its job list.");
  s->add_option("scene", a->scene,
                "Scene file (JSON); its compare section's learners are swept too");
  s->add_option("--resume", a->resume, "Run the cells of this sweep folder that are not done");
  s->add_option("--grid", a->grid,
                "FIELD=v1,v2,... (any scene field, as --set takes it); several allowed");
  s->add_option("--seeds", a->seeds,
                "Seeds: 1-5 or 1,2,7 (default: the compare section's, else the scene's)");
  s->add_option("--set", a->set, "Override a scene field in every cell: key.path=value");
  s->add_flag("--validation", a->validation,
              "Measure on the validation held-out set (seed 9001, 100 tasks), for choosing "
              "hyperparameters");
  s->add_option("--out", a->out, "Sweep folder (default: out/sweep_<scene name>)");
  s->add_option("--cache", a->cache, "Offline cache shared by every cell")->capture_default_str();
  s->add_option("--jobs", a->jobs, "Cells at once (0: all cores; at most 256)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  s->add_flag("--plan", a->plan, "Only write jobs.txt, slurm.sbatch and README.txt; run nothing");
  s->add_flag("--plots", a->plots, "Cells draw their own plots too");
  app.add_subcommand("collect",
                     "Merge a sweep folder's finished cells: sweep.csv, sweep.md, plots.")
      ->add_option("dir", a->out, "Sweep folder")
      ->required();
}

int Jobs(int jobs) {
  return jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Prints the table (comparison.md when the sweep is a comparison, else sweep.md).
int RunCollect(const std::string& dir) {
  const taskff::CollectReport r = taskff::CollectSweep(dir);
  const bool comparison = std::filesystem::exists(dir + "/comparison.md") && r.left_out.empty();
  std::ifstream md(dir + (comparison ? "/comparison.md" : "/sweep.md"));
  std::cout << md.rdbuf() << "results in " << dir << "/sweep.csv, sweep.md"
            << (comparison ? ", comparison.md" : "") << "\n";
  return r.left_out.empty() ? kExitOk : kExitTaskFailed;
}

// Writes a sweep's plan files into dir (absolute paths in its lines).
void WritePlan(const taskff::SweepPlan& plan, const std::string& dir, const std::string& cache,
               bool plots) {
  taskff::WriteSweepPlan(plan,
                         {std::filesystem::absolute(dir).lexically_normal().string(),
                          std::filesystem::read_symlink("/proc/self/exe").string(),
                          std::filesystem::absolute(cache).lexically_normal().string(), plots});
  std::printf("%zu cells planned in %s (jobs.txt, slurm.sbatch, README.txt)\n", plan.cells.size(),
              dir.c_str());
  std::fflush(stdout);
}

// Runs the cells not done, then collects.
int RunCellsAndCollect(const std::string& dir, int jobs) {
  for (const std::string& f : taskff::RunSweepJobs(dir, jobs)) {
    std::fprintf(stderr, "taskff sweep: cell %s failed (cells/%s.log)\n", f.c_str(), f.c_str());
  }
  return RunCollect(dir);
}

int RunSweep(const SweepArgs& a) {
  if (a.resume.empty() == a.scene.empty())
    throw std::invalid_argument("taskff sweep: give a scene file or --resume DIR");
  std::string dir = a.resume;
  if (dir.empty()) {
    std::vector<taskff::GridField> grid;
    for (const std::string& g : a.grid) grid.push_back(taskff::ParseGrid(g));
    std::vector<std::string> base = a.set;
    if (a.validation) base.insert(base.end(), {"heldout.seed=9001", "heldout.count=100"});
    const taskff::SweepPlan plan = taskff::MakeSweepPlan(
        a.scene, base, grid,
        a.seeds.empty() ? std::vector<std::uint64_t>{} : taskff::ParseSeeds(a.seeds));
    dir =
        a.out.empty() ? "out/sweep_" + taskff::FolderName(taskff::LoadScene(a.scene).name) : a.out;
    WritePlan(plan, dir, a.cache, a.plots);
    if (a.plan) return kExitOk;
  }
  return RunCellsAndCollect(dir, Jobs(a.jobs));
}

int RunCompare(const CompareArgs& a) {
  const taskff::Scene scene = LoadWith(a.scene, a.set, std::nullopt);
  if (scene.compare_learners.empty()) {
    throw std::invalid_argument("scene '" + scene.file +
                                "': field 'compare.learners' is required by taskff compare");
  }
  const std::string out = a.out.empty() ? "out/" + taskff::FolderName(scene.name) : a.out;
  std::vector<std::uint64_t> seeds = scene.compare_seeds;
  if (seeds.empty()) seeds = {1, 2, 3, 4, 5};
  WritePlan(taskff::MakeSweepPlan(a.scene, a.set, {}, seeds), out, a.cache, false);
  if (a.plan) return kExitOk;
  taskff::PrecomputeOffline(scene, Jobs(a.jobs), a.cache);  // once, on every core
  return RunCellsAndCollect(out, Jobs(a.jobs));
}

struct EvalArgs {
  std::string state;
  std::optional<std::string> tasks;
  std::optional<int> heldout;
};

void AddEval(CLI::App& app, EvalArgs* a) {
  CLI::App* e =
      app.add_subcommand("eval", "Evaluate a saved learner state (learner_state.json) on tasks.");
  e->add_option("state", a->state, "learner_state.json written by taskff run")->required();
  e->add_option("--tasks", a->tasks,
                "Tasks 'p1,p2,p3;p1,p2,p3;...' (default: the scene's held-out set)");
  e->add_option("--heldout", a->heldout,
                "Evaluate on a fresh uniform set of this many tasks instead")
      ->check(CLI::Range(1, taskff::kMaxHeldoutCount));
}

int RunEval(const EvalArgs& a) {
  taskff::SavedLearner saved = taskff::LoadSavedLearner(a.state, DefaultCacheDir());
  const taskff::Scene& scene = saved.scene;
  taskff::Plant* plant = saved.plant.get();
  taskff::Learner* learner = saved.learner.get();
  std::vector<Eigen::VectorXd> tasks;
  if (a.tasks && a.heldout) throw std::invalid_argument("--tasks and --heldout exclude each other");
  if (a.tasks) {
    if (a.tasks->empty())
      throw std::invalid_argument("--tasks is empty: give tasks as 'p1,p2,p3;p1,p2,p3'");
    const std::vector<std::string> items = taskff::SplitAt(*a.tasks, ';');
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string what = "--tasks: task " + std::to_string(i + 1);
      const std::vector<double> v = taskff::ParseNumberList(items[i], ',', what);
      if (static_cast<int>(v.size()) != learner->np()) {
        throw std::invalid_argument(what + " '" + items[i] + "' has " + std::to_string(v.size()) +
                                    " values, the learner expects " +
                                    std::to_string(learner->np()));
      }
      tasks.push_back(ToVector(v));
    }
  } else if (a.heldout) {
    tasks = taskff::MakeTasks(taskff::TaskGenerator::kUniform, plant->task_box(), *a.heldout, 4242);
  } else {
    tasks = taskff::HeldoutTasks(scene, plant->task_box());
  }
  double sum0 = 0, sum = 0;
  std::printf("task  p  |Y(U=0)|  |Y(U learned)|\n");
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const Eigen::VectorXd u = learner->Predict(tasks[i]);
    const taskff::TaskResult r0 = plant->Run(tasks[i], Eigen::VectorXd::Zero(plant->nu()));
    const taskff::TaskResult r = plant->Run(tasks[i], u);
    const double n0 = r0.ok() ? r0.y.norm() : INFINITY, n = r.ok() ? r.y.norm() : INFINITY;
    sum0 += n0;
    sum += n;
    std::printf("%zu  [", i + 1);
    for (Eigen::Index j = 0; j < tasks[i].size(); ++j)
      std::printf("%s%.4f", j ? ", " : "", tasks[i][j]);
    std::printf("]  %s  %s\n", taskff::FormatDouble(n0).c_str(), taskff::FormatDouble(n).c_str());
  }
  std::printf("R = mean|Y(U=0)| / mean|Y| = %s over %zu tasks\n",
              taskff::FormatDouble(sum0 / sum).c_str(), tasks.size());
  return kExitOk;
}

#ifdef TASKFF_WITH_RENDER
struct RenderArgs {
  std::vector<double> task;
  std::string state;
  std::vector<double> u;
  std::string out;
  std::string size = "640x480";
  double fps = 30;
  std::string quality = "fast";
  std::string camera = "oblique";
  bool side_by_side = false;
  bool no_overlay = false;
  bool no_ghost = false;
  bool mp4 = false;
  std::string video;
};

void AddRender(CLI::App& app, RenderArgs* a) {
  CLI::App* r =
      app.add_subcommand("render", "Render one task's motion to a numbered PNG sequence.");
  r->add_option("--task", a->task, "Task p1,p2,p3 (default: the papers' test motion)")
      ->delimiter(',');
  r->add_option("--state", a->state, "Feedforward from a saved learner (learner_state.json)");
  r->add_option("--u", a->u, "Explicit feedforward weights U")->delimiter(',');
  r->add_option("--out", a->out,
                "Output folder for frame_00000.png, ... (with --video: only where ffmpeg is "
                "missing; default FILE's name + _frames)");
  r->add_option("--size", a->size, "Frame size WxH")->capture_default_str();
  r->add_option("--fps", a->fps, "Frames per second")->capture_default_str();
  r->add_option("--quality", a->quality,
                "fast (no multisampling, small shadow map) or high (4x MSAA)")
      ->capture_default_str();
  r->add_option("--camera", a->camera, "oblique or top")->capture_default_str();
  r->add_flag("--side-by-side", a->side_by_side,
              "Learned (left) and zero feedforward (right) in one frame");
  r->add_flag("--no-overlay", a->no_overlay, "No time and task text");
  r->add_flag("--no-ghost", a->no_ghost, "No translucent goal pose");
  r->add_option("--video", a->video,
                "Pipe the frames to ffmpeg into this MP4 (H.264, yuv420p) instead of PNGs; "
                "where ffmpeg is missing, a notice and the PNG frames");
  r->add_flag("--mp4", a->mp4, "The PNG frames and OUT/motion.mp4 (where ffmpeg is installed)");
}

// The frames' options from render's arguments, each checked.
taskff::MotionOptions RenderOptionsOf(const RenderArgs& a) {
  if (!a.state.empty() && !a.u.empty())
    throw std::invalid_argument("--state and --u exclude each other");
  if (a.side_by_side && a.state.empty() && a.u.empty()) {
    throw std::invalid_argument(
        "--side-by-side compares a feedforward (left) with zero feedforward (right): give it with "
        "--state or --u");
  }
  taskff::MotionOptions options;
  const std::size_t x = a.size.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    std::size_t used = 0;
    options.render.width = std::stoi(a.size.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("");
    options.render.height = std::stoi(a.size.substr(x + 1), &used);
    if (used != a.size.size() - x - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--size must be WxH, e.g. 640x480, got '" + a.size + "'");
  }
  if (a.quality != "fast" && a.quality != "high") {
    throw std::invalid_argument("--quality must be fast or high, got '" + a.quality + "'");
  }
  options.render.high_quality = a.quality == "high";
  options.render.camera = a.camera;
  options.fps = a.fps;
  options.side_by_side = a.side_by_side;
  options.label = a.u.empty() ? "learned feedforward" : "given feedforward (--u)";
  options.overlay = !a.no_overlay;
  options.ghost = !a.no_ghost;
  if (a.out.empty() && a.video.empty())
    throw std::invalid_argument("give --out DIR or --video FILE");
  if (a.mp4 && !a.video.empty())
    throw std::invalid_argument("--mp4 and --video exclude each other");
  options.video = a.mp4 ? a.out + "/motion.mp4" : a.video;
  options.frames = a.video.empty();
  if (!options.video.empty() && !taskff::FfmpegAvailable()) {
    std::fprintf(stderr,
                 "taskff render: ffmpeg not found, no video (the PNG frames are written)\n");
    options.video.clear();
    options.frames = true;
  }
  return options;
}

// Where the PNG frames go: --out, or beside the --video file (FILE's name + _frames) when
// ffmpeg is missing and no --out is given.
std::string FramesFolder(const RenderArgs& a) {
  if (!a.out.empty()) return a.out;
  std::filesystem::path v(a.video);
  return (v.parent_path() / (v.stem().string() + "_frames")).string();
}

int RunRender(const RenderArgs& a) {
  const taskff::MotionOptions options = RenderOptionsOf(a);
  std::unique_ptr<taskff::ArmPlant> arm;
  std::unique_ptr<taskff::Learner> learner;
  if (!a.state.empty()) {
    taskff::SavedLearner saved = taskff::LoadSavedLearner(a.state, DefaultCacheDir());
    const taskff::ArmPlant* plant = taskff::RenderableArm(*saved.plant);
    if (plant == nullptr) {
      throw std::invalid_argument("state file '" + a.state + "' is of a '" + saved.plant->name() +
                                  "' plant, not the arm: nothing to render");
    }
    arm = std::make_unique<taskff::ArmPlant>(*plant);
    learner = std::move(saved.learner);
  } else {
    arm = std::make_unique<taskff::ArmPlant>();
  }
  const Eigen::VectorXd p = a.task.empty() ? arm->TestMotion() : ToVector(a.task);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(arm->nu());
  if (learner) {
    if (p.size() != learner->np()) {
      throw std::invalid_argument("--task has " + std::to_string(p.size()) +
                                  " values, the learner expects " + std::to_string(learner->np()));
    }
    u = learner->Predict(p);
  }
  if (!a.u.empty()) u = ToVector(a.u);
  const std::string out = FramesFolder(a);
  const taskff::MotionStats s = taskff::RenderMotion(*arm, p, u, out, options);
  std::printf("%d frames %dx%d at %g fps in %s (%s, %s)\n", s.frames, options.render.width,
              options.render.height, options.fps,
              options.frames ? out.c_str() : options.video.c_str(), a.quality.c_str(),
              s.backend.c_str());
  std::printf(
      "  %.1f frames/s end to end; per frame: render %.2f ms, read-back %.2f ms, encode %.2f ms "
      "(other thread)\n",
      s.frames / s.total_s, 1e3 * s.render_s / s.frames, 1e3 * s.read_s / s.frames,
      1e3 * s.encode_s / s.frames);
  if (!s.video.empty()) std::printf("  %s\n", s.video.c_str());
  return kExitOk;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"taskff: task-level learning of feedforward control on a MuJoCo flexible arm"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("taskff ") + TASKFF_VERSION);
  SimulateArgs simulate;
  AddSimulate(app, &simulate);
  RunArgs run;
  AddRun(app, &run);
  CompareArgs compare;
  AddCompare(app, &compare);
  SweepArgs sweep;
  AddSweep(app, &sweep);
  EvalArgs eval;
  AddEval(app, &eval);
  ReportArgs report;
  report.cache = DefaultCacheDir();
  AddReport(app, &report);
#ifdef TASKFF_WITH_RENDER
  RenderArgs render;
  AddRender(app, &render);
#endif
  if (argc >= 2 && argv[1][0] != '-') {  // CLI11 would only say that a subcommand is required
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      std::cerr << "taskff: unknown subcommand '" << argv[1] << "' (known: " << known << ")\n";
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (app.got_subcommand("simulate")) return RunSimulate(simulate);
    if (app.got_subcommand("run")) return RunRun(run);
    if (app.got_subcommand("compare")) return RunCompare(compare);
    if (app.got_subcommand("sweep")) return RunSweep(sweep);
    if (app.got_subcommand("collect")) return RunCollect(sweep.out);
    if (app.got_subcommand("eval")) return RunEval(eval);
    if (app.got_subcommand("report")) return RunReport(report);
#ifdef TASKFF_WITH_RENDER
    if (app.got_subcommand("render")) return RunRender(render);
#endif
  } catch (const std::invalid_argument& e) {
    std::cerr << "taskff: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::runtime_error& e) {  // model files, output files
    std::cerr << "taskff: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "taskff: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}
