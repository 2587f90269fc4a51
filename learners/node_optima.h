// The offline optima U*(Q_j) of a model at the nodes of an RBF network, with their
// Jacobians and costs: what the fixed-interpolation [S 3.4] and sensitivity [S 54, 57]
// learners are built from. Each node's plan is PlanTask (src/plants/task_plan.h), the nodes
// side by side on the context's threads, the result kept in the offline cache under the
// model's identity, the centers and the plan's options, with the model runs that made it.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "learners/learner.h"
#include "src/io/cache.h"
#include "src/numerics/rbf.h"
#include "src/plants/task_plan.h"

namespace taskff {

/// Optima and Jacobians at the RBF nodes of a model.
struct NodeOptima {
  Eigen::MatrixXd u;                      // NU × Na, column j = U*(Q_j)
  std::vector<Eigen::MatrixXd> jacobian;  // Na matrices NY × NU, at U*(Q_j)
  Eigen::VectorXd cost;                   // Na
  Eigen::VectorXd cost_zero;              // Na, J at U = 0
  long runs = 0;                          // the model runs that computed them (SPEC §9)
  bool cached = false;                    // read back from the cache (its runs were made before)
};

/// Runs PlanTask at every row of `centers` (Na × Np), on `threads` clones of the model.
/// With a cache: read back when its entry of this key (model_id, centers, plan options) is
/// whole, else computed and written (whole), with the runs it took. A progress line goes to
/// stderr. Throws std::runtime_error if a node fails.
NodeOptima ComputeNodeOptima(const Plant& model, const std::string& model_id,
                             const Eigen::Ref<const Eigen::MatrixXd>& centers,
                             const TaskPlanOptions& options, int threads,
                             const OfflineCache& cache);

/// The node optima of the context's model for a network (cached if the context has a cache
/// folder; the runs of a cached result credited to the context's model). Throws
/// std::invalid_argument if the context has no model.
NodeOptima OfflineNodeOptima(const LearnerContext& context, const RbfNetwork& net,
                             const TaskPlanOptions& lm, const std::string& learner);

}  // namespace taskff
