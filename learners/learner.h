// The one learner interface: "given p, propose U; given (p, U, Y), update".
//
// A learner never sees the plant's equations: only task parameters, the inputs it
// proposed, and the measured outputs. What it may know of the set-up comes in a
// LearnerContext: sizes, the task box, and — for the model-based learners — an
// offline model plant (possibly with wrong parameters).
//
// Per task k the experiment loop calls, in this order:
//   U = Propose(p)        the input to apply (with self-excitation where the learner uses it)
//   result = plant.Run(p, U)
//   outcome = Observe(p, U, result)
//   Explore(task, probes) extra runs the learner asks for (probes; none by default), with
//                         the task's record (p, U, result)
// Predict(p) is the learned feedforward without excitation and changes nothing: it is
// what the held-out evaluation applies with the learner frozen. Refine is the learner's
// per-task correction of a new task in the held-out refinement (SPEC §9), frozen too.
//
// What a learner spends (SPEC §9) is counted by the loop, by purpose: the task's own run
// (online), the learner's probes (Probes, counted as they run) and the runs of its
// offline model (the model counts its own runs, OfflineRuns()).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "src/io/cache.h"
#include "src/io/enum_names.h"
#include "src/io/json_util.h"
#include "src/plants/counting_plant.h"
#include "src/plants/plant.h"

namespace taskff {

enum class Outcome {
  kUpdated,         // the learner's state changed
  kInsideDeadzone,  // error inside the deadzone: state unchanged
  kStepRejected,    // the update was computed and refused (see the learner)
  kDivergedTask,    // the task failed; the learner took no update
  kNoUpdate,        // the learner does not learn online
  kChangeDetected,  // the learner detected a change of the plant, restarted its estimates and
                    // updated
};
inline constexpr EnumName<Outcome> kOutcomeNames[] = {
    {Outcome::kUpdated, "updated"},       {Outcome::kInsideDeadzone, "deadzone"},
    {Outcome::kStepRejected, "rejected"}, {Outcome::kDivergedTask, "diverged"},
    {Outcome::kNoUpdate, "none"},         {Outcome::kChangeDetected, "change"}};
const char* ToString(Outcome outcome);

/// The envelope of learner_state.json (SealJson): its format name and version.
inline constexpr char kLearnerStateFormat[] = "taskff-learner-state";
inline constexpr int kLearnerStateVersion = 2;

struct LearnerContext {
  int np = 0;
  int nu = 0;
  int ny = 0;
  Eigen::VectorXd box_lower;  // np
  Eigen::VectorXd box_upper;  // np
  /// The offline model, for learners that use one; null if there is none. Set it with
  /// SetModel, which counts its runs in model_runs.
  std::shared_ptr<const Plant> model;
  /// The runs of the offline model (null when it was set without SetModel).
  std::shared_ptr<RunCounter> model_runs;
  /// Identifies the model's configuration (its options), for caches.
  std::string model_id;
  /// The values of the plant (and its model) that an identification may fit
  /// (Plant::identifiable), so that options naming them are checked without a model.
  std::vector<IdentifiableValue> identifiable;
  /// The model is the plant itself (the floor, the ceiling, a scene's "model": "plant"): its
  /// runs are plant runs (offline); else they are compute (model; SPEC §10).
  bool model_is_plant = false;
  /// The cache of offline results (none by default: every result is computed).
  OfflineCache cache;
  /// Threads for offline computations.
  int threads = 1;
  /// The caller restores a saved state right after construction (taskff eval, render):
  /// offline work whose result the state holds may be skipped.
  bool restoring = false;

  /// Sizes and box from a plant (the model stays null).
  static LearnerContext ForPlant(const Plant& plant);
  TaskBox box() const;
  /// A noise-free copy of `plant` as the offline model, counting its runs; `id` for caches.
  void SetModel(const Plant& plant, std::string id);
  /// Adds the runs that made a cached offline result to model_runs (none without a counter).
  void CreditModelRuns(long runs) const;
};

/// The plant as a learner may use it beyond the runs the loop makes for it (SPEC §9):
/// extra runs ("probes") at a task p and an input U of the learner's choice. The
/// experiment loop implements it, counts every run, records it (probes.csv) and keeps it in
/// its checkpoints; a learner never holds the plant. It is handed a Probes only where it may
/// run the plant: Explore while learning, Refine in the held-out refinement, each for the
/// duration of that call.
class Probes {
 public:
  /// No budget: while learning, a learner may probe as often as it likes (and pays for it).
  static constexpr long kUnlimited = -1;

  virtual ~Probes() = default;
  /// Runs task p (NP, in the task box) with input u (NU); `purpose` names the run in the
  /// loop's records (1 to 40 letters, digits or _). The result is a task's: Y measured as
  /// the online runs are (with the plant's noise), or diverged. Throws std::invalid_argument
  /// on a bad p, u or purpose, std::logic_error if no run is left or the call it was handed
  /// to has returned.
  virtual TaskResult Run(const Eigen::Ref<const Eigen::VectorXd>& p,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         const std::string& purpose) = 0;
  /// Runs column i of p (NP × n) with column i of u (NU × n) for every i, on the loop's
  /// worker threads where it has them: the results of n calls to Run, in that order.
  virtual std::vector<TaskResult> RunMany(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                          const Eigen::Ref<const Eigen::MatrixXd>& u,
                                          const std::string& purpose);
  /// Runs left here (a refinement's budget), or kUnlimited.
  virtual long remaining() const = 0;
};

/// "learner 'NAME'", how messages name a learner.
inline std::string LearnerWho(const std::string& name) { return "learner '" + name + "'"; }

/// Checks a probe's purpose: 1 to 40 letters, digits or _ (it is written into CSV files).
/// Throws std::invalid_argument naming it.
void CheckProbePurpose(const std::string& purpose);

/// One held-out task in new-task refinement (SPEC §9): the loop has applied U = Predict(p)
/// as run 1; Apply runs the learner's next correction of the task, Probes::Run a probe (any
/// task). R_j is measured on the last applied run among the first j runs.
class Refinement : public Probes {
 public:
  /// Runs the task with input u as the learner's correction (counted in the budget).
  virtual TaskResult Apply(const Eigen::Ref<const Eigen::VectorXd>& u) = 0;
};

/// One task as the loop ran it: its parameters, the input applied and what was measured.
/// A view: it holds references to the caller's vectors for the duration of a call.
struct TaskRecord {
  Eigen::Ref<const Eigen::VectorXd> p;  // NP
  Eigen::Ref<const Eigen::VectorXd> u;  // NU
  const TaskResult& result;             // Y (NY), or diverged
};

/// The interface is non-virtual (the habit of Drake's systems): each public method checks
/// its arguments once, here, then calls the protected Do… hook a learner overrides; the
/// hooks with a natural default have it. A learner is then its constructor, DoPredict and
/// its state; LearnerBase<Derived> gives it its name and Clone.
class Learner {
 public:
  virtual ~Learner() = default;

  /// The registry name, e.g. "adaptive_affine".
  virtual std::string name() const = 0;
  /// A deep copy (a frozen snapshot for the held-out evaluation, for instance).
  virtual std::unique_ptr<Learner> Clone() const = 0;
  /// All options with their defaults filled in (as the constructor gave them).
  const Json& options() const { return options_; }

  /// The input to apply for task parameters p (NP, finite), into *u (NU). May change the
  /// state. Throws std::invalid_argument on a p or u of the wrong size or a p not finite,
  /// std::runtime_error naming the learner if the U it gives is not finite.
  void Propose(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> u);
  /// The learned feedforward for p without excitation. Changes nothing. Checked as Propose.
  void Predict(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> u) const;
  /// Learns from the task just run. A diverged task is kDivergedTask without a call to the
  /// learner's hook. Throws std::invalid_argument on a record of the wrong sizes.
  Outcome Observe(const TaskRecord& task);
  Outcome Observe(const Eigen::Ref<const Eigen::VectorXd>& p,
                  const Eigen::Ref<const Eigen::VectorXd>& u, const TaskResult& result) {
    return Observe(TaskRecord{p, u, result});
  }
  /// Extra runs after Observe of `task` (SPEC §9), through `probes`, which is valid during
  /// this call only; called after every task, a diverged one too. The default spends none.
  void Explore(const TaskRecord& task, Probes* probes);
  /// New-task refinement (SPEC §9): the learner's per-task correction of held-out task
  /// first.p, with its cross-task state frozen. Run 1 applied first.u = Predict(p) and
  /// measured first.result (not diverged); the learner may run up to
  /// refinement->remaining() more through `refinement`. The default makes no correction
  /// (R_j = R_1 for every j, and no run is spent).
  void Refine(const TaskRecord& first, Refinement* refinement) const;
  /// What the learner reports of its own work, e.g. an offline fit's convergence; echoed
  /// in summary.json as "learner_report" unless null (the default).
  Json Report() const { return DoReport(); }
  /// Runs of the offline model so far, those that made cached results included (0 for a
  /// learner without one).
  long OfflineRuns() const { return context_.model_runs ? context_.model_runs->value() : 0; }

  /// The complete state: {"learner": name, "options": …, "state": …}.
  Json SaveState() const;
  /// Restores a state saved by a learner of the same name and options. Throws
  /// std::invalid_argument naming the mismatch.
  void LoadState(const Json& saved);

  int nu() const { return context_.nu; }
  int np() const { return context_.np; }
  int ny() const { return context_.ny; }
  const LearnerContext& context() const { return context_; }

  // Conveniences that allocate.
  Eigen::VectorXd Propose(const Eigen::Ref<const Eigen::VectorXd>& p);
  Eigen::VectorXd Predict(const Eigen::Ref<const Eigen::VectorXd>& p) const;

 protected:
  /// `options`: the learner's options with their defaults filled in (OptionReader::Finish).
  explicit Learner(LearnerContext context, Json options = Json::object())
      : context_(std::move(context)), options_(std::move(options)) {}

  // The hooks: their arguments are checked (sizes; p finite; Observe's task not diverged).
  virtual void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                         Eigen::Ref<Eigen::VectorXd> u) const = 0;
  /// Default: DoPredict (no self-excitation).
  virtual void DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p,
                         Eigen::Ref<Eigen::VectorXd> u) {
    DoPredict(p, u);
  }
  /// Default: no update (kNoUpdate).
  virtual Outcome DoObserve(const TaskRecord& /*task*/) { return Outcome::kNoUpdate; }
  virtual void DoExplore(const TaskRecord& /*task*/, Probes* /*probes*/) {}
  virtual void DoRefine(const TaskRecord& /*first*/, Refinement* /*refinement*/) const {}
  virtual Json DoReport() const { return nullptr; }
  /// The state that SaveState writes and LoadState restores; default: none.
  virtual Json DoSaveState() const { return Json::object(); }
  virtual void DoLoadState(const Json& /*state*/) {}

 private:
  // p of NP finite entries and U of NU; std::invalid_argument naming the learner and method.
  void CheckCall(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Index u_size,
                 const char* method) const;
  void CheckRecord(const TaskRecord& task, const char* method) const;
  void CheckOutput(const Eigen::Ref<const Eigen::VectorXd>& p,
                   const Eigen::Ref<const Eigen::VectorXd>& u, const char* method) const;

  LearnerContext context_;
  Json options_;
};

/// A learner's base: name() from Derived::kName (the registry name, written there only)
/// and Clone() as a copy of Derived; `Base` is Learner or one of its abstract bases.
template <class Derived, class Base = Learner>
class LearnerBase : public Base {
 public:
  std::string name() const final { return Derived::kName; }
  std::unique_ptr<Learner> Clone() const final {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }

 protected:
  using Base::Base;
};

}  // namespace taskff
