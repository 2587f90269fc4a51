#include "src/experiment.h"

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

#include "src/arm_plant.h"
#include "src/csv.h"
#include "src/mujoco_util.h"
#include "src/plot.h"
#include "src/random.h"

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
// background workers, each with its own plant; Wait() lets the caller help.
class HeldoutPool {
 public:
  HeldoutPool(const Plant& plant, std::vector<Eigen::VectorXd> tasks, int background)
      : prototype_(plant.Clone()), tasks_(std::move(tasks)) {
    prototype_->SetMeasurementNoise(0.0, 0);  // the held-out measure is noise-free
    for (int i = 0; i < background; ++i) workers_.emplace_back([this] { Work(false); });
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
    slots_.push_back(Slot{nullptr, std::move(norms), diverged});
    return static_cast<int>(slots_.size()) - 1;
  }

  // A null learner means U = 0.
  int Submit(std::shared_ptr<const Learner> learner) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int slot = static_cast<int>(slots_.size());
    slots_.push_back(Slot{std::move(learner), std::vector<double>(tasks_.size(), 0.0), 0});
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
    std::vector<double> norms;
    int diverged;
  };

  void Work(bool until_empty) {
    std::unique_ptr<Plant> plant = prototype_->Clone();
    Eigen::VectorXd u(plant->nu());
    while (true) {
      std::pair<int, int> job;
      std::shared_ptr<const Learner> learner;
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
      }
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

  std::unique_ptr<Plant> prototype_;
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
constexpr int kStateVersion = 2;

std::string PColumns(int np) {
  std::string s;
  for (int i = 0; i < np; ++i) s += ",p" + std::to_string(i + 1);
  return s;
}

void DrawRunPlots(const std::string& dir, const Scene& scene, const RunResult& result, int np, bool arm) {
  std::ostringstream fig5;
  fig5 << "set title \"" << scene.name << ": learning curve (online ‖Y‖ per task)\"\n"
       << "set xlabel 'task k'\nset ylabel '‖Y‖'\nset logscale y\nset grid\nset key top right\n"
       << "plot 'curve.csv' every ::1 using 1:" << (2 + np)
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
  if (spec.name == "fixed_interpolation" || spec.name == "sensitivity" || spec.name == "single_task" ||
      spec.name == "best_fit") {
    // best_fit is the network's floor on the plant itself, whatever the scene's model.
    const PlantSpec& model = spec.true_model || spec.name == "best_fit" ? scene.plant : scene.model_spec();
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
  if ((spec.name == "adaptive_affine" || spec.name == "single_task") && !options.contains("seed")) {
    options["seed"] = static_cast<int>(DeriveSeed(scene.seed, "self-excitation") & 0x7fffffff);
  }
  return MakeLearner(spec.name, options, context);
}

// The learner's options are part of the scene: checked before any work or any file,
// and reported with the scene's file and field.
void CheckSceneLearner(const Scene& scene, const LearnerSpec& spec, const std::string& field, const Plant& plant) {
  try {
    CheckLearnerOptions(spec.name, spec.options, LearnerContext::ForPlant(plant));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("scene '" + scene.file + "': field '" + field + "': " + e.what());
  }
}

RunResult RunScene(const Scene& scene, const RunOptions& options) {
  const Clock::time_point start = Clock::now();
  std::unique_ptr<Plant> plant = MakePlant(scene.plant, DeriveSeed(scene.seed, "noise"));
  CheckSceneLearner(scene, scene.learner, "learner", *plant);
  EnsureWritableDir(options.out_dir);
  const std::string& dir = options.out_dir;
  const int threads = Threads(options.threads);

  LearnerContext context = MakeLearnerContext(scene, scene.learner, *plant, options);
  const Clock::time_point offline_start = Clock::now();
  std::unique_ptr<Learner> learner = MakeSceneLearner(scene, scene.learner, context);
  const double offline_s = Seconds(offline_start, Clock::now());

  const std::vector<Eigen::VectorXd> tasks = SceneTasks(scene, plant->task_box());
  std::vector<int> at = scene.heldout_at;
  if (std::find(at.begin(), at.end(), scene.task_count) == at.end()) at.push_back(scene.task_count);
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end()), at.end());

  HeldoutPool pool(*plant, HeldoutTasks(scene, plant->task_box()), std::max(0, threads - 1));
  const int np = plant->np();
  RunResult result;
  std::map<std::string, int> outcomes;
  double physics_s = 0, learner_s = 0;
  int done = 0;                 // tasks learned
  int zero_slot = -1;
  std::vector<int> slots;       // one per entry of `at` reached
  const std::string checkpoint_path = dir + "/checkpoint.json";
  const std::string curve_header = "k" + PColumns(np) + ",norm_y,norm_u,outcome\n";
  const std::string timing_header = "k,propose_us,plant_ms,observe_us\n";

  if (options.resume) {
    std::ifstream in(checkpoint_path);
    if (!in) throw std::runtime_error("cannot resume: no checkpoint in '" + dir + "'");
    std::stringstream text;
    text << in.rdbuf();
    const Json cp = OpenSealedJson(text.str(), kCheckpointFormat, kCheckpointVersion, "checkpoint '" + checkpoint_path + "'");
    if (cp.at("scene") != scene.json) {
      throw std::invalid_argument("cannot resume: the checkpoint in '" + dir +
                                  "' is of another scene or seed (run it with that scene, or use another --out)");
    }
    done = cp.at("tasks_done").get<int>();
    learner->LoadState(cp.at("learner"));
    plant->set_noise_state(RngStateFromJson(cp.at("noise")));
    for (const Json& y : cp.at("online_norm_y")) result.online_norm_y.push_back(y.is_number() ? y.get<double>() : INFINITY);
    outcomes = cp.at("outcomes").get<std::map<std::string, int>>();
    physics_s = cp.at("physics_s").get<double>();
    learner_s = cp.at("learner_s").get<double>();
    auto norms = [](const Json& j) {
      std::vector<double> v;
      for (const Json& x : j) v.push_back(x.is_number() ? x.get<double>() : INFINITY);
      return v;
    };
    zero_slot = pool.AddCompleted(norms(cp.at("zero").at("norms")), cp.at("zero").at("diverged").get<int>());
    for (const Json& snap : cp.at("snapshots")) {
      slots.push_back(pool.AddCompleted(norms(snap.at("norms")), snap.at("diverged").get<int>()));
    }
    WriteFileDurably(dir + "/curve.csv", KeepRows(dir + "/curve.csv", done));
    WriteFileDurably(dir + "/timing.csv", KeepRows(dir + "/timing.csv", done));
  } else {
    WriteFileDurably(dir + "/curve.csv", curve_header);
    WriteFileDurably(dir + "/timing.csv", timing_header);
    zero_slot = pool.Submit(nullptr);
  }
  std::FILE* curve = std::fopen((dir + "/curve.csv").c_str(), "a");
  std::FILE* timing = std::fopen((dir + "/timing.csv").c_str(), "a");
  if (curve == nullptr || timing == nullptr) throw std::runtime_error("cannot write '" + dir + "/curve.csv'");

  // Everything needed to continue after task `done`: the learner, the noise stream, the
  // online figures and the held-out results so far. Pending held-out snapshots are
  // finished first, so the checkpoint holds results, not learner copies.
  auto write_checkpoint = [&] {
    pool.Wait();
    auto norms = [&](int slot) {
      Json a = Json::array();
      for (double x : pool.norms(slot)) a.push_back(JsonNumber(x));
      return a;
    };
    Json snapshots = Json::array();
    for (std::size_t c = 0; c < slots.size(); ++c) {
      snapshots.push_back({{"tasks", at[c]}, {"norms", norms(slots[c])}, {"diverged", pool.diverged(slots[c])}});
    }
    Json online = Json::array();
    for (double y : result.online_norm_y) online.push_back(JsonNumber(y));
    const Json payload{{"scene", scene.json},
                       {"scene_file", scene.file},
                       {"tasks_done", done},
                       {"learner", learner->SaveState()},
                       {"noise", RngStateToJson(plant->noise_state())},
                       {"online_norm_y", online},
                       {"outcomes", outcomes},
                       {"physics_s", physics_s},
                       {"learner_s", learner_s},
                       {"zero", {{"norms", norms(zero_slot)}, {"diverged", pool.diverged(zero_slot)}}},
                       {"snapshots", snapshots}};
    WriteFileDurably(checkpoint_path, SealJson(kCheckpointFormat, kCheckpointVersion, payload));
  };

  Eigen::VectorXd u(plant->nu());
  const bool tty = isatty(fileno(stderr)) != 0;
  const int every = std::max(1, scene.task_count / (tty ? 200 : 10));
  std::size_t next_at = slots.size();
  while (next_at < at.size() && at[next_at] <= done) {  // the learner before any task (at = 0)
    slots.push_back(pool.Submit(std::shared_ptr<const Learner>(learner->Clone())));
    ++next_at;
  }
  for (int k = done + 1; k <= scene.task_count; ++k) {
    const Eigen::VectorXd& p = tasks[k - 1];
    const Clock::time_point t0 = Clock::now();
    learner->Propose(p, u);
    const Clock::time_point t1 = Clock::now();
    const TaskResult r = plant->Run(p, u);
    const Clock::time_point t2 = Clock::now();
    const Outcome outcome = learner->Observe(p, u, r);
    const Clock::time_point t3 = Clock::now();
    physics_s += Seconds(t1, t2);
    learner_s += Seconds(t0, t1) + Seconds(t2, t3);
    ++outcomes[ToString(outcome)];
    const double norm_y = r.ok() ? r.y.norm() : INFINITY;
    result.online_norm_y.push_back(norm_y);
    std::fprintf(curve, "%d", k);
    for (int i = 0; i < np; ++i) std::fprintf(curve, ",%s", FormatDouble(p[i]).c_str());
    std::fprintf(curve, ",%s,%s,%s\n", FormatDouble(norm_y).c_str(), FormatDouble(u.norm()).c_str(), ToString(outcome));
    std::fflush(curve);  // a killed run leaves a readable curve up to its last task
    std::fprintf(timing, "%d,%.3f,%.4f,%.3f\n", k, Seconds(t0, t1) * 1e6, Seconds(t1, t2) * 1e3, Seconds(t2, t3) * 1e6);
    std::fflush(timing);
    done = k;
    while (next_at < at.size() && at[next_at] == k) {
      slots.push_back(pool.Submit(std::shared_ptr<const Learner>(learner->Clone())));
      ++next_at;
    }
    if (scene.checkpoint_every > 0 && k % scene.checkpoint_every == 0 && k < scene.task_count) write_checkpoint();
    if (options.progress && (k % every == 0 || k == scene.task_count)) {
      const int window = std::min(k, 20);
      const double recent =
          std::accumulate(result.online_norm_y.end() - window, result.online_norm_y.end(), 0.0) / window;
      std::fprintf(stderr, "%staskff run %s: task %d/%d  ‖Y‖ %.4g  mean of last %d %.4g  %.1f s%s",
                   tty ? "\r" : "", scene.name.c_str(), k, scene.task_count, norm_y, window, recent,
                   Seconds(start, Clock::now()), tty ? "" : "\n");
    }
  }
  if (options.progress && tty) std::fprintf(stderr, "\n");
  std::fclose(curve);
  std::fclose(timing);
  const Clock::time_point heldout_wait = Clock::now();
  pool.Wait();
  const double heldout_tail_s = Seconds(heldout_wait, Clock::now());
  write_checkpoint();  // at the end too: a resumed finished run rewrites the same results

  // Held-out results.
  const std::vector<double>& y0 = pool.norms(zero_slot);
  const double mean_y0 = Mean(y0);
  for (std::size_t c = 0; c < slots.size(); ++c) {
    Checkpoint cp;
    cp.tasks = at[c];
    cp.mean_y0 = mean_y0;
    cp.mean_y = Mean(pool.norms(slots[c]));
    cp.reduction = cp.mean_y0 / cp.mean_y;
    cp.diverged = pool.diverged(slots[c]);
    result.checkpoints.push_back(cp);
  }
  {
    std::vector<std::string> header = {"i"};
    for (int i = 0; i < np; ++i) header.push_back("p" + std::to_string(i + 1));
    header.push_back("norm_y0");
    for (int a : at) header.push_back("norm_y_k" + std::to_string(a));
    CsvWriter csv(dir + "/heldout.csv", header);
    std::vector<double> row(header.size());
    for (std::size_t i = 0; i < pool.tasks().size(); ++i) {
      row[0] = static_cast<double>(i + 1);
      for (int j = 0; j < np; ++j) row[1 + j] = pool.tasks()[i][j];
      row[1 + np] = y0[i];
      for (std::size_t c = 0; c < slots.size(); ++c) row[2 + np + c] = pool.norms(slots[c])[i];
      csv.Row(row.data());
    }
    csv.Close();
    CsvWriter hc(dir + "/heldout_curve.csv", {"tasks", "mean_norm_y0", "mean_norm_y", "reduction", "diverged"});
    for (const Checkpoint& cp : result.checkpoints) {
      const double r[] = {static_cast<double>(cp.tasks), cp.mean_y0, cp.mean_y, cp.reduction,
                          static_cast<double>(cp.diverged)};
      hc.Row(r);
    }
    hc.Close();
  }

  // The papers' test motion, learned and zero feedforward (Figs. 6–8).
  const auto* arm = dynamic_cast<const ArmPlant*>(plant.get());
  if (arm != nullptr) {
    std::unique_ptr<Plant> clean = plant->Clone();
    clean->SetMeasurementNoise(0.0, 0);
    const Eigen::VectorXd p = arm->TestMotion();
    Trajectory learned, zero;
    learner->Predict(p, u);
    clean->Run(p, u, &learned);
    clean->Run(p, Eigen::VectorXd::Zero(plant->nu()), &zero);
    WriteTrajectoryCsv(learned, dir + "/test_motion_learned.csv");
    WriteTrajectoryCsv(zero, dir + "/test_motion_zero.csv");
  }

  // State and summary: deterministic (times go to timing.json).
  const Json state{{"scene", scene.json}, {"scene_file", scene.file}, {"seed", scene.seed},
                   {"tasks", scene.task_count}, {"learner", learner->SaveState()}};
  WriteFileDurably(dir + "/learner_state.json", SealJson("taskff-learner-state", kStateVersion, state));

  Json checkpoints = Json::array();
  Json reduction_at = Json::object();
  for (const Checkpoint& cp : result.checkpoints) {
    checkpoints.push_back({{"tasks", cp.tasks}, {"mean_norm_y0", JsonNumber(cp.mean_y0)},
                           {"mean_norm_y", JsonNumber(cp.mean_y)}, {"reduction", JsonNumber(cp.reduction)},
                           {"diverged", cp.diverged}});
    reduction_at[std::to_string(cp.tasks)] = JsonNumber(cp.reduction);
  }
  const std::vector<double>& on = result.online_norm_y;
  const int tail = std::min<int>(50, static_cast<int>(on.size()));
  result.summary = Json{
      {"program", "taskff"},
      {"version", TASKFF_VERSION},
      {"mujoco", MujocoVersion()},
      {"scene_file", scene.file},
      {"name", scene.name},
      {"seed", scene.seed},
      {"learner", scene.learner.name},
      {"reduction", JsonNumber(result.checkpoints.back().reduction)},
      {"reduction_at", reduction_at},
      {"heldout", {{"count", scene.heldout_count}, {"seed", scene.heldout_seed}, {"checkpoints", checkpoints}}},
      {"online",
       {{"tasks", scene.task_count},
        {"mean_norm_y_first10", JsonNumber(Mean(std::vector<double>(on.begin(), on.begin() + std::min<int>(10, on.size()))))},
        {"mean_norm_y_last50", JsonNumber(Mean(std::vector<double>(on.end() - tail, on.end())))},
        {"outcomes", outcomes}}},
      {"scene", scene.json}};
  WriteFileDurably(dir + "/summary.json", result.summary.dump(2) + "\n");

  // The speed target's unit: one task at the bare-stepping cost (the arm), else the
  // measured cost of a task.
  const double total_s = Seconds(start, Clock::now());
  double bare_task = physics_s / scene.task_count;
  if (arm != nullptr) {
    std::vector<double> t;
    for (int i = 0; i < 5; ++i) t.push_back(arm->TimeBareStepping());
    std::sort(t.begin(), t.end());
    bare_task = t[2];
  }
  const double heldout_tasks = static_cast<double>(pool.tasks().size()) * (1 + slots.size());
  const double budget = bare_task * (scene.task_count + heldout_tasks / threads);
  result.timing = Json{{"total_s", total_s},
                       {"offline_s", offline_s},
                       {"physics_s", physics_s},
                       {"learner_s", learner_s},
                       {"heldout_tail_s", heldout_tail_s},
                       {"task_cost_ms", physics_s / scene.task_count * 1e3},
                       {"bare_stepping_task_ms", bare_task * 1e3},
                       {"heldout_tasks", heldout_tasks},
                       {"threads", threads},
                       {"physics_budget_s", budget},
                       {"ratio_to_physics", (total_s - offline_s) / budget},
                       {"resumed", options.resume}};
  WriteFileDurably(dir + "/timing.json", result.timing.dump(2) + "\n");
  if (options.plots && scene.plots) DrawRunPlots(dir, scene, result, np, arm != nullptr);
  return result;
}

SavedLearner LoadSavedLearner(const std::string& path, const std::string& cache_dir) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("state file '" + path + "' cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  const std::string what = "state file '" + path + "'";
  return SavedLearnerFromPayload(OpenSealedJson(text.str(), "taskff-learner-state", kStateVersion, what), what,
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
  saved.learner = MakeSceneLearner(saved.scene, saved.scene.learner,
                                   MakeLearnerContext(saved.scene, saved.scene.learner, *saved.plant, options));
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

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Writes the median, min and max of v into out[0..2] (a learner's three CSV columns).
void MedianAndRange(std::vector<double> v, double* out) {
  out[1] = *std::min_element(v.begin(), v.end());
  out[2] = *std::max_element(v.begin(), v.end());
  out[0] = Median(std::move(v));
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
       << with << " lw 2 lc " << LearnerColor(l) << " title '" << learners[l].label << "'";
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
  gp << "set title \"" << scene.name << ": held-out R, median and range over " << by_learner.front().size()
     << " seeds\"\nset xlabel 'tasks learned'\nset ylabel 'R'\nset logscale y\nset grid\nset key outside right top\n"
     << "set style fill transparent solid 0.15 noborder\nplot "
     << BandPlot("comparison_heldout.csv", scene.compare_learners, "linespoints");
  Plot(out_dir, "comparison_heldout", gp.str());
}

}  // namespace

Json RunComparison(const Scene& scene, const std::string& out_dir, int jobs, const std::string& cache_dir) {
  if (scene.compare_learners.empty()) {
    throw std::invalid_argument("scene '" + scene.file + "': field 'compare.learners' is required by taskff compare");
  }
  const std::unique_ptr<Plant> plant = MakePlant(scene.plant, 0);  // for the checks and the offline work
  for (std::size_t i = 0; i < scene.compare_learners.size(); ++i) {
    CheckSceneLearner(scene, scene.compare_learners[i], "compare.learners[" + std::to_string(i) + "]", *plant);
  }
  EnsureWritableDir(out_dir);
  const std::vector<std::uint64_t> seeds = scene.compare_seeds.empty() ? std::vector<std::uint64_t>{1, 2, 3, 4, 5}
                                                                      : scene.compare_seeds;
  // Offline work once, on every core, before the jobs share the cache.
  for (const LearnerSpec& spec : scene.compare_learners) {
    if (spec.name == "fixed_interpolation" || spec.name == "sensitivity" || spec.name == "best_fit") {
      Scene s = scene;
      s.learner = spec;
      RunOptions o;
      o.cache_dir = cache_dir;
      o.threads = Threads(jobs);
      MakeSceneLearner(s, spec, MakeLearnerContext(s, spec, *plant, o));
    }
  }
  struct Job {
    const LearnerSpec* spec;
    std::uint64_t seed;
    RunResult result;
    double seconds = 0;
    std::string error;
  };
  std::vector<Job> all;
  for (const LearnerSpec& spec : scene.compare_learners) {
    for (std::uint64_t seed : seeds) all.push_back(Job{&spec, seed, {}, 0, ""});
  }
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex print;
  auto worker = [&] {
    for (std::size_t i = next++; i < all.size(); i = next++) {
      Job& job = all[i];
      Scene s = scene;
      s.learner = *job.spec;
      s.seed = job.seed;
      RunOptions o;
      o.out_dir = out_dir + "/runs/" + job.spec->label + "/seed_" + std::to_string(job.seed);
      o.cache_dir = cache_dir;
      o.threads = 1;
      o.progress = false;
      o.plots = false;
      const Clock::time_point t0 = Clock::now();
      try {
        job.result = RunScene(s, o);
      } catch (const std::exception& e) {
        job.error = e.what();
      }
      job.seconds = Seconds(t0, Clock::now());
      std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr, "taskff compare %s: %d/%zu runs done (%s, seed %llu%s)\n", scene.name.c_str(), ++done,
                   all.size(), job.spec->label.c_str(), static_cast<unsigned long long>(job.seed),
                   job.error.empty() ? "" : (": " + job.error).c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, jobs); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  for (const Job& job : all) {
    if (!job.error.empty()) throw std::runtime_error("compare run " + job.spec->label + " failed: " + job.error);
  }

  // Table: median and range of R, tasks to reach R = 10 and 20, time.
  std::vector<std::vector<const RunResult*>> by_learner(scene.compare_learners.size());
  for (const Job& job : all) by_learner[static_cast<std::size_t>(job.spec - scene.compare_learners.data())].push_back(&job.result);
  WriteHeldoutComparison(out_dir, scene, by_learner);
  auto first_reaching = [](const RunResult& r, double target) {
    for (const Checkpoint& cp : r.checkpoints) {
      if (cp.reduction >= target) return static_cast<double>(cp.tasks);
    }
    return static_cast<double>(INFINITY);
  };
  Json table = Json::array();
  std::ofstream md(out_dir + "/comparison.md");
  md << "| learner |";
  for (int at : scene.compare_table_at) md << " R at " << at << " (median, min–max) |";
  md << " R median | R min | R max | tasks to R=10 (median) | tasks to R=20 (median) | time per run (s) |\n|---|";
  for (std::size_t i = 0; i < scene.compare_table_at.size() + 6; ++i) md << "---|";
  md << "\n";
  // comparison.csv is deterministic (the same for any --jobs); wall-clock seconds go to
  // comparison.md and the returned table only.
  CsvWriter csv(out_dir + "/comparison.csv",
                {"learner_index", "seeds", "r_median", "r_min", "r_max", "tasks_to_r10", "tasks_to_r20"});
  for (std::size_t l = 0; l < scene.compare_learners.size(); ++l) {
    std::vector<double> r, t10, t20, secs;
    for (const Job& job : all) {
      if (job.spec != &scene.compare_learners[l]) continue;
      r.push_back(job.result.checkpoints.back().reduction);
      t10.push_back(first_reaching(job.result, 10));
      t20.push_back(first_reaching(job.result, 20));
      secs.push_back(job.seconds);
    }
    const double row[] = {static_cast<double>(l), static_cast<double>(r.size()), Median(r),
                          *std::min_element(r.begin(), r.end()), *std::max_element(r.begin(), r.end()),
                          Median(t10), Median(t20), Median(secs)};
    csv.Row(row);  // the first seven columns
    auto cell = [](double x) {
      if (std::isinf(x)) return std::string("not reached");
      char b[32];
      std::snprintf(b, sizeof b, "%.4g", x);
      return std::string(b);
    };
    md << "| " << scene.compare_learners[l].label << " | ";
    for (int at : scene.compare_table_at) {
      const std::vector<double> r_at = ReductionsAt(by_learner[l], at);
      md << cell(Median(r_at)) << " (" << cell(*std::min_element(r_at.begin(), r_at.end())) << "–"
         << cell(*std::max_element(r_at.begin(), r_at.end())) << ") | ";
    }
    md << cell(row[2]) << " | " << cell(row[3]) << " | "
       << cell(row[4]) << " | " << cell(row[5]) << " | " << cell(row[6]) << " | " << cell(row[7]) << " |\n";
    table.push_back({{"label", scene.compare_learners[l].label}, {"name", scene.compare_learners[l].name},
                     {"reduction_median", JsonNumber(row[2])}, {"reduction_min", JsonNumber(row[3])},
                     {"reduction_max", JsonNumber(row[4])}, {"tasks_to_r10", JsonNumber(row[5])},
                     {"tasks_to_r20", JsonNumber(row[6])}, {"seconds", row[7]}});
  }
  csv.Close();
  md.close();

  // Learning curves: median and range over seeds of ‖Y(k)‖, smoothed over 10 tasks.
  {
    std::vector<std::string> header = {"k"};
    for (const LearnerSpec& spec : scene.compare_learners) {
      for (const char* s : {"_median", "_min", "_max"}) header.push_back(spec.label + s);
    }
    CsvWriter curves(out_dir + "/comparison_curves.csv", header);
    std::vector<double> row(header.size());
    for (int k = 0; k < scene.task_count; ++k) {
      row[0] = k + 1;
      for (std::size_t l = 0; l < scene.compare_learners.size(); ++l) {
        std::vector<double> v;
        for (const Job& job : all) {
          if (job.spec != &scene.compare_learners[l]) continue;
          const int lo = std::max(0, k - 9);
          double sum = 0;
          for (int j = lo; j <= k; ++j) sum += job.result.online_norm_y[j];
          v.push_back(sum / (k - lo + 1));
        }
        MedianAndRange(std::move(v), &row[1 + 3 * l]);
      }
      curves.Row(row.data());
    }
    curves.Close();
    std::ostringstream gp;
    gp << "set title \"" << scene.name << ": online ‖Y‖ (10-task mean), median and range over "
       << seeds.size() << " seeds\"\nset xlabel 'task k'\nset ylabel '‖Y‖'\nset logscale y\nset grid\nset key outside right top\n"
       << "set style fill transparent solid 0.2 noborder\nplot "
       << BandPlot("comparison_curves.csv", scene.compare_learners, "lines");
    Plot(out_dir, "comparison_curves", gp.str());
  }
  return table;
}

}  // namespace taskff
