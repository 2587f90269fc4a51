// Test helper: a learner run on a plant over tasks drawn from a few points.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "learners/learner.h"
#include "src/numerics/random.h"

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

}  // namespace testing_util
}  // namespace taskff
