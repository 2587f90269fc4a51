// A learner restored from the learner_state.json of a run, with the scene it came from
// (taskff eval, taskff render): its offline work is not redone where its state holds it;
// and a frozen learner evaluated on given tasks (taskff eval).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "learners/learner.h"
#include "src/experiments/scene.h"

namespace taskff {

/// A learner restored from a learner_state.json written by RunScene, with the scene
/// it came from. Throws std::invalid_argument for a file that is not such a state.
struct SavedLearner {
  Scene scene;
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Learner> learner;
};
SavedLearner LoadSavedLearner(const std::string& path, const std::string& cache_dir);
/// The same from a state's payload (what names it in messages).
SavedLearner SavedLearnerFromPayload(const Json& payload, const std::string& what,
                                     const std::string& cache_dir);

/// A frozen learner on given tasks: ‖Y(U = 0)‖ and ‖Y(U = Predict(p))‖ per task (∞ where a
/// motion diverged) and R = mean ‖Y(U = 0)‖ / mean ‖Y‖ (SPEC §6).
struct TaskEvaluation {
  std::vector<double> norm_y0;
  std::vector<double> norm_y;
  double reduction = 0;
};
TaskEvaluation EvaluateLearner(const Learner& learner, Plant* plant,
                               const std::vector<Eigen::VectorXd>& tasks);

}  // namespace taskff
