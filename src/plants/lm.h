// Offline Levenberg–Marquardt on a plant model, for the node optima U*(Q_j) of the
// fixed-interpolation and sensitivity learners ([S 3.4], [S 44], [S 54, 57]) and the
// per-task ceiling.
//
// Minimizes J(U) = ‖Y(U)‖² + ρ‖U‖² for a fixed task p with the one solver
// (src/numerics/levenberg_marquardt.h): the Jacobian by central finite differences at each
// iteration, the damped step DampedStep, the damping ÷ 3 on an accepted step and × 4 on a
// rejected one (kFixedFactors) — offline, evaluations are cheap.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "src/io/cache.h"
#include "src/io/json_util.h"
#include "src/numerics/levenberg_marquardt.h"
#include "src/plants/plant.h"

namespace taskff {

struct LmOptions {
  double rho = 1e-6;         // J = ‖Y‖² + ρ‖U‖²
  double mu = 1e-4;          // initial damping: step (GᵀG + (ρ+μ)I)⁻¹
  int max_iterations = 40;   // Jacobian evaluations
  double fd_step = 1e-3;     // central-difference step in each U component
  double tolerance = 1e-12;  // stop when J decreases by less than tolerance·J
  // Not options of a scene's offline LM (neither read nor in ToJson: caches keep their keys),
  // a planner's choices (identified_model):
  bool forward_differences = false;  // Jacobians by NU forward differences, not 2·NU central
  bool final_jacobian = true;        // LmResult::jacobian at U* (2·NU or NU more runs)
  bool IsValid(std::string* why) const;
  Json ToJson() const;
  /// Reads the keys rho, mu, max_iterations, fd_step, tolerance; absent keys take the
  /// values of `defaults` (those above, by the overload without it).
  static LmOptions FromReader(OptionReader* reader, const LmOptions& defaults);
  static LmOptions FromReader(OptionReader* reader);
};

struct LmResult {
  Eigen::VectorXd u;          // U*
  Eigen::VectorXd y;          // Y(U*)
  Eigen::MatrixXd jacobian;   // ∂Y/∂U at U*, NY × NU
  double cost = 0;            // J(U*)
  double gradient_start = 0;  // ‖GᵀY + ρU‖ at u0 (∇J / 2)
  double gradient_end = 0;    // the same at U*, with the Jacobian at U*
  int iterations = 0;
  int evaluations = 0;  // plant runs (a Jacobian's as Plant::Jacobian counts them, rounded up)
  LmStatus status = LmStatus::kFailed;  // kFailed: the start diverged (message says why)
  std::string message;
  bool converged() const {  // stopped by the cost tolerance, not by no descent or iterations
    return status == LmStatus::kCostConverged;
  }
};

/// ∂Y/∂U at u by central differences (Plant::Jacobian: 2·NU runs, or the plant's cheaper
/// equivalent). Throws std::runtime_error if a perturbed task diverges.
Eigen::MatrixXd FiniteDifferenceJacobian(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                                         const Eigen::Ref<const Eigen::VectorXd>& u, double step);
/// The same by forward differences from y = Y(u) (NU runs, or the plant's equivalent).
Eigen::MatrixXd ForwardDifferenceJacobian(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                                          const Eigen::Ref<const Eigen::VectorXd>& u,
                                          const Eigen::Ref<const Eigen::VectorXd>& y, double step);

LmResult MinimizeTask(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                      const Eigen::Ref<const Eigen::VectorXd>& u0, const LmOptions& options);

/// Runs fn(plant, i) for every i in [0, count) on `threads` clones of the model, each
/// i once. A progress line "label: i/count" goes to stderr (none if label is empty).
/// If fn throws, the others still run; then std::runtime_error names the first failed i.
void ForEachTaskParallel(const Plant& model, int count, int threads, const std::string& label,
                         const std::function<void(Plant*, int)>& fn);

/// Optima and Jacobians at the RBF nodes of a model.
struct NodeOptima {
  Eigen::MatrixXd u;                      // NU × Na, column j = U*(Q_j)
  std::vector<Eigen::MatrixXd> jacobian;  // Na matrices NY × NU, at U*(Q_j)
  Eigen::VectorXd cost;                   // Na
  Eigen::VectorXd cost_zero;              // Na, J at U = 0
  long runs = 0;                          // the model runs that computed them (SPEC §9)
  bool cached = false;                    // read back from the cache (its runs were made before)
};

/// Runs MinimizeTask at every row of `centers` (Na × Np), on `threads` clones of the
/// model. With a cache: read back when its entry of this key (model_id, centers, LM
/// options) is whole, else computed and written (whole), with the runs it took. A
/// progress line goes to stderr. Throws std::runtime_error if a node fails.
NodeOptima ComputeNodeOptima(const Plant& model, const std::string& model_id,
                             const Eigen::Ref<const Eigen::MatrixXd>& centers,
                             const LmOptions& options, int threads, const OfflineCache& cache);

}  // namespace taskff
