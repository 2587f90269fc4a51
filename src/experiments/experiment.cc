#include "src/experiments/experiment.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include "src/plants/arm_plant.h"
#include "src/io/csv.h"
#include "src/plants/mujoco_util.h"
#include "src/io/plot.h"
#include "src/numerics/random.h"

#ifndef TASKFF_VERSION
#define TASKFF_VERSION "unknown"
#endif

namespace taskff {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

int Threads(int requested) {
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

// Evaluates frozen learners on the held-out set: jobs are (slot, task), done by
// background workers, each with its own copy of the slot's plant (the plant as it was
// when the snapshot was taken: scene events change it); Wait() lets the caller help.
class HeldoutPool {
 public:
  HeldoutPool(std::vector<Eigen::VectorXd> tasks, int background) : tasks_(std::move(tasks)) {
    for (int i = 0; i < background; ++i) workers_.emplace_back([this] { Work(false); });
  }

  // The held-out measure is noise-free: a noise-free copy of `plant`, for Submit.
  static std::shared_ptr<const Plant> Prototype(const Plant& plant) {
    std::shared_ptr<Plant> p = plant.Clone();
    p->SetMeasurementNoise(0.0, 0);
    return p;
  }
  ~HeldoutPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  // A slot whose results are already known (restored from a checkpoint).
  int AddCompleted(std::vector<double> norms, int diverged) {
    std::lock_guard<std::mutex> lock(mutex_);
    slots_.push_back(Slot{nullptr, nullptr, std::move(norms), diverged});
    return static_cast<int>(slots_.size()) - 1;
  }

  // The held-out tasks with the learner's Predict on `plant` (a Prototype); a null learner
  // means U = 0.
  int Submit(std::shared_ptr<const Learner> learner, std::shared_ptr<const Plant> plant) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int slot = static_cast<int>(slots_.size());
    slots_.push_back(Slot{std::move(learner), std::move(plant), std::vector<double>(tasks_.size(), 0.0), 0});
    for (std::size_t i = 0; i < tasks_.size(); ++i) queue_.push({slot, static_cast<int>(i)});
    cv_.notify_all();
    return slot;
  }

  // Works on the queue until it and every job in flight are done.
  void Wait() {
    Work(true);
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [this] { return queue_.empty() && in_flight_ == 0; });
  }

  const std::vector<double>& norms(int slot) const { return slots_[slot].norms; }
  int diverged(int slot) const { return slots_[slot].diverged; }
  const std::vector<Eigen::VectorXd>& tasks() const { return tasks_; }

 private:
  struct Slot {
    std::shared_ptr<const Learner> learner;
    std::shared_ptr<const Plant> plant;
    std::vector<double> norms;
    int diverged;
  };

  void Work(bool until_empty) {
    std::map<const Plant*, std::unique_ptr<Plant>> mine;  // a copy per prototype
    Eigen::VectorXd u;
    while (true) {
      std::pair<int, int> job;
      std::shared_ptr<const Learner> learner;
      std::shared_ptr<const Plant> prototype;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (until_empty) {
          if (queue_.empty()) return;
        } else {
          cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
          if (queue_.empty()) return;  // stopping
        }
        job = queue_.front();
        queue_.pop();
        ++in_flight_;
        learner = slots_[job.first].learner;
        prototype = slots_[job.first].plant;
      }
      std::unique_ptr<Plant>& plant = mine[prototype.get()];
      if (!plant) plant = prototype->Clone();
      u.resize(plant->nu());
      const Eigen::VectorXd& p = tasks_[job.second];
      if (learner) learner->Predict(p, u);
      else u.setZero();
      const TaskResult r = plant->Run(p, u);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        slots_[job.first].norms[job.second] = r.ok() ? r.y.norm() : INFINITY;
        if (!r.ok()) ++slots_[job.first].diverged;
        --in_flight_;
      }
      done_cv_.notify_all();
    }
  }

  std::vector<Eigen::VectorXd> tasks_;
  std::vector<Slot> slots_;
  std::queue<std::pair<int, int>> queue_;
  int in_flight_ = 0;
  bool stop_ = false;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable done_cv_;
  std::vector<std::thread> workers_;
};

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

// Keeps the first `rows` lines after the header of a CSV file written by an interrupted
// run (the rows after its last checkpoint are recomputed); returns the kept text.
std::string KeepRows(const std::string& path, int rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot resume: '" + path + "' is missing");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::size_t end = 0;
  for (int line = 0; line <= rows; ++line) {  // the header and `rows` complete lines
    const std::size_t nl = text.find('\n', end);
    if (nl == std::string::npos) {
      throw std::runtime_error("cannot resume: '" + path + "' has fewer rows than the checkpoint (" +
                               std::to_string(rows) + ")");
    }
    end = nl + 1;
  }
  return text.substr(0, end);
}

Json RngStateToJson(const Rng::State& st) {
  return Json{{"s", {st.s[0], st.s[1], st.s[2], st.s[3]}}, {"spare_normal", st.spare_normal},
              {"has_spare", st.has_spare}};
}

Rng::State RngStateFromJson(const Json& j) {
  Rng::State st{};
  for (int i = 0; i < 4; ++i) st.s[i] = j.at("s").at(i).get<std::uint64_t>();
  st.spare_normal = j.at("spare_normal").get<double>();
  st.has_spare = j.at("has_spare").get<bool>();
  return st;
}

constexpr const char* kCheckpointFormat = "taskff-checkpoint";
constexpr int kCheckpointVersion = 1;

std::string PColumns(int np) {
  std::string s;
  for (int i = 0; i < np; ++i) s += ",p" + std::to_string(i + 1);
  return s;
}

// The scene's events as labelled vertical lines of a plot over tasks (none without events).
std::string EventLines(const Scene& scene) {
  std::ostringstream gp;
  for (std::size_t e = 0; e < scene.events.size(); ++e) {
    const int a = scene.events[e].at;
    gp << "set arrow from " << a << ", graph 0 to " << a << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#d62728'\n"
       << "set label 'event " << e + 1 << "' at " << a << ", graph 0.97 offset 0.5, 0 tc rgb '#d62728'\n";
  }
  return gp.str();
}

void DrawRunPlots(const std::string& dir, const Scene& scene, const RunResult& result, int np, bool arm) {
  std::ostringstream fig5;
  fig5 << "set title " << GnuplotQuote(scene.name + ": learning curve (online ‖Y‖ per task)") << "\n"
       << "set xlabel 'task k'\nset ylabel '‖Y‖'\nset logscale y\nset grid\nset key top right\n"
       << EventLines(scene) << "plot 'curve.csv' every ::1 using 1:" << (2 + np)
       << " with linespoints pt 7 ps 0.4 lw 1 title 'online ‖Y(k)‖'";
  if (!result.checkpoints.empty()) {
    fig5 << ", 'heldout_curve.csv' every ::1 using 1:3 with linespoints lw 2 pt 5 title 'held-out mean ‖Y‖',"
         << " 'heldout_curve.csv' every ::1 using 1:2 with lines dt 2 lw 2 title 'held-out mean ‖Y‖, U = 0'";
  }
  Plot(dir, "fig5_learning_curve", fig5.str());
  if (!arm) return;
  Plot(dir, "fig6_feedforward",
       "set title 'learned feedforward u(t), test motion'\nset xlabel 't'\nset ylabel 'u'\nset grid\n"
       "plot 'test_motion_learned.csv' every ::1 using 1:8 with lines lw 2 title 'shoulder u1',"
       " '' every ::1 using 1:9 with lines lw 2 dt 2 title 'elbow u2'");
  const char* deformation =
      "set xlabel 't'\nset ylabel 'q − γ'\nset grid\nset arrow from 1.5, graph 0 to 1.5, graph 1 nohead dt 3\n"
      "plot '%s' every ::1 using 1:($2-$4) with lines lw 2 title 'shoulder q1 − γ1',"
      " '' every ::1 using 1:($3-$5) with lines lw 2 dt 2 title 'elbow q2 − γ2'";
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, deformation, "test_motion_learned.csv");
  Plot(dir, "fig7_deformation_learned", std::string("set title 'joint deformation, learned feedforward'\n") + buffer);
  std::snprintf(buffer, sizeof buffer, deformation, "test_motion_zero.csv");
  Plot(dir, "fig8_deformation_zero", std::string("set title 'joint deformation, zero feedforward'\n") + buffer);
}

}  // namespace

Json JsonNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

LearnerContext MakeLearnerContext(const Scene& scene, const LearnerSpec& spec, const Plant& plant,
                                  const RunOptions& options) {
  LearnerContext c = LearnerContext::ForPlant(plant);
  const LearnerTraits::Model wants = TraitsOfLearner(spec.name).model;
  if (wants != LearnerTraits::Model::kNone) {
    const bool plant_itself = spec.true_model || wants == LearnerTraits::Model::kPlant;
    const PlantSpec& model = plant_itself ? scene.plant : scene.model_spec();
    std::unique_ptr<Plant> m = MakePlant(model, 0);
    m->SetMeasurementNoise(0.0, 0);  // offline: exact evaluations
    c.model = std::move(m);
    c.model_id = model.json.dump();
  }
  c.cache_dir = options.cache_dir;
  c.threads = Threads(options.threads);
  return c;
}

std::unique_ptr<Learner> MakeSceneLearner(const Scene& scene, const LearnerSpec& spec,
                                          const LearnerContext& context) {
  Json options = spec.options;
  if (TraitsOfLearner(spec.name).seeded && !options.contains("seed")) {
    options["seed"] = static_cast<int>(DeriveSeed(scene.seed, "self-excitation") & 0x7fffffff);
  }
  return MakeLearner(spec.name, options, context);
}

namespace {

// The learner's options are part of the scene: checked before any work or any file,
// and reported with the scene's file and field.
void CheckSceneLearner(const Scene& scene, const LearnerSpec& spec, const std::string& field, const Plant& plant) {
  try {
    CheckLearnerOptions(spec.name, spec.options, LearnerContext::ForPlant(plant));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("scene '" + scene.file + "': field '" + field + "': " + e.what());
  }
}

}  // namespace

void CheckSceneRunnable(const Scene& scene) {
  const std::unique_ptr<Plant> plant = MakePlant(scene.plant, 0);
  CheckSceneLearner(scene, scene.learner, "learner", *plant);
}

namespace {

Json NumbersToJson(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(JsonNumber(x));
  return a;
}

// The inverse of NumbersToJson for norms: "inf" and "nan" read back as ∞ (a diverged task).
std::vector<double> NormsFromJson(const Json& j) {
  std::vector<double> v;
  for (const Json& x : j) v.push_back(x.is_number() ? x.get<double>() : INFINITY);
  return v;
}

// How far learning has gone: what the task loop accumulates.
struct LearningProgress {
  int tasks_done = 0;
  std::vector<double> online_norm_y;  // ‖Y(k)‖ per task, ∞ for a diverged one
  std::map<std::string, int> outcomes;
  double physics_s = 0;
  double learner_s = 0;
};

struct HeldoutNorms {
  std::vector<double> norms;  // ‖Y‖ per held-out task
  int diverged = 0;
};

// Everything a checkpoint holds: what is needed to continue after progress.tasks_done.
// Written and read side by side, so that a field added to one is not missed in the other.
struct CheckpointState {
  Json scene;
  std::string scene_file;
  LearningProgress progress;
  Json learner;      // Learner::SaveState()
  Rng::State noise;  // the plant's measurement-noise stream
  HeldoutNorms zero;                                    // U = 0
  std::vector<HeldoutNorms> event_zero;                 // U = 0 on the plant of each event applied
  std::vector<std::pair<int, HeldoutNorms>> snapshots;  // (tasks learned, results)

  static Json HeldoutToJson(const HeldoutNorms& h) {
    return Json{{"norms", NumbersToJson(h.norms)}, {"diverged", h.diverged}};
  }
  static HeldoutNorms HeldoutFromJson(const Json& j) {
    return {NormsFromJson(j.at("norms")), j.at("diverged").get<int>()};
  }

  Json ToJson() const {
    Json snaps = Json::array();
    for (const auto& [tasks, h] : snapshots) {
      Json s = HeldoutToJson(h);
      s["tasks"] = tasks;
      snaps.push_back(s);
    }
    Json j{{"scene", scene},
            {"scene_file", scene_file},
            {"tasks_done", progress.tasks_done},
            {"learner", learner},
            {"noise", RngStateToJson(noise)},
            {"online_norm_y", NumbersToJson(progress.online_norm_y)},
            {"outcomes", progress.outcomes},
            {"physics_s", progress.physics_s},
            {"learner_s", progress.learner_s},
            {"zero", HeldoutToJson(zero)},
            {"snapshots", snaps}};
    for (const HeldoutNorms& h : event_zero) j["event_zero"].push_back(HeldoutToJson(h));  // only with events
    return j;
  }

  static CheckpointState FromJson(const Json& j) {
    CheckpointState c;
    c.scene = j.at("scene");
    c.scene_file = j.at("scene_file").get<std::string>();
    c.progress.tasks_done = j.at("tasks_done").get<int>();
    c.learner = j.at("learner");
    c.noise = RngStateFromJson(j.at("noise"));
    c.progress.online_norm_y = NormsFromJson(j.at("online_norm_y"));
    c.progress.outcomes = j.at("outcomes").get<std::map<std::string, int>>();
    c.progress.physics_s = j.at("physics_s").get<double>();
    c.progress.learner_s = j.at("learner_s").get<double>();
    c.zero = HeldoutFromJson(j.at("zero"));
    for (const Json& e : j.value("event_zero", Json::array())) c.event_zero.push_back(HeldoutFromJson(e));
    for (const Json& s : j.at("snapshots")) c.snapshots.emplace_back(s.at("tasks").get<int>(), HeldoutFromJson(s));
    return c;
  }
};

// Every file a run writes into its folder, the plots' scripts and logs and the motion
// strip (tools/taskff.cc) included: what a new run clears, and whose temporaries it removes.
const char* const kRunFiles[] = {
    "curve.csv", "timing.csv", "heldout.csv", "heldout_curve.csv", "summary.json", "timing.json",
    "learner_state.json", "checkpoint.json", "test_motion_learned.csv", "test_motion_zero.csv",
    "fig5_learning_curve.png", "fig5_learning_curve.gp", "fig5_learning_curve.gp.log", "fig6_feedforward.png",
    "fig6_feedforward.gp", "fig6_feedforward.gp.log", "fig7_deformation_learned.png", "fig7_deformation_learned.gp",
    "fig7_deformation_learned.gp.log", "fig8_deformation_zero.png", "fig8_deformation_zero.gp",
    "fig8_deformation_zero.gp.log", "motion_strip.png"};

// The plant epoch of a held-out checkpoint after `tasks` tasks: the number of events
// applied by then (a snapshot is measured on the plant of the task just run).
std::size_t EpochAt(const Scene& scene, int tasks) {
  std::size_t e = 0;
  while (e < scene.events.size() && scene.events[e].at <= tasks) ++e;
  return e;
}

// The held-out checkpoints of a scene: heldout.at and the last task, sorted, unique.
std::vector<int> HeldoutCheckpoints(const Scene& scene) {
  std::vector<int> at = scene.heldout_at;
  at.push_back(scene.task_count);
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end()), at.end());
  return at;
}

// One run of a scene. Its public steps are the data path:
//   SceneRun run(scene, options);          open the folder, or resume from its checkpoint
//   while (!run.finished()) {
//     run.LearnTask();                     propose → run → observe → record
//     run.BetweenTasks();                  snapshots due, checkpoint, progress line
//   }
//   run.Finish();                          held-out results, result files, plots
class SceneRun {
 public:
  SceneRun(const Scene& scene, const RunOptions& options);
  ~SceneRun() { CloseLogs(); }
  SceneRun(const SceneRun&) = delete;
  SceneRun& operator=(const SceneRun&) = delete;

  bool finished() const { return progress_.tasks_done >= scene_.task_count; }
  void LearnTask();
  // Between tasks: the only point at which the run's state is whole (every file and the
  // learner agree on tasks_done). Scene events act here, before the next task.
  void BetweenTasks();
  RunResult Finish();

 private:
  void Open();
  void Resume();
  void OpenLogs();
  void CloseLogs();
  void SubmitSnapshotsDue();
  void SwitchPlant(const SceneEvent& event);
  void ApplyEventsDue();
  std::size_t events_applied() const { return heldout_plants_.size() - 1; }
  CheckpointState Snapshot();
  void CheckCurve(const std::string& kept) const;
  void RemoveTemporaries() const;
  void ClearEarlierRun() const;
  void WriteCheckpoint() {
    WriteFileDurably(dir_ + "/checkpoint.json", SealJson(kCheckpointFormat, kCheckpointVersion, Snapshot().ToJson()));
  }
  void Record(const Eigen::VectorXd& p, double norm_y, Outcome outcome, const double seconds[3]);
  void PrintProgress(double norm_y) const;
  std::vector<Checkpoint> HeldoutResults() const;
  void WriteHeldoutFiles(const std::vector<Checkpoint>& checkpoints) const;
  void WriteTestMotion();
  Json Summary(const RunResult& result) const;
  Json EventRecovery(std::size_t e, const RunResult& result) const;
  Json Timing(double heldout_tail_s) const;

  const Scene& scene_;
  const RunOptions& options_;
  const std::string dir_;
  const Clock::time_point start_ = Clock::now();
  const int threads_;
  std::unique_ptr<Plant> plant_;
  const ArmPlant* arm_ = nullptr;  // the plant, if it is the arm (test motion, bare-stepping cost)
  std::unique_ptr<Learner> learner_;
  double offline_s_ = 0;
  std::vector<Eigen::VectorXd> tasks_;
  const std::vector<int> at_;  // held-out checkpoints
  std::unique_ptr<HeldoutPool> pool_;
  LearningProgress progress_;
  // The plant of each epoch, noise-free, for the held-out set: the scene's, then each
  // event's as it is applied; and the U = 0 slot of each.
  std::vector<std::shared_ptr<const Plant>> heldout_plants_;
  std::vector<int> zero_slots_;
  std::vector<int> slots_;  // one per entry of at_ reached
  std::FILE* curve_ = nullptr;
  std::FILE* timing_ = nullptr;
  Eigen::VectorXd u_;
  const bool tty_ = isatty(fileno(stderr)) != 0;
};

SceneRun::SceneRun(const Scene& scene, const RunOptions& options)
    : scene_(scene), options_(options), dir_(options.out_dir), threads_(Threads(options.threads)),
      at_(HeldoutCheckpoints(scene)) {
  plant_ = MakePlant(scene.plant, DeriveSeed(scene.seed, "noise"));
  arm_ = dynamic_cast<const ArmPlant*>(plant_.get());
  CheckSceneLearner(scene, scene.learner, "learner", *plant_);
  EnsureWritableDir(dir_);
  const LearnerContext context = MakeLearnerContext(scene, scene.learner, *plant_, options);
  const Clock::time_point offline_start = Clock::now();
  learner_ = MakeSceneLearner(scene, scene.learner, context);
  offline_s_ = Seconds(offline_start, Clock::now());
  tasks_ = SceneTasks(scene, plant_->task_box());
  pool_ = std::make_unique<HeldoutPool>(HeldoutTasks(scene, plant_->task_box()), std::max(0, threads_ - 1));
  heldout_plants_.push_back(HeldoutPool::Prototype(*plant_));
  u_.resize(plant_->nu());
  if (options.resume) Resume();
  else Open();
  OpenLogs();
  SubmitSnapshotsDue();  // the learner before any task (at = 0)
  ApplyEventsDue();      // an event at task 1
}

void SceneRun::Open() {
  ClearEarlierRun();
  WriteFileDurably(dir_ + "/curve.csv", "k" + PColumns(plant_->np()) + ",norm_y,norm_u,outcome\n");
  WriteFileDurably(dir_ + "/timing.csv", "k,propose_us,plant_ms,observe_us\n");
  zero_slots_.push_back(pool_->Submit(nullptr, heldout_plants_[0]));
}

void SceneRun::Resume() {
  const CheckpointState cp = CheckpointState::FromJson(OpenCheckpoint(dir_));
  if (cp.scene != scene_.json) {
    throw std::invalid_argument("cannot resume: the checkpoint in '" + dir_ +
                                "' is of another scene or seed (run it with that scene, or use another --out)");
  }
  progress_ = cp.progress;
  learner_->LoadState(cp.learner);
  zero_slots_.push_back(pool_->AddCompleted(cp.zero.norms, cp.zero.diverged));
  if (cp.event_zero.size() > scene_.events.size()) throw std::invalid_argument("cannot resume: the checkpoint has more events than the scene");
  for (std::size_t e = 0; e < cp.event_zero.size(); ++e) {  // the plant as it was at the checkpoint
    SwitchPlant(scene_.events[e]);
    zero_slots_.push_back(pool_->AddCompleted(cp.event_zero[e].norms, cp.event_zero[e].diverged));
  }
  plant_->set_noise_state(cp.noise);
  for (const auto& snapshot : cp.snapshots) {
    slots_.push_back(pool_->AddCompleted(snapshot.second.norms, snapshot.second.diverged));
  }
  RemoveTemporaries();  // of a write the kill interrupted
  // The rows after the checkpoint are recomputed; those before must be this run's.
  const std::string curve = KeepRows(dir_ + "/curve.csv", progress_.tasks_done);
  CheckCurve(curve);
  WriteFileDurably(dir_ + "/curve.csv", curve);
  WriteFileDurably(dir_ + "/timing.csv", KeepRows(dir_ + "/timing.csv", progress_.tasks_done));
}

// The rows of curve.csv kept on resume must be the checkpoint's: its header, and per task
// the scene's task and the ‖Y‖ the checkpoint recorded. A curve.csv of another run (a
// checkpoint copied or resumed in another run's folder) is refused, never mixed in.
void SceneRun::CheckCurve(const std::string& kept) const {
  const std::vector<std::string> lines = SplitAt(kept, '\n');
  auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("cannot resume: '" + dir_ + "/curve.csv' is not the run of its checkpoint (" + why + ")");
  };
  const std::string header = "k" + PColumns(plant_->np()) + ",norm_y,norm_u,outcome";
  if (lines.empty() || lines[0] != header) refuse("its header is not " + header);
  for (int k = 1; k <= progress_.tasks_done; ++k) {
    const std::vector<std::string> f = SplitAt(lines[k], ',');
    const int np = plant_->np();
    bool same = static_cast<int>(f.size()) == np + 4 && f[0] == std::to_string(k) &&
                f[1 + np] == FormatDouble(progress_.online_norm_y[k - 1]);
    for (int j = 0; same && j < np; ++j) same = f[1 + j] == FormatDouble(tasks_[k - 1][j]);
    if (!same) refuse("task " + std::to_string(k) + " differs");
  }
}

// Removes the temporaries (NAME.tmp…) of the run's own files that a killed write left.
void SceneRun::RemoveTemporaries() const {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    for (const char* own : kRunFiles) {
      if (name.rfind(std::string(own) + ".tmp", 0) == 0) fs::remove(e.path(), ec);
    }
  }
}

// A new run in a folder that holds an earlier run's results clears the files a run
// writes (and only those), and says so: nothing of the earlier run stays beside the new.
void SceneRun::ClearEarlierRun() const {
  namespace fs = std::filesystem;
  int removed = 0;
  std::error_code ec;
  for (const char* own : kRunFiles) removed += fs::remove(fs::path(dir_) / own, ec) ? 1 : 0;
  RemoveTemporaries();
  if (removed > 0 && options_.progress) {
    std::fprintf(stderr, "taskff run: '%s' held an earlier run's results: removed its %d files first\n", dir_.c_str(),
                 removed);
  }
}

void SceneRun::OpenLogs() {
  curve_ = std::fopen((dir_ + "/curve.csv").c_str(), "a");
  timing_ = std::fopen((dir_ + "/timing.csv").c_str(), "a");
  if (curve_ == nullptr || timing_ == nullptr) throw std::runtime_error("cannot write '" + dir_ + "/curve.csv'");
}

void SceneRun::CloseLogs() {
  if (curve_ != nullptr) std::fclose(curve_);
  if (timing_ != nullptr) std::fclose(timing_);
  curve_ = timing_ = nullptr;
}

// Frozen copies of the learner for the held-out checkpoints reached, measured on the
// plant of the task just run.
void SceneRun::SubmitSnapshotsDue() {
  while (slots_.size() < at_.size() && at_[slots_.size()] <= progress_.tasks_done) {
    slots_.push_back(pool_->Submit(std::shared_ptr<const Learner>(learner_->Clone()), heldout_plants_.back()));
  }
}

// The plant changes under the learner, which is not told; the noise stream goes on.
void SceneRun::SwitchPlant(const SceneEvent& event) {
  std::unique_ptr<Plant> next = MakePlant(event.plant, DeriveSeed(scene_.seed, "noise"));
  next->set_noise_state(plant_->noise_state());
  plant_ = std::move(next);
  arm_ = dynamic_cast<const ArmPlant*>(plant_.get());
  heldout_plants_.push_back(HeldoutPool::Prototype(*plant_));
}

// The events whose task is the next one: the plant for it, and U = 0 measured on it.
void SceneRun::ApplyEventsDue() {
  while (events_applied() < scene_.events.size() &&
         scene_.events[events_applied()].at <= progress_.tasks_done + 1) {
    SwitchPlant(scene_.events[events_applied()]);
    zero_slots_.push_back(pool_->Submit(nullptr, heldout_plants_.back()));
  }
}

// Pending held-out snapshots are finished first, so the checkpoint holds results, not
// learner copies.
CheckpointState SceneRun::Snapshot() {
  pool_->Wait();
  CheckpointState cp;
  cp.scene = scene_.json;
  cp.scene_file = scene_.file;
  cp.progress = progress_;
  cp.learner = learner_->SaveState();
  cp.noise = plant_->noise_state();
  cp.zero = {pool_->norms(zero_slots_[0]), pool_->diverged(zero_slots_[0])};
  for (std::size_t e = 1; e < zero_slots_.size(); ++e) {
    cp.event_zero.push_back({pool_->norms(zero_slots_[e]), pool_->diverged(zero_slots_[e])});
  }
  for (std::size_t c = 0; c < slots_.size(); ++c) {
    cp.snapshots.emplace_back(at_[c], HeldoutNorms{pool_->norms(slots_[c]), pool_->diverged(slots_[c])});
  }
  return cp;
}

void SceneRun::LearnTask() {
  const Eigen::VectorXd& p = tasks_[progress_.tasks_done];
  const Clock::time_point t0 = Clock::now();
  learner_->Propose(p, u_);
  const Clock::time_point t1 = Clock::now();
  const TaskResult r = plant_->Run(p, u_);
  const Clock::time_point t2 = Clock::now();
  const Outcome outcome = learner_->Observe(p, u_, r);
  const Clock::time_point t3 = Clock::now();
  const double seconds[3] = {Seconds(t0, t1), Seconds(t1, t2), Seconds(t2, t3)};
  Record(p, r.ok() ? r.y.norm() : INFINITY, outcome, seconds);
}

// seconds: propose, plant, observe.
void SceneRun::Record(const Eigen::VectorXd& p, double norm_y, Outcome outcome, const double seconds[3]) {
  const int k = ++progress_.tasks_done;
  progress_.physics_s += seconds[1];
  progress_.learner_s += seconds[0] + seconds[2];
  ++progress_.outcomes[ToString(outcome)];
  progress_.online_norm_y.push_back(norm_y);
  std::fprintf(curve_, "%d", k);
  for (Eigen::Index i = 0; i < p.size(); ++i) std::fprintf(curve_, ",%s", FormatDouble(p[i]).c_str());
  std::fprintf(curve_, ",%s,%s,%s\n", FormatDouble(norm_y).c_str(), FormatDouble(u_.norm()).c_str(), ToString(outcome));
  std::fflush(curve_);  // a killed run leaves a readable curve up to its last task
  std::fprintf(timing_, "%d,%.3f,%.4f,%.3f\n", k, seconds[0] * 1e6, seconds[1] * 1e3, seconds[2] * 1e6);
  std::fflush(timing_);
}

void SceneRun::BetweenTasks() {
  const int k = progress_.tasks_done;
  SubmitSnapshotsDue();
  if (scene_.checkpoint_every > 0 && k % scene_.checkpoint_every == 0 && k < scene_.task_count) WriteCheckpoint();
  ApplyEventsDue();
  const int every = std::max(1, scene_.task_count / (tty_ ? 200 : 10));
  if (options_.progress && (k % every == 0 || k == scene_.task_count)) PrintProgress(progress_.online_norm_y.back());
}

void SceneRun::PrintProgress(double norm_y) const {
  const std::vector<double>& on = progress_.online_norm_y;
  const int k = progress_.tasks_done;
  const int window = std::min(k, 20);
  const double recent = std::accumulate(on.end() - window, on.end(), 0.0) / window;
  std::fprintf(stderr, "%staskff run %s: task %d/%d  ‖Y‖ %.4g  mean of last %d %.4g  %.1f s%s", tty_ ? "\r" : "",
               scene_.name.c_str(), k, scene_.task_count, norm_y, window, recent, Seconds(start_, Clock::now()),
               tty_ ? "" : "\n");
}

RunResult SceneRun::Finish() {
  if (options_.progress && tty_) std::fprintf(stderr, "\n");
  CloseLogs();
  const Clock::time_point heldout_wait = Clock::now();
  pool_->Wait();
  const double heldout_tail_s = Seconds(heldout_wait, Clock::now());
  WriteCheckpoint();  // at the end too: a resumed finished run rewrites the same results
  RunResult result;
  result.checkpoints = HeldoutResults();
  result.online_norm_y = progress_.online_norm_y;
  WriteHeldoutFiles(result.checkpoints);
  WriteTestMotion();
  // State and summary: deterministic (times go to timing.json).
  const Json state{{"scene", scene_.json}, {"scene_file", scene_.file}, {"seed", scene_.seed},
                   {"tasks", scene_.task_count}, {"learner", learner_->SaveState()}};
  WriteFileDurably(dir_ + "/learner_state.json", SealJson(kLearnerStateFormat, kLearnerStateVersion, state));
  result.summary = Summary(result);
  if (const Json report = learner_->Report(); !report.is_null()) result.summary["learner_report"] = report;
  for (std::size_t e = 0; e < scene_.events.size(); ++e) result.summary["events"].push_back(EventRecovery(e, result));
  WriteFileDurably(dir_ + "/summary.json", result.summary.dump(2) + "\n");
  result.timing = Timing(heldout_tail_s);
  WriteFileDurably(dir_ + "/timing.json", result.timing.dump(2) + "\n");
  if (options_.plots && scene_.plots) DrawRunPlots(dir_, scene_, result, plant_->np(), arm_ != nullptr);
  return result;
}

std::vector<Checkpoint> SceneRun::HeldoutResults() const {
  std::vector<Checkpoint> checkpoints;
  for (std::size_t c = 0; c < slots_.size(); ++c) {
    Checkpoint cp;
    cp.tasks = at_[c];
    cp.mean_y0 = Mean(pool_->norms(zero_slots_[EpochAt(scene_, cp.tasks)]));  // the plant it was measured on
    cp.mean_y = Mean(pool_->norms(slots_[c]));
    cp.reduction = cp.mean_y0 / cp.mean_y;
    cp.diverged = pool_->diverged(slots_[c]);
    checkpoints.push_back(cp);
  }
  return checkpoints;
}

// heldout.csv (‖Y‖ per held-out task and checkpoint) and heldout_curve.csv (the means).
void SceneRun::WriteHeldoutFiles(const std::vector<Checkpoint>& checkpoints) const {
  const int np = plant_->np();
  std::vector<std::string> header = {"i"};
  for (int i = 0; i < np; ++i) header.push_back("p" + std::to_string(i + 1));
  header.push_back("norm_y0");
  for (std::size_t e = 1; e < zero_slots_.size(); ++e) header.push_back("norm_y0_event" + std::to_string(e));
  for (int a : at_) header.push_back("norm_y_k" + std::to_string(a));
  CsvWriter csv(dir_ + "/heldout.csv", header);
  std::vector<double> row(header.size());
  const std::vector<Eigen::VectorXd>& tasks = pool_->tasks();
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    row[0] = static_cast<double>(i + 1);
    for (int j = 0; j < np; ++j) row[1 + j] = tasks[i][j];
    const std::size_t z = zero_slots_.size();
    for (std::size_t e = 0; e < z; ++e) row[1 + np + e] = pool_->norms(zero_slots_[e])[i];
    for (std::size_t c = 0; c < slots_.size(); ++c) row[1 + np + z + c] = pool_->norms(slots_[c])[i];
    csv.Row(row.data());
  }
  csv.Close();
  CsvWriter hc(dir_ + "/heldout_curve.csv", {"tasks", "mean_norm_y0", "mean_norm_y", "reduction", "diverged"});
  for (const Checkpoint& cp : checkpoints) {
    const double r[] = {static_cast<double>(cp.tasks), cp.mean_y0, cp.mean_y, cp.reduction,
                        static_cast<double>(cp.diverged)};
    hc.Row(r);
  }
  hc.Close();
}

// The papers' test motion, learned and zero feedforward (Figs. 6–8), noise-free.
void SceneRun::WriteTestMotion() {
  if (arm_ == nullptr) return;
  std::unique_ptr<Plant> clean = heldout_plants_.back()->Clone();  // the plant as it is now, noise-free
  const Eigen::VectorXd p = arm_->TestMotion();
  Trajectory learned, zero;
  learner_->Predict(p, u_);
  clean->Run(p, u_, &learned);
  clean->Run(p, Eigen::VectorXd::Zero(plant_->nu()), &zero);
  WriteTrajectoryCsv(learned, dir_ + "/test_motion_learned.csv");
  WriteTrajectoryCsv(zero, dir_ + "/test_motion_zero.csv");
}

Json SceneRun::Summary(const RunResult& result) const {
  Json checkpoints = Json::array();
  Json reduction_at = Json::object();
  for (const Checkpoint& cp : result.checkpoints) {
    checkpoints.push_back({{"tasks", cp.tasks}, {"mean_norm_y0", JsonNumber(cp.mean_y0)},
                           {"mean_norm_y", JsonNumber(cp.mean_y)}, {"reduction", JsonNumber(cp.reduction)},
                           {"diverged", cp.diverged}});
    reduction_at[std::to_string(cp.tasks)] = JsonNumber(cp.reduction);
  }
  const std::vector<double>& on = result.online_norm_y;
  const int head = std::min<int>(10, static_cast<int>(on.size()));
  const int tail = std::min<int>(50, static_cast<int>(on.size()));
  return Json{
      {"program", "taskff"},
      {"version", TASKFF_VERSION},
      {"mujoco", MujocoVersion()},
      {"scene_file", scene_.file},
      {"name", scene_.name},
      {"seed", scene_.seed},
      {"learner", scene_.learner.name},
      {"reduction", JsonNumber(result.checkpoints.back().reduction)},
      {"reduction_at", reduction_at},
      {"heldout", {{"count", scene_.heldout_count}, {"seed", scene_.heldout_seed}, {"checkpoints", checkpoints}}},
      {"online",
       {{"tasks", scene_.task_count},
        {"mean_norm_y_first10", JsonNumber(Mean(std::vector<double>(on.begin(), on.begin() + head)))},
        {"mean_norm_y_last50", JsonNumber(Mean(std::vector<double>(on.end() - tail, on.end())))},
        {"outcomes", progress_.outcomes}}},
      {"scene", scene_.json}};
}

// What an event did and how the learner recovered: the online mean ‖Y‖ over the 10 tasks
// before and after it; held-out R at the last checkpoint before it (on the old plant),
// the worst R on the new plant, and the tasks learned on the new plant until R is back
// to 90 % of its value before, with the checkpoint spacing that bounds that number.
Json SceneRun::EventRecovery(std::size_t e, const RunResult& result) const {
  const SceneEvent& event = scene_.events[e];
  const int a = event.at;
  const int end = e + 1 < scene_.events.size() ? scene_.events[e + 1].at - 1 : scene_.task_count;
  const std::vector<double>& on = result.online_norm_y;
  auto mean = [&](int first, int last) {  // tasks first … last, 1-based, clipped
    first = std::max(first, 1);
    last = std::min(last, static_cast<int>(on.size()));
    return last < first ? NAN : Mean(std::vector<double>(on.begin() + first - 1, on.begin() + last));
  };
  double before = NAN, worst = INFINITY, recovered = NAN, resolution = NAN;
  int previous = -1;
  for (const Checkpoint& cp : result.checkpoints) {
    if (cp.tasks < a) before = cp.reduction;
    if (cp.tasks >= a && cp.tasks <= end) {
      worst = std::min(worst, cp.reduction);
      if (std::isnan(recovered) && cp.reduction >= 0.9 * before) {
        recovered = cp.tasks - (a - 1);
        resolution = previous < 0 ? NAN : cp.tasks - std::max(previous, a - 1);
      }
    }
    previous = cp.tasks;
  }
  return Json{{"at", a},
              {"set", event.set},
              {"online_mean_norm_y_before10", JsonNumber(mean(a - 10, a - 1))},
              {"online_mean_norm_y_after10", JsonNumber(mean(a, a + 9))},
              {"reduction_before", JsonNumber(before)},
              {"reduction_worst_after", JsonNumber(std::isinf(worst) ? NAN : worst)},
              {"tasks_to_90pct", std::isnan(recovered) ? Json("not reached") : Json(static_cast<int>(recovered))},
              {"tasks_to_90pct_resolution", JsonNumber(resolution)}};
}

// The speed target's unit: one task at the bare-stepping cost (the arm), else the
// measured cost of a task.
Json SceneRun::Timing(double heldout_tail_s) const {
  const double total_s = Seconds(start_, Clock::now());
  const double physics_s = progress_.physics_s;
  double bare_task = physics_s / scene_.task_count;
  if (arm_ != nullptr) {
    std::vector<double> t;
    for (int i = 0; i < 5; ++i) t.push_back(arm_->TimeBareStepping());
    std::sort(t.begin(), t.end());
    bare_task = t[2];
  }
  const double heldout_tasks = static_cast<double>(pool_->tasks().size()) * (zero_slots_.size() + slots_.size());
  const double budget = bare_task * (scene_.task_count + heldout_tasks / threads_);
  return Json{{"total_s", total_s},
              {"offline_s", offline_s_},
              {"physics_s", physics_s},
              {"learner_s", progress_.learner_s},
              {"heldout_tail_s", heldout_tail_s},
              {"task_cost_ms", physics_s / scene_.task_count * 1e3},
              {"bare_stepping_task_ms", bare_task * 1e3},
              {"heldout_tasks", heldout_tasks},
              {"threads", threads_},
              {"physics_budget_s", budget},
              {"ratio_to_physics", (total_s - offline_s_) / budget},
              {"resumed", options_.resume}};
}

}  // namespace

RunResult RunScene(const Scene& scene, const RunOptions& options) {
  SceneRun run(scene, options);
  while (!run.finished()) {
    run.LearnTask();
    run.BetweenTasks();
  }
  return run.Finish();
}

SavedLearner LoadSavedLearner(const std::string& path, const std::string& cache_dir) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("state file '" + path + "' cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  const std::string what = "state file '" + path + "'";
  return SavedLearnerFromPayload(OpenSealedJson(text.str(), kLearnerStateFormat, kLearnerStateVersion, what), what,
                                 cache_dir);
}

SavedLearner SavedLearnerFromPayload(const Json& state, const std::string& what, const std::string& cache_dir) {
  if (!state.is_object() || !state.contains("scene") || !state.contains("learner")) {
    throw std::invalid_argument(what + " is truncated or corrupt (no scene or learner)");
  }
  const Json& file = state.contains("scene_file") && state["scene_file"].is_string() ? state["scene_file"] : Json(what);
  SavedLearner saved{ParseScene(state.at("scene"), file.get<std::string>()), nullptr, nullptr};
  saved.plant = MakePlant(saved.scene.plant, 0);
  RunOptions options;
  options.cache_dir = cache_dir;
  LearnerContext context = MakeLearnerContext(saved.scene, saved.scene.learner, *saved.plant, options);
  context.restoring = true;
  saved.learner = MakeSceneLearner(saved.scene, saved.scene.learner, context);
  try {
    saved.learner->LoadState(state.at("learner"));
  } catch (const Json::exception& e) {  // a wrong type or a missing key inside the state
    throw std::invalid_argument(what + ": the learner's state is malformed: " + e.what());
  }
  return saved;
}

namespace {

// The colour of the l-th learner of a comparison plot: twelve distinct colours (gnuplot's
// default cycle repeats after eight, and a ninth learner took the first one's colour).
std::string LearnerColor(std::size_t l) {
  static const char* const kColors[] = {"#7f7f7f", "#1b9e77", "#1f78b4", "#e6ab02", "#a6761d", "#e7298a",
                                        "#66a61e", "#d95f02", "#7570b3", "#e31a1c", "#000000", "#17becf"};
  return std::string("rgb '") + kColors[l % 12] + "'";
}

// The plot clause of a comparison: per learner, its min–max band and its median as a
// line (`with` is "lines" or "linespoints"), from a CSV whose columns 2, 3, 4 (and so on,
// three per learner) hold median, min and max.
std::string BandPlot(const std::string& csv, const std::vector<LearnerSpec>& learners, const char* with) {
  std::ostringstream gp;
  for (std::size_t l = 0; l < learners.size(); ++l) {
    const int c = 2 + 3 * static_cast<int>(l);
    gp << (l ? ", " : "") << "'" << csv << "' every ::1 using 1:" << c + 1 << ":" << c + 2
       << " with filledcurves lc " << LearnerColor(l) << " notitle, '' every ::1 using 1:" << c << " with "
       << with << " lw 2 lc " << LearnerColor(l) << " title " << GnuplotQuote(learners[l].label);
  }
  return gp.str();
}

// R of each run at the checkpoint after `tasks` tasks (NaN where a run has none).
std::vector<double> ReductionsAt(const std::vector<const RunResult*>& runs, int tasks) {
  std::vector<double> r;
  for (const RunResult* run : runs) {
    double value = NAN;
    for (const Checkpoint& cp : run->checkpoints) {
      if (cp.tasks == tasks) value = cp.reduction;
    }
    r.push_back(value);
  }
  return r;
}

// comparison_heldout.csv and its plot: median, min and max over seeds of the held-out R
// at every checkpoint, per learner (every run of a comparison has the same checkpoints).
void WriteHeldoutComparison(const std::string& out_dir, const Scene& scene,
                            const std::vector<std::vector<const RunResult*>>& by_learner) {
  std::vector<std::string> header = {"tasks"};
  for (const LearnerSpec& spec : scene.compare_learners) {
    for (const char* s : {"_r_median", "_r_min", "_r_max"}) header.push_back(spec.label + s);
  }
  CsvWriter csv(out_dir + "/comparison_heldout.csv", header);
  std::vector<double> row(header.size());
  for (const Checkpoint& cp : by_learner.front().front()->checkpoints) {
    row[0] = cp.tasks;
    for (std::size_t l = 0; l < by_learner.size(); ++l) {
      MedianAndRange(ReductionsAt(by_learner[l], cp.tasks), &row[1 + 3 * l]);
    }
    csv.Row(row.data());
  }
  csv.Close();
  std::ostringstream gp;
  gp << "set title " << GnuplotQuote(scene.name + ": held-out R, median and range over " +
                                     std::to_string(by_learner.front().size()) + " seeds")
     << "\nset xlabel 'tasks learned'\nset ylabel 'R'\nset logscale y\nset grid\nset key outside right top\n"
     << "set style fill transparent solid 0.15 noborder\nplot "
     << BandPlot("comparison_heldout.csv", scene.compare_learners, "linespoints");
  Plot(out_dir, "comparison_heldout", gp.str());
}

// One run of a comparison: a learner of scene.compare on one seed.
struct CompareJob {
  std::size_t learner;  // index into scene.compare_learners
  std::uint64_t seed;
  RunResult result;
  double seconds = 0;
  std::string error;
};

// The scene of one comparison run: the scene with the job's learner and seed.
Scene JobScene(const Scene& scene, const CompareJob& job) {
  Scene s = scene;
  s.learner = scene.compare_learners[job.learner];
  s.seed = job.seed;
  return s;
}

// Every learner of the comparison is checked before any work or any file.
void CheckComparison(const Scene& scene, const Plant& plant) {
  if (scene.compare_learners.empty()) {
    throw std::invalid_argument("scene '" + scene.file + "': field 'compare.learners' is required by taskff compare");
  }
  for (std::size_t i = 0; i < scene.compare_learners.size(); ++i) {
    CheckSceneLearner(scene, scene.compare_learners[i], "compare.learners[" + std::to_string(i) + "]", plant);
  }
}

// The learners' offline work, once and on every core, before the runs share the cache.
void PrecomputeOfflineOn(const Scene& scene, const Plant& plant, int jobs, const std::string& cache_dir) {
  RunOptions o;
  o.cache_dir = cache_dir;
  o.threads = Threads(jobs);
  for (const LearnerSpec& spec : scene.compare_learners) {
    if (!TraitsOfLearner(spec.name).offline_work) continue;
    Scene s = scene;
    s.learner = spec;
    MakeSceneLearner(s, spec, MakeLearnerContext(s, spec, plant, o));
  }
}

// Every learner × seed, `jobs` runs at a time, each a RunScene into cells/<label>_seed=<s>.
std::vector<CompareJob> RunCompareJobs(const Scene& scene, const std::vector<std::uint64_t>& seeds,
                                       const std::string& out_dir, int jobs, const std::string& cache_dir) {
  std::vector<CompareJob> all;
  for (std::size_t l = 0; l < scene.compare_learners.size(); ++l) {
    for (std::uint64_t seed : seeds) all.push_back(CompareJob{l, seed, {}, 0, ""});
  }
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex print;
  auto worker = [&] {
    for (std::size_t i = next++; i < all.size(); i = next++) {
      CompareJob& job = all[i];
      const std::string& label = scene.compare_learners[job.learner].label;
      RunOptions o;
      o.out_dir = out_dir + "/cells/" + CompareRunName(label, job.seed);
      o.cache_dir = cache_dir;
      o.threads = 1;
      o.progress = false;
      o.plots = false;
      const Clock::time_point t0 = Clock::now();
      try {
        job.result = RunScene(JobScene(scene, job), o);
      } catch (const std::exception& e) {
        job.error = e.what();
      }
      job.seconds = Seconds(t0, Clock::now());
      std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr, "taskff compare %s: %d/%zu runs done (%s, seed %llu%s)\n", scene.name.c_str(), ++done,
                   all.size(), label.c_str(), static_cast<unsigned long long>(job.seed),
                   job.error.empty() ? "" : (": " + job.error).c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, jobs); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  for (const CompareJob& job : all) {
    if (!job.error.empty()) {
      throw std::runtime_error("compare run " + scene.compare_learners[job.learner].label + " failed: " + job.error);
    }
  }
  return all;
}

// The runs of each learner, in seed order.
std::vector<std::vector<const RunResult*>> ByLearner(const Scene& scene, const std::vector<CompareJob>& all) {
  std::vector<std::vector<const RunResult*>> by_learner(scene.compare_learners.size());
  for (const CompareJob& job : all) by_learner[job.learner].push_back(&job.result);
  return by_learner;
}

double FirstReaching(const RunResult& r, double target) {
  for (const Checkpoint& cp : r.checkpoints) {
    if (cp.reduction >= target) return static_cast<double>(cp.tasks);
  }
  return static_cast<double>(INFINITY);
}

std::string TableCell(double x) {
  if (std::isinf(x)) return "not reached";
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

// One learner's row of the comparison table: seeds, R median, min, max, median tasks to
// R = 10 and 20, median seconds per run.
std::vector<double> ComparisonRow(const std::vector<CompareJob>& all, std::size_t l) {
  std::vector<double> r, t10, t20, secs;
  for (const CompareJob& job : all) {
    if (job.learner != l) continue;
    r.push_back(job.result.checkpoints.back().reduction);
    t10.push_back(FirstReaching(job.result, 10));
    t20.push_back(FirstReaching(job.result, 20));
    secs.push_back(job.seconds);
  }
  return {static_cast<double>(r.size()), Median(r), *std::min_element(r.begin(), r.end()),
          *std::max_element(r.begin(), r.end()), Median(t10), Median(t20), Median(secs)};
}

// comparison.csv (deterministic: the same for any --jobs), comparison.md (with the
// wall-clock seconds) and the table as JSON.
Json WriteComparisonTable(const std::string& out_dir, const Scene& scene, const std::vector<CompareJob>& all) {
  const std::vector<std::vector<const RunResult*>> by_learner = ByLearner(scene, all);
  std::ofstream md(out_dir + "/comparison.md");
  md << "| learner |";
  for (int at : scene.compare_table_at) md << " R at " << at << " (median, min–max) |";
  md << " R median | R min | R max | tasks to R=10 (median) | tasks to R=20 (median) | time per run (s) |\n|---|";
  for (std::size_t i = 0; i < scene.compare_table_at.size() + 6; ++i) md << "---|";
  md << "\n";
  CsvWriter csv(out_dir + "/comparison.csv",
                {"learner_index", "seeds", "r_median", "r_min", "r_max", "tasks_to_r10", "tasks_to_r20"});
  Json table = Json::array();
  for (std::size_t l = 0; l < scene.compare_learners.size(); ++l) {
    const LearnerSpec& spec = scene.compare_learners[l];
    std::vector<double> row = ComparisonRow(all, l);
    row.insert(row.begin(), static_cast<double>(l));
    csv.Row(row.data());  // the first seven columns
    md << "| " << spec.label << " | ";
    for (int at : scene.compare_table_at) {
      double range[3];
      MedianAndRange(ReductionsAt(by_learner[l], at), range);
      md << TableCell(range[0]) << " (" << TableCell(range[1]) << "–" << TableCell(range[2]) << ") | ";
    }
    for (int c = 2; c <= 7; ++c) md << TableCell(row[c]) << (c < 7 ? " | " : " |\n");
    table.push_back({{"label", spec.label}, {"name", spec.name}, {"reduction_median", JsonNumber(row[2])},
                     {"reduction_min", JsonNumber(row[3])}, {"reduction_max", JsonNumber(row[4])},
                     {"tasks_to_r10", JsonNumber(row[5])}, {"tasks_to_r20", JsonNumber(row[6])},
                     {"seconds", row[7]}});
  }
  csv.Close();
  return table;
}

// comparison_curves.csv and its plot: median and range over seeds of ‖Y(k)‖, smoothed
// over 10 tasks.
void WriteComparisonCurves(const std::string& out_dir, const Scene& scene, const std::vector<CompareJob>& all,
                           std::size_t seeds) {
  std::vector<std::string> header = {"k"};
  for (const LearnerSpec& spec : scene.compare_learners) {
    for (const char* s : {"_median", "_min", "_max"}) header.push_back(spec.label + s);
  }
  CsvWriter curves(out_dir + "/comparison_curves.csv", header);
  std::vector<double> row(header.size());
  for (int k = 0; k < scene.task_count; ++k) {
    row[0] = k + 1;
    const int lo = std::max(0, k - 9);
    for (std::size_t l = 0; l < scene.compare_learners.size(); ++l) {
      std::vector<double> v;
      for (const CompareJob& job : all) {
        if (job.learner != l) continue;
        const std::vector<double>& y = job.result.online_norm_y;
        v.push_back(std::accumulate(y.begin() + lo, y.begin() + k + 1, 0.0) / (k - lo + 1));
      }
      MedianAndRange(std::move(v), &row[1 + 3 * l]);
    }
    curves.Row(row.data());
  }
  curves.Close();
  std::ostringstream gp;
  gp << "set title " << GnuplotQuote(scene.name + ": online ‖Y‖ (10-task mean), median and range over " +
                                     std::to_string(seeds) + " seeds")
     << "\nset xlabel 'task k'\nset ylabel '‖Y‖'\nset logscale y\nset grid\nset key outside right top\n"
     << "set style fill transparent solid 0.2 noborder\nplot "
     << BandPlot("comparison_curves.csv", scene.compare_learners, "lines");
  Plot(out_dir, "comparison_curves", gp.str());
}

}  // namespace

Json RunComparison(const Scene& scene, const std::string& out_dir, int jobs, const std::string& cache_dir) {
  const std::unique_ptr<Plant> plant = MakePlant(scene.plant, 0);
  CheckComparison(scene, *plant);
  EnsureWritableDir(out_dir);
  PrecomputeOfflineOn(scene, *plant, jobs, cache_dir);
  const std::vector<std::uint64_t> seeds = scene.compare_seeds.empty() ? std::vector<std::uint64_t>{1, 2, 3, 4, 5}
                                                                      : scene.compare_seeds;
  const std::vector<CompareJob> all = RunCompareJobs(scene, seeds, out_dir, jobs, cache_dir);
  WriteHeldoutComparison(out_dir, scene, ByLearner(scene, all));
  Json table = WriteComparisonTable(out_dir, scene, all);
  WriteComparisonCurves(out_dir, scene, all, seeds.size());
  return table;
}

std::string CompareRunName(const std::string& label, std::uint64_t seed) {
  return SafeName(label) + "_seed=" + std::to_string(seed);
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void MedianAndRange(std::vector<double> v, double* out) {
  out[1] = v.empty() ? NAN : *std::min_element(v.begin(), v.end());
  out[2] = v.empty() ? NAN : *std::max_element(v.begin(), v.end());
  out[0] = Median(std::move(v));
}

Json OpenCheckpoint(const std::string& dir) {
  const std::string path = dir + "/checkpoint.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot resume: no checkpoint in '" + dir + "'");
  std::stringstream text;
  text << in.rdbuf();
  return OpenSealedJson(text.str(), kCheckpointFormat, kCheckpointVersion, "checkpoint '" + path + "'");
}

void PrecomputeOffline(const Scene& scene, int jobs, const std::string& cache_dir) {
  const std::unique_ptr<Plant> plant = MakePlant(scene.plant, 0);
  CheckComparison(scene, *plant);
  PrecomputeOfflineOn(scene, *plant, jobs, cache_dir);
}

namespace {

RunResult ReadRunFolder(const std::string& dir) {
  auto read = [&](const std::string& name) { return Json::parse(ReadTextFile(dir + "/" + name)); };  // throws Json::exception
  RunResult r;
  r.summary = read("summary.json");
  r.timing = read("timing.json");
  for (const Json& c : r.summary.at("heldout").at("checkpoints")) {
    const std::vector<double> v = NormsFromJson(Json::array({c.at("mean_norm_y0"), c.at("mean_norm_y"), c.at("reduction")}));
    r.checkpoints.push_back(Checkpoint{c.at("tasks").get<int>(), v[0], v[1], v[2], c.at("diverged").get<int>()});
  }
  std::ifstream curve(dir + "/curve.csv");  // k, p…, norm_y, norm_u, outcome
  std::string line;
  std::getline(curve, line);
  const std::string::difference_type col = std::count(line.begin(), line.begin() + line.find("norm_y,"), ',');
  while (std::getline(curve, line)) {
    std::size_t at = 0;
    for (std::string::difference_type c = 0; c < col; ++c) at = line.find(',', at) + 1;
    r.online_norm_y.push_back(std::strtod(line.c_str() + at, nullptr));  // "inf" for a diverged task
  }
  if (r.online_norm_y.size() != static_cast<std::size_t>(r.summary.at("online").at("tasks").get<int>())) {
    throw std::runtime_error("run folder '" + dir + "': curve.csv does not hold every task");
  }
  return r;
}

}  // namespace

RunResult LoadRunResult(const std::string& dir) {
  try {
    return ReadRunFolder(dir);
  } catch (const Json::exception& e) {  // a file of the wrong shape: bad input, named
    throw std::invalid_argument("run folder '" + dir + "': summary.json or timing.json is damaged (" + e.what() + ")");
  }
}

Json WriteComparisonOfRuns(const Scene& scene, const std::string& out_dir,
                           const std::vector<std::vector<std::string>>& dirs) {
  std::vector<CompareJob> all;
  for (std::size_t l = 0; l < dirs.size(); ++l) {
    for (std::size_t s = 0; s < dirs[l].size(); ++s) {
      CompareJob job{l, s, LoadRunResult(dirs[l][s]), 0, ""};
      job.seconds = job.result.timing.value("total_s", 0.0);
      all.push_back(std::move(job));
    }
  }
  WriteHeldoutComparison(out_dir, scene, ByLearner(scene, all));
  Json table = WriteComparisonTable(out_dir, scene, all);
  WriteComparisonCurves(out_dir, scene, all, dirs.front().size());
  return table;
}

}  // namespace taskff
