// The learner of a scene: its context (sizes, box, offline model, cache, threads), its seed
// derived from the scene's, and its options checked against the scene's plant; and the
// worker-thread and cache-folder policy the program and Python share.
#pragma once

#include <memory>
#include <string>

#include "learners/registry.h"
#include "src/experiments/scene.h"

namespace taskff {

/// `requested` worker threads, or all cores for 0 (the program's and Python's policy).
int WorkerThreads(int requested);
/// The offline cache the program and Python use by default: $TASKFF_CACHE, else
/// ~/.cache/taskff, else .taskff_cache.
std::string DefaultCacheDir();

/// The learner context of a scene: sizes, box, the offline model (for learners that
/// use one), the offline cache folder and its worker threads (0: all cores).
LearnerContext MakeLearnerContext(const Scene& scene, const LearnerSpec& spec, const Plant& plant,
                                  const std::string& cache_dir, int threads);

/// The scene's learner with its seed option derived from the scene seed when the
/// learner takes one and the scene does not set it.
std::unique_ptr<Learner> MakeSceneLearner(const Scene& scene, const LearnerSpec& spec,
                                          const LearnerContext& context);

/// A learner's options are part of the scene: checked before any work or any file, and
/// reported with the scene's file and `field`. Throws std::invalid_argument.
void CheckSceneLearner(const Scene& scene, const LearnerSpec& spec, const std::string& field,
                       const Plant& plant);

/// Checks what loading a scene does not: its learner's options against its plant.
/// Throws std::invalid_argument naming the scene and the field (as RunScene would).
void CheckSceneRunnable(const Scene& scene);

}  // namespace taskff
