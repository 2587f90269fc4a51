#include "src/experiments/run.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "src/experiments/checkpoint.h"
#include "src/experiments/heldout_pool.h"
#include "src/experiments/learning_probes.h"
#include "src/experiments/run_files.h"
#include "src/experiments/run_plots.h"
#include "src/experiments/stop.h"
#include "src/io/files.h"
#include "src/io/text.h"
#include "src/numerics/random.h"

namespace taskff {

namespace {

// One run of a scene. Its public steps are the data path:
//   SceneRun run(scene, options);          open the folder, or resume from its checkpoint
//   while (!run.finished()) {
//     run.LearnTask();                     propose → run → observe → record → explore
//     run.BetweenTasks();                  snapshots due, checkpoint, progress line
//   }
//   run.Finish();                          held-out results, result files, plots
class SceneRun {
 public:
  SceneRun(const Scene& scene, const RunOptions& options, OutputFolder* folder);
  ~SceneRun() { CloseLogs(); }
  SceneRun(const SceneRun&) = delete;
  SceneRun& operator=(const SceneRun&) = delete;

  bool finished() const { return progress_.tasks_done >= scene_.task_count; }
  int tasks_done() const { return progress_.tasks_done; }
  void LearnTask();
  // Between tasks: the only point at which the run's state is whole (every file and the
  // learner agree on tasks_done). Scene events act here, before the next task.
  void BetweenTasks();
  RunResult Finish();
  void WriteCheckpoint() {
    WriteFileDurably(dir_ + "/checkpoint.json",
                     SealJson(kCheckpointFormat, kCheckpointVersion, Snapshot().ToJson()));
  }

 private:
  void Open();
  CheckpointState OpenResumable() const;
  void Resume(const CheckpointState& cp);
  void OpenLogs();
  void CloseLogs();
  void SubmitSnapshotsDue();
  void SwitchPlant(const SceneEvent& event);
  void ApplyEventsDue();
  std::size_t events_applied() const { return heldout_plants_.size() - 1; }
  CheckpointState Snapshot();
  void Record(const Eigen::VectorXd& p, double norm_y, Outcome outcome, const double seconds[5]);
  void Explore(const TaskRecord& task, double seconds[5]);
  // What the learner has spent now. An oracle's offline runs are made while it is
  // evaluated, on the held-out workers (they are in the total, TotalRuns): at a checkpoint
  // it has spent those of its construction only, whatever the workers have done by then.
  LearningRuns Spent() const { return Runs(oracle_ ? offline_at_start_ : learner_->OfflineRuns()); }
  // The learner's runs with `offline` runs of its offline model: of the plant, or of a
  // model apart from it (compute, SPEC §10).
  LearningRuns Runs(long offline) const {
    LearningRuns r{progress_.tasks_done, progress_.probe_runs, 0, 0};
    (model_is_plant_ ? r.offline : r.model) = offline;
    return r;
  }
  PlantRuns TotalRuns() const;
  void PrintProgress(double norm_y) const;
  std::vector<Checkpoint> HeldoutResults() const;
  void WriteHeldoutFiles(const std::vector<Checkpoint>& checkpoints) const;
  void WriteTestMotion();
  Json Timing(double heldout_tail_s, const PlantRuns& runs) const;

  const Scene& scene_;
  const RunOptions& options_;
  OutputFolder* const folder_;
  const std::string dir_;
  const Clock::time_point start_ = Clock::now();
  const int threads_;
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<Learner> learner_;
  OfflineCache cache_;  // the learner's (it logs the entries the run used)
  double offline_s_ = 0;
  long offline_at_start_ = 0;   // the learner's offline runs when it was built
  bool model_is_plant_ = true;  // its offline runs are of the plant (else of a model apart)
  std::shared_ptr<RunCounter> model_counter_;  // the offline model's runs and their time
  bool oracle_ = false;                        // an oracle (learner.h: LearnerTraits::oracle)
  std::vector<Eigen::VectorXd> tasks_;
  const std::vector<int> at_;  // held-out checkpoints
  std::unique_ptr<HeldoutPool> pool_;
  LearningProgress progress_;
  // The plant of each epoch, noise-free, for the held-out set: the scene's, then each
  // event's as it is applied; and the U = 0 slot of each.
  std::vector<std::shared_ptr<const Plant>> heldout_plants_;
  std::vector<int> zero_slots_;
  std::vector<int> slots_;               // one per entry of at_ reached
  std::vector<LearningRuns> slot_runs_;  // what the learner had spent at each
  LearningProbes probes_;
  std::FILE* curve_ = nullptr;
  std::FILE* timing_ = nullptr;
  Eigen::VectorXd u_;
  std::vector<std::string> motion_columns_;  // the test motion's channels (none: no test motion)
  const bool tty_ = isatty(fileno(stderr)) != 0;
};

SceneRun::SceneRun(const Scene& scene, const RunOptions& options, OutputFolder* folder)
    : scene_(scene),
      options_(options),
      folder_(folder),
      dir_(options.out_dir),
      threads_(WorkerThreads(options.threads)),
      at_(scene.HeldoutCheckpoints()),
      probes_(threads_) {
  plant_ = MakePlant(scene.plant, DeriveSeed(scene.seed, "noise"));
  CheckSceneLearner(scene, scene.learner, "learner", *plant_);
  std::optional<CheckpointState> resumed;
  if (options.resume) resumed = OpenResumable();  // before any offline work
  const LearnerContext context =
      MakeLearnerContext(scene, scene.learner, *plant_, options.cache_dir, options.threads);
  cache_ = context.cache;
  model_is_plant_ = context.model == nullptr || context.model_is_plant;
  model_counter_ = context.model_runs;
  if (resumed) cache_.Expect(resumed->cache_entries);  // the learner reads them again
  const Clock::time_point offline_start = Clock::now();
  learner_ = MakeSceneLearner(scene, scene.learner, context);
  offline_s_ = Seconds(offline_start, Clock::now());
  offline_at_start_ = learner_->OfflineRuns();
  oracle_ = TraitsOfLearner(scene.learner.name).oracle;
  tasks_ = SceneTasks(scene, plant_->task_box());
  pool_ = std::make_unique<HeldoutPool>(HeldoutTasks(scene, plant_->task_box()),
                                        std::max(0, threads_ - 1));
  heldout_plants_.push_back(HeldoutPool::Prototype(*plant_));
  u_.resize(plant_->nu());
  if (resumed)
    Resume(*resumed);
  else
    Open();
  OpenLogs();
  SubmitSnapshotsDue();  // the learner before any task (at = 0)
  ApplyEventsDue();      // an event at task 1
}

void SceneRun::Open() {
  const int removed = folder_->Clear();  // an earlier run's files, and only those
  if (removed > 0 && options_.progress) {
    std::fprintf(stderr,
                 "taskff run: '%s' held an earlier run's results: removed its %d files first\n",
                 dir_.c_str(), removed);
  }
  folder_->Own(RunFileNames());
  WriteFileDurably(dir_ + "/curve.csv", "k" + PColumns(plant_->np()) + ",norm_y,norm_u,outcome\n");
  WriteFileDurably(dir_ + "/timing.csv", "k,propose_us,plant_ms,observe_us,explore_us,probes_ms\n");
  zero_slots_.push_back(pool_->Submit(nullptr, heldout_plants_[0]));
  probes_.SetLog(dir_ + "/probes.csv", plant_->np());
}

// The checkpoint of the run to resume, checked against the scene and the files it was made
// with (a model file changed since is refused, naming it).
CheckpointState SceneRun::OpenResumable() const {
  CheckpointState cp = CheckpointState::FromJson(OpenCheckpoint(dir_));
  if (!SameRun(cp.scene, scene_.json)) {
    throw std::invalid_argument(
        "cannot resume: the checkpoint in '" + dir_ +
        "' is of another scene or seed (run it with that scene, or use another --out)");
  }
  cp.CheckFits(scene_.task_count, dir_);
  cp.CheckInputs(scene_.InputFiles(), dir_);
  return cp;
}

void SceneRun::Resume(const CheckpointState& cp) {
  folder_->Own(RunFileNames());  // no longer sealed: its files change from here on
  progress_ = cp.progress;
  learner_->LoadState(cp.learner);
  // The model's runs as they were at the checkpoint (its construction's are among them).
  if (model_counter_ && cp.progress.model_runs >= 0)
    model_counter_->Add(cp.progress.model_runs - model_counter_->value());
  zero_slots_.push_back(pool_->AddCompleted(cp.zero));
  if (cp.event_zero.size() > scene_.events.size())
    throw std::invalid_argument("cannot resume: the checkpoint has more events than the scene");
  for (std::size_t e = 0; e < cp.event_zero.size(); ++e) {  // the plant as it was at the checkpoint
    SwitchPlant(scene_.events[e]);
    zero_slots_.push_back(pool_->AddCompleted(cp.event_zero[e]));
  }
  plant_->set_noise_state(cp.noise);
  for (const HeldoutSnapshot& snapshot : cp.snapshots) {
    slots_.push_back(pool_->AddCompleted(snapshot.heldout));
    slot_runs_.push_back(snapshot.runs);
  }
  folder_->RemoveTemporaries();  // of a write the kill interrupted
  // The rows after the checkpoint are recomputed; those before must be this run's.
  const std::string curve = KeepRows(dir_ + "/curve.csv", progress_.tasks_done);
  CheckCurveRows(
      dir_, curve, plant_->np(),
      std::vector<Eigen::VectorXd>(tasks_.begin(), tasks_.begin() + progress_.tasks_done),
      progress_.online_norm_y);
  WriteFileDurably(dir_ + "/curve.csv", curve);
  WriteFileDurably(dir_ + "/timing.csv", KeepRows(dir_ + "/timing.csv", progress_.tasks_done));
  const std::string probes = dir_ + "/probes.csv";  // a file only once a probe was made
  if (progress_.probe_runs > 0)
    WriteFileDurably(probes, KeepRows(probes, static_cast<int>(progress_.probe_runs)));
  else
    std::filesystem::remove(probes);
  probes_.set_runs(progress_.probe_runs);
  probes_.SetLog(probes, plant_->np());
}

void SceneRun::OpenLogs() {
  curve_ = std::fopen((dir_ + "/curve.csv").c_str(), "a");
  timing_ = std::fopen((dir_ + "/timing.csv").c_str(), "a");
  if (curve_ == nullptr || timing_ == nullptr)
    throw std::runtime_error("cannot write '" + dir_ + "/curve.csv'");
}

void SceneRun::CloseLogs() {
  if (curve_ != nullptr) std::fclose(curve_);
  if (timing_ != nullptr) std::fclose(timing_);
  curve_ = timing_ = nullptr;
  probes_.CloseLog();
}

// Frozen copies of the learner for the held-out checkpoints reached, measured on the
// plant of the task just run; the last refined (heldout.refine).
void SceneRun::SubmitSnapshotsDue() {
  while (slots_.size() < at_.size() && at_[slots_.size()] <= progress_.tasks_done) {
    const int refine = slots_.size() + 1 == at_.size() ? scene_.heldout_refine : 1;
    slot_runs_.push_back(Spent());
    slots_.push_back(pool_->Submit(std::shared_ptr<const Learner>(learner_->Clone()),
                                   heldout_plants_.back(), refine));
  }
}

// The plant changes under the learner, which is not told; the noise stream goes on.
void SceneRun::SwitchPlant(const SceneEvent& event) {
  std::unique_ptr<Plant> next = MakePlant(event.plant, DeriveSeed(scene_.seed, "noise"));
  next->set_noise_state(plant_->noise_state());
  plant_ = std::move(next);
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
  cp.progress.model_runs = model_counter_ ? model_counter_->value() : -1;
  cp.learner = learner_->SaveState();
  cp.noise = plant_->noise_state();
  cp.zero = pool_->results(zero_slots_[0]);
  for (std::size_t e = 1; e < zero_slots_.size(); ++e)
    cp.event_zero.push_back(pool_->results(zero_slots_[e]));
  for (std::size_t c = 0; c < slots_.size(); ++c)
    cp.snapshots.push_back({at_[c], slot_runs_[c], pool_->results(slots_[c])});
  cp.input_files = scene_.InputFiles();
  cp.cache_entries = cache_.Used();
  cp.cache_dir = cache_.enabled() ? ResolvedPath(cache_.dir()) : "";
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
  double seconds[5] = {Seconds(t0, t1), Seconds(t1, t2), Seconds(t2, t3), 0, 0};
  Explore(TaskRecord{p, u_, r}, seconds);
  Record(p, r.ok() ? r.y.norm() : INFINITY, outcome, seconds);
}

// The learner's probes after task k (= tasks_done + 1); seconds[3], [4]: the learner's
// own time in Explore and the probes' plant time.
void SceneRun::Explore(const TaskRecord& task, double seconds[5]) {
  const long before = probes_.runs();
  const Clock::time_point t0 = Clock::now();
  probes_.Begin(plant_.get(), progress_.tasks_done + 1);
  try {
    learner_->Explore(task, &probes_);
  } catch (...) {
    probes_.End();
    throw;
  }
  probes_.End();
  seconds[4] = probes_.plant_seconds();
  seconds[3] = Seconds(t0, Clock::now()) - seconds[4];
  progress_.probe_runs += probes_.runs() - before;
}

// seconds: propose, plant, observe, explore (less its probes), probes.
void SceneRun::Record(const Eigen::VectorXd& p, double norm_y, Outcome outcome,
                      const double seconds[5]) {
  const int k = ++progress_.tasks_done;
  progress_.physics_s += seconds[1] + seconds[4];
  progress_.learner_s += seconds[0] + seconds[2] + seconds[3];
  ++progress_.outcomes[ToString(outcome)];
  progress_.online_norm_y.push_back(norm_y);
  std::fprintf(curve_, "%d", k);
  for (Eigen::Index i = 0; i < p.size(); ++i)
    std::fprintf(curve_, ",%s", FormatDouble(p[i]).c_str());
  std::fprintf(curve_, ",%s,%s,%s\n", FormatDouble(norm_y).c_str(), FormatDouble(u_.norm()).c_str(),
               ToString(outcome));
  std::fflush(curve_);  // a killed run leaves a readable curve up to its last task
  std::fprintf(timing_, "%d,%.3f,%.4f,%.3f,%.3f,%.4f\n", k, seconds[0] * 1e6, seconds[1] * 1e3,
               seconds[2] * 1e6, seconds[3] * 1e6, seconds[4] * 1e3);
  std::fflush(timing_);
}

void SceneRun::BetweenTasks() {
  const int k = progress_.tasks_done;
  SubmitSnapshotsDue();
  if (scene_.checkpoint_every > 0 && k % scene_.checkpoint_every == 0 && k < scene_.task_count)
    WriteCheckpoint();
  ApplyEventsDue();
  const int every = std::max(1, scene_.task_count / (tty_ ? 200 : 10));
  if (options_.progress && (k % every == 0 || k == scene_.task_count))
    PrintProgress(progress_.online_norm_y.back());
}

void SceneRun::PrintProgress(double norm_y) const {
  const std::vector<double>& on = progress_.online_norm_y;
  const int k = progress_.tasks_done;
  const int window = std::min(k, 20);
  const double recent = std::accumulate(on.end() - window, on.end(), 0.0) / window;
  std::fprintf(stderr, "%staskff run %s: task %d/%d  ‖Y‖ %.4g  mean of last %d %.4g  %.1f s%s",
               tty_ ? "\r" : "", scene_.name.c_str(), k, scene_.task_count, norm_y, window, recent,
               Seconds(start_, Clock::now()), tty_ ? "" : "\n");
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
  result.plant_runs = TotalRuns();
  WriteHeldoutFiles(result.checkpoints);
  WriteTestMotion();
  // State and summary: deterministic (times go to timing.json).
  const Json state{{"scene", scene_.json},
                   {"scene_file", scene_.file},
                   {"seed", scene_.seed},
                   {"tasks", scene_.task_count},
                   {"learner", learner_->SaveState()}};
  WriteFileDurably(dir_ + "/learner_state.json",
                   SealJson(kLearnerStateFormat, kLearnerStateVersion, state));
  result.summary = RunSummary(scene_, result, progress_.outcomes);
  if (const Json report = learner_->Report(); !report.is_null())
    result.summary["learner_report"] = report;
  // What the plant ran with (every physical value: the model file's and the scene's
  // overrides), at the start and after each event.
  if (Json p = heldout_plants_.front()->parameters(); !p.is_null())
    result.summary["plant_parameters"] = p;
  for (std::size_t e = 0; e < scene_.events.size(); ++e) {
    result.summary["events"].push_back(EventRecovery(scene_, e, result));
    if (Json p = e + 1 < heldout_plants_.size() ? heldout_plants_[e + 1]->parameters() : Json();
        !p.is_null())
      result.summary["events"].back()["plant_parameters"] = p;
  }
  WriteFileDurably(dir_ + "/summary.json", result.summary.dump(2) + "\n");
  result.timing = Timing(heldout_tail_s, result.plant_runs);
  WriteFileDurably(dir_ + "/timing.json", result.timing.dump(2) + "\n");
  if (options_.plots && scene_.plots)
    DrawRunPlots(dir_, scene_, result, plant_->np(), motion_columns_,
                 plant_->motion_time().value_or(0.0));
  if (options_.extra_files) options_.extra_files(*folder_);
  folder_->Seal();  // finished: readers check every file against this
  return result;
}

std::vector<Checkpoint> SceneRun::HeldoutResults() const {
  std::vector<Checkpoint> checkpoints;
  for (std::size_t c = 0; c < slots_.size(); ++c) {
    Checkpoint cp;
    cp.tasks = at_[c];
    cp.mean_y0 =
        Mean(pool_->norms(zero_slots_[scene_.EpochAt(cp.tasks)]));  // the plant it was measured on
    cp.mean_y = Mean(pool_->norms(slots_[c]));
    cp.reduction = cp.mean_y0 / cp.mean_y;
    cp.diverged = pool_->diverged(slots_[c]);
    cp.runs = slot_runs_[c];
    checkpoints.push_back(cp);
  }
  const std::vector<std::vector<double>>& refined = pool_->results(slots_.back()).refined;
  Checkpoint& last = checkpoints.back();
  if (!refined.empty()) last.refinement.push_back(last.reduction);
  for (const std::vector<double>& norms : refined)
    last.refinement.push_back(last.mean_y0 / Mean(norms));
  return checkpoints;
}

// Every plant run: the learner's (its tasks, probes and offline model, whose runs made
// while it was evaluated count too: the ceiling's) and the evaluation's.
PlantRuns SceneRun::TotalRuns() const {
  // Everything the learner spent, an oracle's runs on the held-out workers included.
  PlantRuns runs{Runs(learner_->OfflineRuns()), 0};
  for (const int slot : zero_slots_) runs.heldout += pool_->runs(slot);
  for (const int slot : slots_) runs.heldout += pool_->runs(slot);
  return runs;
}

// heldout.csv and heldout_curve.csv, from the pool's results.
void SceneRun::WriteHeldoutFiles(const std::vector<Checkpoint>& checkpoints) const {
  std::vector<std::vector<double>> zero, snapshots;
  for (const int slot : zero_slots_) zero.push_back(pool_->norms(slot));
  for (const int slot : slots_) snapshots.push_back(pool_->norms(slot));
  taskff::WriteHeldoutFiles(dir_, pool_->tasks(), zero, at_, snapshots,
                            pool_->results(slots_.back()).refined, checkpoints);
}

// The papers' test motion, learned and zero feedforward (Figs. 6–8), noise-free: on the
// plant as it is now.
void SceneRun::WriteTestMotion() {
  const std::optional<Eigen::VectorXd> test = plant_->test_motion();
  if (!test) return;
  learner_->Predict(*test, u_);
  motion_columns_ = WriteTestMotionFiles(dir_, *heldout_plants_.back()->Clone(), *test, u_);
}

// The speed target's unit: one task at the bare-stepping cost (where the plant can
// measure it: the arm), else the measured cost of a run. The budget: the online runs one
// after another, the probes (run in batches) and the held-out runs spread over the threads.
Json SceneRun::Timing(double heldout_tail_s, const PlantRuns& runs) const {
  const double total_s = Seconds(start_, Clock::now());
  const double physics_s = progress_.physics_s;
  const double learning_runs = static_cast<double>(runs.learning.online + runs.learning.probe);
  const double bare_task = BareSteppingTask(*plant_).value_or(physics_s / learning_runs);
  const double heldout_tasks = static_cast<double>(runs.heldout);
  const double budget =
      bare_task * (runs.learning.online + static_cast<double>(runs.learning.probe) / threads_ +
                   heldout_tasks / threads_);
  return Json{{"total_s", total_s},
              {"offline_s", offline_s_},
              {"model_runs_s", model_counter_ ? model_counter_->seconds() : 0.0},
              {"physics_s", physics_s},
              {"learner_s", progress_.learner_s},
              {"heldout_tail_s", heldout_tail_s},
              {"run_cost_ms", physics_s / learning_runs * 1e3},
              {"bare_stepping_task_ms", bare_task * 1e3},
              {"heldout_tasks", heldout_tasks},
              {"threads", threads_},
              {"physics_budget_s", budget},
              {"ratio_to_physics", (total_s - offline_s_) / budget},
              {"resumed", options_.resume}};
}

}  // namespace

RunResult RunScene(const Scene& scene, const RunOptions& options) {
  std::optional<OutputFolder> claim;  // one writer per folder, and only a run's folder
  OutputFolder* folder = options.folder;
  if (folder == nullptr) folder = &claim.emplace(options.out_dir, OutputKind::kRun);
  SceneRun run(scene, options, folder);
  while (!run.finished()) {
    run.LearnTask();
    run.BetweenTasks();
    if (StopRequested() != 0 || (options.interrupted && options.interrupted())) {
      run.WriteCheckpoint();  // the files and the checkpoint as after this task
      throw RunInterrupted("the run was stopped after task " + std::to_string(run.tasks_done()) +
                           " of " + std::to_string(scene.task_count) +
                           ", its checkpoint written in " + options.out_dir +
                           " (resume it from there)");
    }
  }
  return run.Finish();
}

}  // namespace taskff
