// Test helper: a learner run on a plant over tasks drawn from a few points.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "learners/learner.h"
#include "src/numerics/random.h"
#include "tests/affine_plant.h"

namespace taskff {
namespace testing_util {

/// Runs `tasks` tasks of a learner on a plant, drawing p from `points` (columns) at
/// random with a seeded stream. Returns the outcomes.
inline std::vector<Outcome> Learn(Learner* learner, Plant* plant, const Eigen::MatrixXd& points,
                                  int tasks, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Outcome> outcomes;
  for (int k = 0; k < tasks; ++k) {
    const int i = static_cast<int>(rng.Uniform() * points.cols());
    const Eigen::VectorXd p = points.col(i);
    const Eigen::VectorXd u = learner->Propose(p);
    outcomes.push_back(learner->Observe(p, u, plant->Run(p, u)));
  }
  return outcomes;
}

/// A context whose offline model is a copy of the affine plant, named "affine test plant"
/// in caches (so that a changed plant under that name reads the cache back), with a cache
/// folder if given, on two threads.
inline LearnerContext WithAffineModel(const AffinePlant& plant, const std::string& cache = "") {
  LearnerContext c = LearnerContext::ForPlant(plant);
  c.model = std::make_shared<AffinePlant>(plant);
  c.model_id = "affine test plant";
  c.cache = OfflineCache(cache);
  c.threads = 2;
  return c;
}

}  // namespace testing_util
}  // namespace taskff
