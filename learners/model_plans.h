// Plans on a learner's model that start where the learner already is (identify-then-invert's
// plans, SPEC §10): U(p) = argmin ‖Y_θ̂(p, U)‖² + ρ‖U‖² (src/plants/task_plan.h), begun
//   cold:  from U = 0 with fresh Jacobians, every linearization (the papers' offline LM);
//   warm:  from the plan of the nearest task already planned (in the task box scaled to the
//          unit cube) where its U* does better there than U = 0 (two runs tell), its U* and
//          its Jacobian at U* as the first linearization, then at most warm_iterations
//          linearizations, `broyden` of them on Broyden's updates from the trial runs
//          [S 50] before a fresh one, from damping warm_mu (a start near U* needs little
//          of the cold plan's μ₀, which it spends its first linearizations lowering); else
//          cold. With `fresh`, the first linearization is a fresh Jacobian at the start, not
//          the neighbour's at its optimum (whose step from a start carried away from it is
//          rejected until the damping has grown, and the plan's few linearizations go on
//          from that damping). With `tangent`, the start is the neighbour's optimum carried to p to
//          first order, U*(p_n) + (∂U*/∂p)(p − p_n), with the implicit function theorem's slope at
//          the Gauss–Newton level: GᵀY + ρU = 0 at U*, so
//            ∂U*/∂p = −(GᵀG + ρI)⁻¹ Gᵀ ∂Y/∂p   (∂Y/∂p at U* by forward differences: NP runs
//          when a plan is kept).
// A learner's held-out evaluation asks the same tasks at every checkpoint: a held-out plan
// starts from the plans made before the model last changed (a set that changes only with the
// model), so that it is a function of the model and the task alone, and is memoized under
// them — asked again while the model has not changed, it costs nothing. With
// `heldout_current`, a held-out plan starts instead from the first `window` online plans made
// on the current model (the plans before it, made on other models, start it badly), once
// there is one: a set that grows until it has `window`, so the memo's key holds its size. The memo
// is shared by the learner and its frozen copies (thread-safe); it holds results, never state.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "src/io/json_util.h"
#include "src/plants/plant.h"
#include "src/plants/task_plan.h"

namespace taskff {

struct ModelPlanOptions {
  TaskPlanOptions plan;          // the cold plan's (from U = 0)
  bool warm = false;             // warm starts (else every plan cold)
  int warm_iterations = 6;       // linearizations from a warm start at most
  int broyden = 4;               // of them on Broyden's updates before a fresh Jacobian
  int window = 40;               // the plans kept for warm starts (the last ones)
  double warm_mu = 0;            // the warm plan's initial damping μ₀ (0: the cold plan's)
  bool tangent = false;          // starts carried to p by the neighbour's ∂U*/∂p
  bool heldout_current = false;  // held-out plans from the online plans on the current model
  bool fresh = false;            // a warm start's first linearization fresh (else the neighbour's)
  int heldout_iterations = 0;    // a held-out plan's warm linearizations (0: warm_iterations)
};

class ModelPlans {
 public:
  /// A plan made: its task, its U*, the Jacobian at it (NY × NU) and, with `tangent`,
  /// ∂U*/∂p (NU × NP; else empty).
  struct Entry {
    Eigen::VectorXd p, u;
    Eigen::MatrixXd g, dudp;
  };

  ModelPlans(const ModelPlanOptions& options, const TaskBox& box);

  /// The plan of online task p on `model` (warm from the nearest plan made, which it joins,
  /// with its Jacobian at U* fresh; cold, that Jacobian only with `jacobian`). U = 0 if it
  /// fails (status kFailed).
  TaskPlan Propose(const Plant& model, const Eigen::Ref<const Eigen::VectorXd>& p, bool jacobian);
  /// The plan of held-out task p (warm from the plans made before the model last changed),
  /// memoized under (model_key, p). Changes nothing the learner saves.
  Eigen::VectorXd Predict(const Plant& model, const std::string& model_key,
                          const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// The model changed: the plans made so far are the held-out plans' starts from now on.
  void ModelChanged();

  const ModelPlanOptions& options() const { return options_; }
  /// The plans kept, as a learner's state saves them ({"recent", "frozen"}); FromJson checks
  /// every shape (NP, NU, NY) and refuses, naming `what`, what is not.
  Json ToJson() const;
  void FromJson(const Json& state, int np, int nu, int ny, const std::string& what);

 private:
  TaskPlan PlanFrom(const Plant& model, const Eigen::Ref<const Eigen::VectorXd>& p,
                    const std::vector<Entry>& starts, bool jacobian, int warm_iterations) const;
  const Entry* Nearest(const std::vector<Entry>& entries,
                       const Eigen::Ref<const Eigen::VectorXd>& p) const;
  // ∂U*/∂p of plan r of task p (NP runs of `plant`); empty if a perturbed run fails.
  Eigen::MatrixXd Slope(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                        const TaskPlan& r) const;

  // The held-out plans by the model's key (the last few models) and by task.
  struct Memo {
    static constexpr std::size_t kModels = 3;
    std::mutex mutex;
    std::map<std::string, std::map<std::string, Eigen::VectorXd>> plans;
    std::vector<std::string> order;  // the models' keys, oldest first
  };

  ModelPlanOptions options_;
  Eigen::VectorXd lower_, range_;  // the task box, to scale the distance to the unit cube
  std::vector<Entry> recent_;      // the last `window` online plans
  std::vector<Entry> frozen_;      // recent_ when the model last changed: held-out starts
  long changes_ = 0;               // how often it changed (in the memo's key)
  std::vector<Entry> current_;     // the first `window` online plans on the current model
  std::shared_ptr<Memo> memo_ = std::make_shared<Memo>();
};

}  // namespace taskff
