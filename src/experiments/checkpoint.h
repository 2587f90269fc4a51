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
inline constexpr int kCheckpointVersion = 1;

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
  Json learner;                                         // Learner::SaveState()
  Rng::State noise;                                     // the plant's measurement-noise stream
  HeldoutNorms zero;                                    // U = 0
  std::vector<HeldoutNorms> event_zero;                 // U = 0 on the plant of each event applied
  std::vector<std::pair<int, HeldoutNorms>> snapshots;  // (tasks learned, results)

  static Json HeldoutToJson(const HeldoutNorms& h) {
    return Json{{"norms", NumbersToJson(h.norms)}, {"diverged", h.diverged}};
  }
  static HeldoutNorms HeldoutFromJson(const Json& j) {
    return {NormsFromJson(j.at("norms")), j.at("diverged").get<int>()};
  }

  Json ToJson() const;
  static CheckpointState FromJson(const Json& j);
};

/// Keeps the header and the first `rows` lines of a CSV file written by an interrupted
/// run (the rows after its last checkpoint are recomputed); returns the kept text.
std::string KeepRows(const std::string& path, int rows);

/// The sealed payload of dir/checkpoint.json (scene, scene_file, progress, learner …).
/// Throws std::runtime_error "cannot resume: no checkpoint in 'dir'" if there is none,
/// std::invalid_argument if it is not a whole checkpoint.
Json OpenCheckpoint(const std::string& dir);

}  // namespace taskff
