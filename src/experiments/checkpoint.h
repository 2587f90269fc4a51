// What a checkpoint holds (checkpoint.json): the run's progress, the learner's state, the
// noise stream and the held-out results so far, written and read side by side; and what
// a resume needs of the run's folder.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "src/io/json_util.h"
#include "src/numerics/random.h"

namespace taskff {

inline constexpr char kCheckpointFormat[] = "taskff-checkpoint";
// 2: the plant runs by purpose (SPEC §9); 3: the inputs the run was made with.
inline constexpr int kCheckpointVersion = 3;

// How far learning has gone: what the task loop accumulates.
struct LearningProgress {
  int tasks_done = 0;
  long probe_runs = 0;                // the learner's probes so far (the rows of probes.csv)
  long model_runs = -1;               // the runs of its offline model so far (−1: not recorded)
  std::vector<double> online_norm_y;  // ‖Y(k)‖ per task, ∞ for a diverged one
  std::map<std::string, int> outcomes;
  double physics_s = 0;  // every plant run of the learning loop, probes included
  double learner_s = 0;
};

// The plant runs a learner has spent (SPEC §9): its tasks' own, its probes and its offline
// runs of the plant itself (the floor's fit, the ceiling's optima). The runs of an offline
// model apart from the plant (the scene's model, by default the nominal arm) are compute,
// not plant runs: counted as `model`, never in the total of learning runs (SPEC §10).
struct LearningRuns {
  long online = 0;
  long probe = 0;
  long offline = 0;
  long model = 0;
  long total() const { return online + probe + offline; }
  Json ToJson() const {
    return Json{{"online", online}, {"probe", probe}, {"offline", offline}, {"model", model}};
  }
  static LearningRuns FromJson(const Json& j) {
    return {IntegerAs<long>(j.at("online"), "runs.online"),
            IntegerAs<long>(j.at("probe"), "runs.probe"),
            IntegerAs<long>(j.at("offline"), "runs.offline"),
            j.contains("model") ? IntegerAs<long>(j.at("model"), "runs.model") : 0};
  }
};

struct HeldoutNorms {
  std::vector<double> norms;  // ‖Y‖ per held-out task
  int diverged = 0;
  // New-task refinement (heldout.refine = J > 1; SPEC §9): refined[j - 2][i] is ‖Y‖ of
  // task i's last applied run among its first j runs (j = 2 … J), refine_runs the runs
  // spent after run 1.
  std::vector<std::vector<double>> refined;
  long refine_runs = 0;
};

// A held-out evaluation of the learner after `tasks` tasks, with what it had spent then.
struct HeldoutSnapshot {
  int tasks = 0;
  LearningRuns runs;
  HeldoutNorms heldout;
};

// Everything a checkpoint holds: what is needed to continue after progress.tasks_done.
// Written and read side by side, so that a field added to one is not missed in the other.
struct CheckpointState {
  Json scene;
  std::string scene_file;
  LearningProgress progress;
  Json learner;                            // Learner::SaveState()
  Rng::State noise;                        // the plant's measurement-noise stream
  HeldoutNorms zero;                       // U = 0
  std::vector<HeldoutNorms> event_zero;    // U = 0 on the plant of each event applied
  std::vector<HeldoutSnapshot> snapshots;  // in task order
  // What the run was made with besides its scene, by content: the files its plants are
  // built from (path → FNV-1a 64) and the offline cache entries it used (name → checksum).
  std::map<std::string, std::string> input_files;
  std::map<std::string, std::string> cache_entries;
  std::string cache_dir;  // the cache those entries are in (absolute; "" for none)

  static Json HeldoutToJson(const HeldoutNorms& h);
  static HeldoutNorms HeldoutFromJson(const Json& j);

  Json ToJson() const;
  /// Throws std::invalid_argument for a wrong type or a missing key.
  static CheckpointState FromJson(const Json& j);
  /// Throws std::invalid_argument naming dir unless the progress fits a run of task_count
  /// tasks (0 ≤ tasks done ≤ task_count, one ‖Y‖ per task done, no negative count).
  void CheckFits(int task_count, const std::string& dir) const;
  /// Throws std::invalid_argument naming the file if one of input_files has another
  /// content now (`now`: path → FNV-1a 64, Scene::InputFiles of the resumed scene).
  void CheckInputs(const std::map<std::string, std::string>& now, const std::string& dir) const;

 private:
  static CheckpointState FromJsonUnchecked(const Json& j);
};

/// Keeps the header and the first `rows` lines of a CSV file written by an interrupted
/// run (the rows after its last checkpoint are recomputed); returns the kept text.
std::string KeepRows(const std::string& path, int rows);

/// The sealed payload of dir/checkpoint.json (scene, scene_file, progress, learner …).
/// Throws std::runtime_error "cannot resume: no checkpoint in 'dir'" if there is none,
/// std::invalid_argument if it is not a whole checkpoint.
Json OpenCheckpoint(const std::string& dir);

}  // namespace taskff
