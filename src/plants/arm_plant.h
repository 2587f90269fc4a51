// The elastic-joint arm of N links in MuJoCo (SPEC §1, §10; [S 2.2, 6.4], [T VI-B]): the
// papers' two-link arm, or any arm a model file holds by the convention of
// arm_structure.h.
//
// Plant equations [S 8, 9], SPEC §10:
//                   M(q) q'' + C(q, q') + g(q) + K (q − γ) + f_q(q') = 0,
//                   J γ'' + B γ' + f_γ(γ') + K (γ − q) = τ,
// servo [S 10], [T 92], with gravity compensated from the nominal model (ĝ, K̂):
//                   τ = K* (γ_d − γ) + B* (q_d' − γ') + ĝ(q_d) + u(t),
//                   γ_d = q_d + K̂⁻¹ ĝ(q_d)   (the rotor angle that holds the link at q_d),
// reference [S 12]: q_d = λ (1 − s) + ν s, s = 3(t/T)² − 2(t/T)³ (t ≤ T), 1 after,
// feedforward [T 88]: u(t) from B-spline weights U (src/numerics/bspline.h), one program per
//                   drive, 0 for t ≥ T,
// output [T 89]:    Y = stack over t_1 = T … t_L = Tf of [q − ν; (q − γ) − δ_ν], where
//                   δ_ν = −K̂⁻¹ ĝ(ν) is the nominal spring deflection at rest at the goal
//                   (0 without gravity): Y = 0 means at the goal and at rest.
// Without gravity in the plane of motion (a horizontal arm: the papers') ĝ = 0, γ_d = q_d
// and every line above is the papers'. The nominal model is the plant's own model.
//
// Task parameters [T 94, 95], SPEC §10 (N links):
//   horizontal (the shoulder is cyclic):  p = [q2 … qN at 0, q2 … qN at T, q1(T) − q1(0)],
//                                         q1(0) = 0 (2N − 1 parameters; the papers' for N = 2),
//   vertical (gravity acts):              p = [q1 … qN at 0, q1 … qN at T] (2N),
// optionally followed by the tip payload μ. The box: every relative joint in [π/4, 3π/4],
// the shoulder's increment in [−π/2, π/2], an absolute shoulder angle (vertical) in
// [−π/4, π/4] (the link within 45° of the horizontal, where gravity loads it most).
//
// Integration: the servo is evaluated at every integrator stage (mjcb_control) from
// that stage's time and state, and the fixed step divides both the knot spacing T/n
// and the sample spacing (Tf − T)/(L − 1), so steps land on every knot and sample
// instant. The control callback is one global pointer; the per-instance servo travels
// in a thread-local context set for the duration of a Run(), so instances on
// different threads never share state. With gravity, ĝ(q_d(t)) is computed once per run
// at every stage time of [0, T] (the half steps) and after T once.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "src/io/json_util.h"
#include "src/numerics/bspline.h"
#include "src/plants/arm_model.h"
#include "src/plants/arm_options.h"
#include "src/plants/arm_structure.h"
#include "src/plants/mujoco_util.h"
#include "src/plants/plant.h"

namespace taskff {

class ArmPlant final : public Plant {
 public:
  /// Loads the model and applies the options. Throws ArmOptionError for an option that
  /// does not fit the model, std::invalid_argument for bad options or a model that is not
  /// an arm (naming what is missing), std::runtime_error for a missing or broken file.
  explicit ArmPlant(const ArmOptions& options = ArmOptions());
  /// The plant registry's builder: reads the ArmOptions keys of a scene's plant object
  /// (a per-joint option is a number for every joint or one per joint) and builds the
  /// arm; a model file that does not load, or is not an arm, fails as option "model_path".
  static std::unique_ptr<Plant> FromOptions(OptionReader* reader, const Json& object);
  /// The plant object of the nominal arm of a plant object (NominalArmOptions, arm_model.h):
  /// the same model file, servo and numerics without the noise and the real arm's values.
  static Json NominalOptions(const Json& plant);
  ArmPlant(const ArmPlant& other);
  ArmPlant& operator=(const ArmPlant&) = delete;

  std::string name() const override { return "arm"; }
  int nu() const override { return basis_.size(); }
  /// L · (2N + gears + flexible links): Y's sample is [θ − ν; spring deflections] (SPEC §11).
  int ny() const override {
    return (2 * links() + arm_.gears() + arm_.flexes()) * options_.samples;
  }
  const TaskBox& task_box() const override { return box_; }
  std::unique_ptr<Plant> Clone() const override;
  Json parameters() const override;
  /// The arm with any settable value of the table (arm_parameters.h) replaced: an array of
  /// one per joint, or one number for all; the servo's nominal values stay the model file's.
  std::unique_ptr<Plant> WithParameters(const Json& values) const override;
  /// The rows of the table marked identifiable (the payload where the model has its body).
  std::vector<IdentifiableValue> identifiable() const override;
  /// theta1 … thetaN, spring1 … springN, gearspring<i> and flex<i> where it has them.
  std::vector<std::string> y_channels() const override;

  const ArmOptions& options() const { return options_; }
  const ArmStructure& structure() const { return arm_; }
  const ArmParameters& physical() const { return params_; }
  int links() const { return arm_.links; }
  bool gravity() const { return arm_.gravity; }
  const FeedforwardBasis& basis() const { return basis_; }
  const std::vector<double>& kp() const { return kp_; }  // K* per joint
  /// The model runs use: shared by every clone (const), or this plant's own copy when the
  /// payload is a task parameter (each run sets its mass).
  const mjModel& model() const { return *Model(); }
  double timestep() const { return timestep_; }
  int steps() const { return steps_; }
  /// Integrator steps at which Y is sampled (1-based step counts).
  const std::vector<int>& sample_steps() const { return sample_steps_; }

  /// The start λ and the goal ν (N joint angles) of task p.
  Eigen::VectorXd Start(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  Eigen::VectorXd Goal(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// The nominal gravity torques ĝ(q) on the links (0 for a horizontal arm).
  Eigen::VectorXd GravityTorque(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// The test motion: the papers' λ = [0°, 60°], ν = [70°, 105°] → p = [60°, 105°, 70°]
  /// for two links; for N, every relative joint 60° → 105° and the shoulder 0° → 70°
  /// (vertical: −20° → 25°); the payload appended when it is a task parameter.
  Eigen::VectorXd TestMotion() const;

  /// The "bare stepping" baseline of the speed targets: seconds for a plain mj_step
  /// loop of steps() steps on this model with data of its own, with no servo active, from
  /// the test motion's start and constant drive torques (so the trigonometry sees real
  /// angles; libm has fast paths for exactly zero). The data is made outside the timing.
  double TimeBareStepping() const;

  std::optional<Eigen::VectorXd> test_motion() const override { return TestMotion(); }
  std::optional<double> motion_time() const override { return options_.motion_time; }
  std::optional<double> TimeBareSteppingTask() const override { return TimeBareStepping(); }

 private:
  struct Servo;   // the per-run servo context read by the control callback
  class Tangent;  // the tangent equations' pass over a run (arm_tangent.cc)
  ArmPlant(const ArmOptions& options, ArmModel built);
  bool delayed() const { return params_.at(ArmValue::kDelay) > 0; }
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record,
                TaskResult* result) override;
  /// Each perturbed run begins at the first knot its weight acts after (Plant::Jacobian);
  /// kTangent solves the tangent equations where HasTangent(), else forward differences.
  double DoJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                    const Eigen::Ref<const Eigen::VectorXd>& u,
                    const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                    Differences differences, Eigen::MatrixXd* jacobian) override;
  /// Whether DoJacobian can solve the tangent equations (no delay, hinges, no activations).
  bool HasTangent() const;
  /// ∂Y/∂U by the tangent equations along the run at U (arm_tangent.cc); its cost in runs.
  double TangentJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                         const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::MatrixXd* jacobian);
  void Prepare(const Eigen::Ref<const Eigen::VectorXd>& p, const double* u, Servo* servo,
               double* deflection);
  /// Steps from first_step (the state in data_) to Tf, filling Y's samples after it; saves
  /// the state at every knot of [0, T) into *span_states if not null.
  /// at_step, if given, is called at every step's state from first_step on, after the torque
  /// commanded there (the tangent pass linearizes there).
  void Integrate(Servo* servo, int first_step, const double* deflection, Trajectory* record,
                 TaskResult* result, std::vector<double>* span_states,
                 const std::function<void(int)>& at_step = nullptr);
  void Command(Servo* servo, int k) const;
  void StartRecord(Servo* servo, Trajectory* record) const;
  void AppendRow(const Servo& servo, double t, Trajectory* record) const;
  void Sample(const Servo& servo, const double* deflection, double* y) const;
  void SaveState(std::vector<double>* out) const;
  void RestoreState(const double* in);
  int StateSize() const;
  const mjModel* Model() const { return payload_model_ ? payload_model_.get() : model_.get(); }
  void SetInitialState(const double* lambda, const double* gamma);
  void GravityTable(Servo* servo) const;
  std::string CheckDiverged() const;

  ArmOptions options_;
  ArmStructure arm_;
  ArmParameters params_;         // what the plant runs with (the file's, and the overrides)
  std::vector<double> kp_, kd_;  // K*, B* per joint
  FeedforwardBasis basis_;
  TaskBox box_;
  std::vector<double> nominal_stiffness_;  // K̂: the model file's, for the servo's γ_d
  bool extra_forces_ = false;              // Coulomb friction or stiffening to apply
  // The model and the per-run data: the model is read, never written, while running, so
  // that clones share it across threads and a clone copies only its mjData (and, with the
  // payload a task parameter, its own model, whose payload mass each run sets).
  std::shared_ptr<const mjModel> model_;
  std::shared_ptr<const mjModel> nominal_model_;  // the file's (ĝ), a vertical arm only
  MjModelPtr payload_model_;
  MjDataPtr data_;
  MjDataPtr gravity_data_;  // scratch for ĝ on the nominal model (a vertical arm only)
  double timestep_ = 0;
  int steps_ = 0;
  int motion_steps_ = 0;  // steps of [0, T]
  std::vector<int> sample_steps_;
  // The last run's states at the knots of [0, T), for a Jacobian at its p and U (not copied).
  struct SpanStates {
    Eigen::VectorXd p, u;
    std::vector<double> states;
    std::vector<double> commanded;  // the torques commanded at every step (with a delay)
    bool valid = false;
  } span_states_;
};

}  // namespace taskff
