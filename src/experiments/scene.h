// Scenes: one experiment described in a JSON file (comments allowed: // and /* */).
//
// {
//   "name": "fig5", "description": "...", "seed": 1,
//   "plant":   {"type": "arm" | "analytic", "noise": 0, "allow_extrapolation": false,
//               arm options: "stiffness", "rotor_inertia", "drive_damping", "kp", "kd"
//               (a number or [joint1, joint2]), "payload", "payload_is_task_parameter",
//               "payload_max", "spline_degree", "max_timestep", "integrator", "model_path"},
//   "model":   {like "plant"}            the offline model of model-based learners
//                                        (default: the plant's nominal arm, SPEC §10)
//   "tasks":   {"generator": "chained" | "uniform" | "list", "count": 500, "list": [[p…], …]},
//   "learner": {"name": "adaptive_affine", "options": {…},
//               "model": "scene" | "plant"}   offline model: the scene's model, or the plant
//   "heldout": {"count": 200, "seed": 777, "at": [100, 200, 500],
//               "refine": 1}              runs per held-out task at the last checkpoint: run
//                                        1 applies U(p), the others the learner's per-task
//                                        correction (new-task refinement, R_1 … R_J)
//   "output":  {"plots": true, "checkpoint_every": 50},
//   "events":  [{"at": 300, "set": {"plant.stiffness": [160, 200]}}, …]   the plant changes
//              from task `at` on (any option of the plant but its type; the sizes of U, Y
//              and the task box must stay); in task order, one event per task
//   "compare": {"learners": [{"label": …, "name": …, "options": {…}}], "seeds": [1, 2, 3],
//               (an entry {"label": …, "from": "learner", "options": {…}}: the scene's learner,
//               its options merge-patched by the entry's)
//               "table_at": [100, 250],   checkpoints whose R the table shows (besides the last)
//               "baseline": "label"}      with more than six learners, the one every other is
//                                        paired with in the paired differences (default the
//                                        first); up to six, every pair is
// }
// Every object may hold a "comment" string. Every field is checked on load: an
// unknown or malformed field is an error naming the file, the field and the value.
//
// Seeds: the scene's seed gives each random stream its own seed (DeriveSeed): tasks,
// measurement noise, the learner's self-excitation. The held-out set has its own
// seed, independent of the scene's, so that every run and learner is measured on the
// same tasks.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/experiments/tasks.h"
#include "src/io/json_util.h"
#include "src/plants/plant.h"

namespace taskff {

struct PlantSpec {
  std::string type =
      "arm";           // a registered plant type (src/plants/plant_registry.h): arm | analytic
  double noise = 0.0;  // stddev of the measurement noise on Y
  bool allow_extrapolation = false;
  Json options = Json::object();  // the plant object as written (what MakePlant builds from)
  Json json;  // with defaults filled, a file option by its content's FNV-1a 64, not its path
  /// The files the plant is built from (its model file): path and FNV-1a 64 of the content.
  std::vector<std::pair<std::string, std::string>> files;
};

struct LearnerSpec {
  std::string label;  // for comparisons; default: the name
  std::string name;
  Json options = Json::object();
  bool true_model = false;  // "model": "plant" — the offline model is the plant itself
  // The object a comparison's cell is given as its learner (--set learner=…): as written,
  // or for an entry "from" the scene's learner, the learner it resolved to.
  Json section;
};

/// A change of the plant during a run (the learner is not told): from task `at` on, the
/// plant is built with the options of `set` applied on top of every earlier event's.
struct SceneEvent {
  int at = 1;       // the first task on the changed plant, 1 … tasks.count
  Json set;         // {"plant.stiffness": [160, 200], …} as written
  PlantSpec plant;  // the plant from task `at` on
};

/// Limits on counts whose memory or time grows with them (docs/reliability.md: what taskff
/// refuses).
inline constexpr int kMaxTaskCount = 1000000;            // tasks.count: about 1.5 h of arm physics
inline constexpr int kMaxHeldoutCount = 100000;          // heldout.count: run at every checkpoint
inline constexpr int kMaxRefine = 20;                    // heldout.refine: runs per held-out task
inline constexpr long long kMaxSeed = 9000000000000000;  // seeds: exact as JSON numbers (doubles)

struct Scene {
  std::string file;
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  PlantSpec plant;
  std::optional<PlantSpec> model;  // the scene's "model" section
  PlantSpec nominal;               // the plant's nominal (PlantRegistration::nominal)
  TaskGenerator generator = TaskGenerator::kChained;
  int task_count = 500;
  std::vector<Eigen::VectorXd> task_list;
  LearnerSpec learner;
  int heldout_count = 200;
  std::uint64_t heldout_seed = 777;
  std::vector<int> heldout_at;  // task counts (0 = before learning) of held-out evaluations
  int heldout_refine = 1;       // runs per held-out task at the last checkpoint (SPEC §9)
  bool plots = true;
  int checkpoint_every = 50;  // tasks between checkpoints (0: only at the end)
  std::vector<LearnerSpec> compare_learners;
  std::vector<std::uint64_t> compare_seeds;
  std::vector<int> compare_table_at;  // task counts whose R the comparison table shows
  std::size_t compare_baseline = 0;   // index into compare_learners: the paired differences' b
  std::vector<SceneEvent> events;     // in task order
  Json json;                          // the scene as loaded (after --set), echoed in summaries
  /// One line per field a shortened run trimmed (ShortenToTaskCount), for the user to see.
  std::vector<std::string> notices;

  /// The offline model of the learners that use one: the "model" section, else the plant's
  /// nominal (the arm: its model file without the real arm's friction, limits, delay and
  /// overrides; SPEC §10).
  const PlantSpec& model_spec() const { return model ? *model : nominal; }
  /// Every file the scene's plants are built from (the plant's, the model's, the events'),
  /// path → FNV-1a 64 of its content when the scene was read: what a resume checks.
  std::map<std::string, std::string> InputFiles() const;
  /// The plant epoch of a held-out checkpoint after `tasks` tasks: the number of events
  /// applied by then (a snapshot is measured on the plant of the task just run).
  std::size_t EpochAt(int tasks) const;
  /// The held-out checkpoints: heldout.at and the last task, sorted, unique.
  std::vector<int> HeldoutCheckpoints() const;
};

/// Reads and checks a scene. Throws std::invalid_argument with the file, field and
/// value for a bad scene; std::runtime_error if the file cannot be read.
Scene LoadScene(const std::string& path, const std::vector<std::string>& settings = {});
/// A scene file's JSON as written (comments dropped), before any setting. Throws as
/// LoadScene does.
Json ReadSceneJson(const std::string& path);
/// A scene from its JSON with the settings applied, named `file` in messages (LoadScene is
/// SceneWith(ReadSceneJson(path), settings, path)).
Scene SceneWith(Json json, const std::vector<std::string>& settings, const std::string& file);
Scene ParseScene(const Json& json, const std::string& file);
/// Whether two scenes' JSON give the same run: equal but for the compare section (which
/// learners, seeds and tables taskff compare shows), which a run does not read. So a
/// comparison that gains a learner, a seed or a table column reuses its done cells.
bool SameRun(const Json& a, const Json& b);

/// A plant from a spec; noise_seed seeds its measurement noise.
std::unique_ptr<Plant> MakePlant(const PlantSpec& spec, std::uint64_t noise_seed);
/// A plant from a scene's "plant" object, checked as in a scene (`what` names it in
/// messages: "scene 'what': field 'plant.…'"); noise_seed seeds its measurement noise.
std::unique_ptr<Plant> MakePlantFromSection(const Json& section, const std::string& what,
                                            std::uint64_t noise_seed);

/// The tasks of the learning sequence and the held-out set.
std::vector<Eigen::VectorXd> SceneTasks(const Scene& scene, const TaskBox& box);
std::vector<Eigen::VectorXd> HeldoutTasks(const Scene& scene, const TaskBox& box);

}  // namespace taskff
