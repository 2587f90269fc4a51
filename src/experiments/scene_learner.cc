#include "src/experiments/scene_learner.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "src/numerics/random.h"
#include "src/plants/channel_map_plant.h"

namespace taskff {

int WorkerThreads(int requested) {
  if (requested > 0) return requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::string DefaultCacheDir() {
  if (const char* env = std::getenv("TASKFF_CACHE"); env != nullptr && *env != '\0') return env;
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return std::string(home) + "/.cache/taskff";
  return ".taskff_cache";
}

LearnerContext MakeLearnerContext(const Scene& scene, const LearnerSpec& spec, const Plant& plant,
                                  const std::string& cache_dir, int threads) {
  LearnerContext c = LearnerContext::ForPlant(plant);
  const LearnerTraits::Model wants = TraitsOfLearner(spec.name).model;
  if (wants != LearnerTraits::Model::kNone) {
    const bool plant_itself = spec.true_model || wants == LearnerTraits::Model::kPlant;
    const PlantSpec& model = plant_itself ? scene.plant : scene.model_spec();
    // A model without the plant's passive joints is measured in the plant's channels.
    c.SetModel(*ChannelMapPlant::MeasuredAs(MakePlant(model, 0), plant), model.json.dump());
    c.model_is_plant = plant_itself;
  }
  c.cache = OfflineCache(cache_dir);
  c.threads = WorkerThreads(threads);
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

void CheckSceneLearner(const Scene& scene, const LearnerSpec& spec, const std::string& field,
                       const Plant& plant) {
  try {
    CheckLearnerOptions(spec.name, spec.options, LearnerContext::ForPlant(plant));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("scene '" + scene.file + "': field '" + field + "': " + e.what());
  }
}

void CheckSceneRunnable(const Scene& scene) {
  const std::unique_ptr<Plant> plant = MakePlant(scene.plant, 0);
  CheckSceneLearner(scene, scene.learner, "learner", *plant);
}

}  // namespace taskff
