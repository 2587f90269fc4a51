#include "src/experiments/saved_learner.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "src/experiments/run.h"
#include "src/io/files.h"

namespace taskff {

SavedLearner LoadSavedLearner(const std::string& path, const std::string& cache_dir) {
  const std::string what = "state file '" + path + "'";
  const std::string text = ReadTextFileAtMost(path, JsonLimits{}.max_bytes, what);
  return SavedLearnerFromPayload(
      OpenSealedJson(text, kLearnerStateFormat, kLearnerStateVersion, what), what, cache_dir);
}

SavedLearner SavedLearnerFromPayload(const Json& state, const std::string& what,
                                     const std::string& cache_dir) {
  if (!state.is_object() || !state.contains("scene") || !state.contains("learner")) {
    throw std::invalid_argument(what + " is truncated or corrupt (no scene or learner)");
  }
  const Json& file = state.contains("scene_file") && state["scene_file"].is_string()
                         ? state["scene_file"]
                         : Json(what);
  SavedLearner saved{ParseScene(state.at("scene"), file.get<std::string>()), nullptr, nullptr};
  saved.plant = MakePlant(saved.scene.plant, 0);
  LearnerContext context =
      MakeLearnerContext(saved.scene, saved.scene.learner, *saved.plant, cache_dir, 0);
  context.restoring = true;
  saved.learner = MakeSceneLearner(saved.scene, saved.scene.learner, context);
  try {
    saved.learner->LoadState(state.at("learner"));
  } catch (const Json::exception& e) {  // a wrong type or a missing key inside the state
    throw std::invalid_argument(what + ": the learner's state is malformed: " + e.what());
  }
  return saved;
}

TaskEvaluation EvaluateLearner(const Learner& learner, Plant* plant,
                               const std::vector<Eigen::VectorXd>& tasks) {
  TaskEvaluation e;
  double sum0 = 0, sum = 0;
  for (const Eigen::VectorXd& p : tasks) {
    const TaskResult r0 = plant->Run(p, Eigen::VectorXd::Zero(plant->nu()));
    const TaskResult r = plant->Run(p, learner.Predict(p));
    e.norm_y0.push_back(r0.ok() ? r0.y.norm() : INFINITY);
    e.norm_y.push_back(r.ok() ? r.y.norm() : INFINITY);
    sum0 += e.norm_y0.back();
    sum += e.norm_y.back();
  }
  e.reduction = sum0 / sum;
  return e;
}

}  // namespace taskff
