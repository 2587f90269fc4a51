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
#include "src/experiments/run_logs.h"
#include "src/experiments/run_plots.h"
#include "src/io/files.h"
#include "src/io/stop.h"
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
  void CloseLogs();
  void SubmitSnapshotsDue();
  void SwitchPlant(const SceneEvent& event);
  void ApplyEventsDue();
  std::size_t events_applied() const { return heldout_plants_.size() - 1; }
  CheckpointState Snapshot();
  void Record(const Eigen::VectorXd& p, double norm_y, Outcome outcome, const TaskTimes& times);
  void Explore(const TaskRecord& task, TaskTimes* times);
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
  RunLogs logs_;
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
  logs_.Open(dir_);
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
  RunLogs::Create(dir_, plant_->np());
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
  // Everything that can refuse the resume first, before the folder is touched: a refused
  // resume leaves every byte of it, its marker and seal included.
  if (cp.event_zero.size() > scene_.events.size())
    throw std::invalid_argument("cannot resume: the checkpoint has more events than the scene");
  const std::vector<Eigen::VectorXd> done(tasks_.begin(), tasks_.begin() + cp.progress.tasks_done);
  RunLogs::Check(dir_, plant_->np(), done, cp.progress.online_norm_y);
  learner_->LoadState(cp.learner);
  folder_->Own(RunFileNames());  // no longer sealed: its files change from here on
  progress_ = cp.progress;
  // The model's runs as they were at the checkpoint (its construction's are among them).
  if (model_counter_ && cp.progress.model_runs >= 0)
    model_counter_->Add(cp.progress.model_runs - model_counter_->value());
  zero_slots_.push_back(pool_->AddCompleted(cp.zero));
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
  RunLogs::CutBack(dir_, plant_->np(), done, progress_.online_norm_y);
  const std::string probes = dir_ + "/probes.csv";  // a file only once a probe was made
  if (progress_.probe_runs > 0)
    WriteFileDurably(probes, KeepRows(probes, static_cast<int>(progress_.probe_runs)));
  else
    std::filesystem::remove(probes);
  probes_.set_runs(progress_.probe_runs);
  probes_.SetLog(probes, plant_->np());
}

void SceneRun::CloseLogs() {
  logs_.Close();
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
  TaskTimes times;
  const Clock::time_point t0 = Clock::now();
  learner_->Propose(p, u_);
  const Clock::time_point t1 = Clock::now();
  const TaskResult r = plant_->Run(p, u_);
  const Clock::time_point t2 = Clock::now();
  const Outcome outcome = learner_->Observe(p, u_, r);
  times.propose = Seconds(t0, t1);
  times.plant = Seconds(t1, t2);
  times.observe = Seconds(t2, Clock::now());
  Explore(TaskRecord{p, u_, r}, &times);
  Record(p, r.ok() ? r.y.norm() : INFINITY, outcome, times);
}

// The learner's probes after task k (= tasks_done + 1), and their times.
void SceneRun::Explore(const TaskRecord& task, TaskTimes* times) {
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
  times->probes = probes_.plant_seconds();
  times->explore = Seconds(t0, Clock::now()) - times->probes;
  progress_.probe_runs += probes_.runs() - before;
}

void SceneRun::Record(const Eigen::VectorXd& p, double norm_y, Outcome outcome,
                      const TaskTimes& times) {
  const int k = ++progress_.tasks_done;
  progress_.physics_s += times.physics();
  progress_.learner_s += times.learner();
  ++progress_.outcomes[ToString(outcome)];
  progress_.online_norm_y.push_back(norm_y);
  logs_.Append(k, p, norm_y, u_.norm(), ToString(outcome), times);
}

void SceneRun::BetweenTasks() {
  const int k = progress_.tasks_done;
  SubmitSnapshotsDue();
  if (scene_.checkpoint_every > 0 && k % scene_.checkpoint_every == 0 && k < scene_.task_count)
    WriteCheckpoint();
  ApplyEventsDue();
  const int every = std::max(1, scene_.task_count / (tty_ ? 200 : 10));
  if (options_.progress && (k % every == 0 || k == scene_.task_count))
    PrintProgress(scene_.name, scene_.task_count, progress_.online_norm_y,
                  Seconds(start_, Clock::now()), tty_);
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
  std::vector<Json> plant_parameters;  // of the plant at the start and after each event
  for (const std::shared_ptr<const Plant>& plant : heldout_plants_)
    plant_parameters.push_back(plant->parameters());
  result.summary =
      RunSummary(scene_, result, progress_.outcomes, learner_->Report(), plant_parameters);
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

Json SceneRun::Timing(double heldout_tail_s, const PlantRuns& runs) const {
  RunTimes t;
  t.total_s = Seconds(start_, Clock::now());
  t.offline_s = offline_s_;
  t.model_runs_s = model_counter_ ? model_counter_->seconds() : 0.0;
  t.physics_s = progress_.physics_s;
  t.learner_s = progress_.learner_s;
  t.heldout_tail_s = heldout_tail_s;
  t.threads = threads_;
  t.resumed = options_.resume;
  return TimingJson(t, runs, BareSteppingTask(*plant_));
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
