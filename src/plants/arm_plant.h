// The two-link flexible-joint arm in MuJoCo (SPEC §1; [S 2.2, 6.4], [T VI-B]).
//
// Plant equations [S 8, 9]:  M(q) q'' + C(q, q') + K (q − γ) = 0,
//                            J γ'' + B γ' + K (γ − q) = τ,
// servo [S 10], [T 92]:      τ = K* (q_d − γ) + B* (q_d' − γ') + u(t),
// reference [S 12]:          q_d = λ (1 − s) + ν s, s = 3(t/T)² − 2(t/T)³ (t ≤ T), 1 after,
// feedforward [T 88]:        u(t) from B-spline weights U (src/numerics/bspline.h), 0 for t ≥ T,
// output [T 89]:             Y = stack over t_1 = T … t_L = Tf of [q − ν; q − γ].
// Task parameters [T 94, 95]: p = [q2(0), q2(T), q1(T) − q1(0)] (q1(0) = 0), optionally
// a 4th component, the tip payload μ.
//
// Integration: the servo is evaluated at every integrator stage (mjcb_control) from
// that stage's time and state, and the fixed step divides both the knot spacing T/n
// and the sample spacing (Tf − T)/(L − 1), so steps land on every knot and sample
// instant. The control callback is one global pointer; the per-instance servo travels
// in a thread-local context set for the duration of a Run(), so instances on
// different threads never share state.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "src/io/json_util.h"
#include "src/numerics/bspline.h"
#include "src/plants/arm_options.h"
#include "src/plants/mujoco_util.h"
#include "src/plants/plant.h"

namespace taskff {

class ArmPlant final : public Plant {
 public:
  /// Loads the model and applies the options. Throws std::invalid_argument for bad
  /// options and std::runtime_error for a missing or broken model file.
  explicit ArmPlant(const ArmOptions& options = ArmOptions());
  /// The plant registry's builder: reads the ArmOptions keys of a scene's plant object
  /// (a pair option is a number for both joints or [joint1, joint2]) and builds the arm;
  /// a model file that does not load fails as option "model_path".
  static std::unique_ptr<Plant> FromOptions(OptionReader* reader, const Json& object);
  ArmPlant(const ArmPlant& other);
  ArmPlant& operator=(const ArmPlant&) = delete;

  std::string name() const override { return "arm"; }
  int nu() const override { return basis_.size(); }
  int ny() const override { return 4 * options_.samples; }
  const TaskBox& task_box() const override { return box_; }
  std::unique_ptr<Plant> Clone() const override;

  const ArmOptions& options() const { return options_; }
  const FeedforwardBasis& basis() const { return basis_; }
  /// The model runs use: shared by every clone (const), or this plant's own copy when the
  /// payload is a task parameter (each run sets its mass).
  const mjModel& model() const { return *Model(); }
  double timestep() const { return timestep_; }
  int steps() const { return steps_; }
  /// Integrator steps at which Y is sampled (1-based step counts).
  const std::vector<int>& sample_steps() const { return sample_steps_; }

  /// The papers' test motion: λ = [0°, 60°], ν = [70°, 105°] → p = [60°, 105°, 70°]
  /// (with the payload appended when it is a task parameter).
  Eigen::VectorXd TestMotion() const;

  /// Periods of the undamped linearization at rest with elbow angle q2 (drives held
  /// by K*), from MuJoCo's mass matrix and finite differences of its forces; sorted
  /// from the longest (the lowest mode).
  std::vector<double> ModalPeriods(double elbow) const;

  /// The "bare stepping" baseline of the speed targets: seconds for a plain mj_step
  /// loop of steps() steps on this model with data of its own, with no servo active, from
  /// the test motion's start and constant drive torques (so the trigonometry sees real
  /// angles; libm has fast paths for exactly zero). The data is made outside the timing.
  double TimeBareStepping() const;

  std::optional<Eigen::VectorXd> test_motion() const override { return TestMotion(); }
  std::optional<double> TimeBareSteppingTask() const override { return TimeBareStepping(); }

 private:
  struct Servo;  // the per-run servo context read by the control callback
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record,
                TaskResult* result) override;
  const mjModel* Model() const { return payload_model_ ? payload_model_.get() : model_.get(); }
  void BindModel(const mjModel* m);
  void ApplyParameters(mjModel* m);
  void SetInitialState(double q1, double q2);
  std::string CheckDiverged() const;

  ArmOptions options_;
  FeedforwardBasis basis_;
  TaskBox box_;
  // The model and the per-run data: the model is read, never written, while running, so
  // that clones share it across threads and a clone copies only its mjData (and, with the
  // payload a task parameter, its own model, whose payload mass each run sets).
  std::shared_ptr<const mjModel> model_;
  MjModelPtr payload_model_;
  MjDataPtr data_;
  double timestep_ = 0;
  int steps_ = 0;
  std::vector<int> sample_steps_;
  // Addresses in the model, from the element names.
  int qadr_[2] = {0, 0};      // qpos of q1, q2
  int gadr_[2] = {0, 0};      // qpos of γ1, γ2
  int qdof_[2] = {0, 0};      // dof of q1, q2
  int gdof_[2] = {0, 0};      // dof of γ1, γ2
  int actuator_[2] = {0, 0};  // drive1, drive2
  int tendon_[2] = {0, 0};    // spring1, spring2
  int payload_body_ = 0;
};

}  // namespace taskff
