// The plants layer (src/plants/, taskff_plants): this interface, the MuJoCo arm and the
// analytic plant, their registry, trajectories, and offline Levenberg–Marquardt on a
// plant; above numerics and io.
//
// The plant interface: "given U and p, run the task, return Y" ([S 1], [T 1–3]).
//
// A plant maps task parameters p ∈ R^Np (inside its task box) and a feedforward
// program U ∈ R^NU to the measured motion error Y ∈ R^NY. Learners see only this
// map. Run() validates its input once for every plant; a concrete plant implements
// Simulate(). Plants are cheap to Clone(), so that each worker thread owns one.
//
// Three tiers of failure:
// - bad input (wrong sizes, non-finite U, p outside the box): std::invalid_argument
//   with the offending value in the message;
// - a task that fails (the simulation diverged): TaskResult::status == kDiverged,
//   with the reason; Y is then all NaN, never a plausible number;
// - a broken invariant inside taskff: std::logic_error.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/io/enum_names.h"
#include "src/io/json_util.h"
#include "src/numerics/random.h"
#include "src/numerics/task_box.h"
#include "src/plants/trajectory.h"

namespace taskff {

enum class TaskStatus {
  kOk,        // Y measured
  kDiverged,  // simulation failed (MuJoCo warning or non-finite state); Y is NaN
};
inline constexpr EnumName<TaskStatus> kTaskStatusNames[] = {{TaskStatus::kOk, "ok"},
                                                            {TaskStatus::kDiverged, "diverged"}};
const char* ToString(TaskStatus status);

struct TaskResult {
  TaskStatus status = TaskStatus::kOk;
  Eigen::VectorXd y;       // NY, the motion error; NaN when diverged
  std::string message;     // why the task failed, empty when ok
  bool saturated = false;  // a drive's limit clipped the torque (the arm's; else false)
  bool ok() const { return status == TaskStatus::kOk; }
};

/// A physical value of a plant that WithParameters sets and an identification may fit
/// (identification.h): named as parameters() names it (a number, or an array of one per
/// joint).
struct IdentifiableValue {
  std::string name;
  bool may_be_zero = false;  // ≥ 0 (a damping, a friction, a payload); else positive
  double scale = 1;          // a typical size: the scale of a value that starts at 0, and
                             // of its prior (identification.h)
  double upper = std::numeric_limits<double>::infinity();  // the most it may be (a delay's)
};

/// How a Jacobian ∂Y/∂U is made: forward, from Y(U) and NU perturbed runs; central, from
/// 2·NU; tangent, by the plant's linearized dynamics along the run at U, where it has them
/// (the arm without a delay: arm_tangent.cc), else as forward.
enum class Differences { kForward, kCentral, kTangent };
inline constexpr EnumName<Differences> kDifferencesNames[] = {{Differences::kForward, "forward"},
                                                              {Differences::kCentral, "central"},
                                                              {Differences::kTangent, "tangent"}};

class Plant {
 public:
  virtual ~Plant() = default;

  virtual std::string name() const = 0;
  virtual int nu() const = 0;
  virtual int ny() const = 0;
  int np() const { return task_box().dim(); }
  virtual const TaskBox& task_box() const = 0;

  /// Runs the task p with feedforward U and returns the measured Y (with measurement
  /// noise if enabled). record: if not null, receives the trajectory.
  /// Throws std::invalid_argument on bad input (see the header comment).
  TaskResult Run(const Eigen::Ref<const Eigen::VectorXd>& p,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record = nullptr);
  /// Run() in two halves, so that runs simulated on other threads (on noise-free clones)
  /// can take their noise from this plant's stream in order: Run(p, U) is exactly
  /// RunWithoutNoise(p, U) followed by AddMeasurementNoise on its result.
  TaskResult RunWithoutNoise(const Eigen::Ref<const Eigen::VectorXd>& p,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             Trajectory* record = nullptr);
  /// Adds this plant's measurement noise to a successful result (none if disabled); a noise
  /// so large that ‖Y‖ overflows makes the task diverged.
  void AddMeasurementNoise(TaskResult* result);

  /// ∂Y/∂U at (p, U) by differences of `step` in each component of U into *jacobian
  /// (NY × NU): forward, column i = (Y(U + step·e_i) − y) / step with y = Y(U) as measured;
  /// central, (Y(U + step·e_i) − Y(U − step·e_i)) / (2·step), y unused (may be empty). The
  /// same numbers as those runs of Run(), which a plant may compute with less simulation
  /// (the arm: a perturbed run begins at the knot where its weight begins to act, from the
  /// state the run at U reached there). Returns the simulation it took, in runs (a run
  /// begun at a knot counts as the fraction of the steps it takes). Throws
  /// std::invalid_argument on bad input (as Run), std::runtime_error naming the component if
  /// a perturbed run diverges.
  double Jacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                  const Eigen::Ref<const Eigen::VectorXd>& u,
                  const Eigen::Ref<const Eigen::VectorXd>& y, double step, Differences differences,
                  Eigen::MatrixXd* jacobian);

  /// A deep copy, including the noise stream's state.
  virtual std::unique_ptr<Plant> Clone() const = 0;

  // Capabilities a plant may offer: the experiment and the program ask, never cast.
  /// A test motion to record and draw (the arm's is the papers' Figs. 6–8), if any.
  virtual std::optional<Eigen::VectorXd> test_motion() const { return std::nullopt; }
  /// The duration T of a commanded motion (the reference's and the feedforward's), if the
  /// plant has one: plots mark it.
  virtual std::optional<double> motion_time() const { return std::nullopt; }
  /// Seconds of one task's bare stepping (the simulation alone, no servo, no learner),
  /// the unit of the speed targets, if the plant can measure it.
  virtual std::optional<double> TimeBareSteppingTask() const { return std::nullopt; }
  /// The physical values the plant runs with (the arm's: every per-joint value, from its
  /// model file and the scene's overrides), for the run's summary; null if it has none.
  virtual Json parameters() const { return Json(); }
  /// The same plant with some of its physical values replaced, named as parameters()
  /// names them (the arm's: the settable rows of its table, arm_parameters.h, an array of
  /// one per joint or a number): a model's variant for identification. Throws
  /// std::invalid_argument naming a value the plant cannot set, or a bad one.
  virtual std::unique_ptr<Plant> WithParameters(const Json& values) const;
  /// The values an identification may fit (none by default).
  virtual std::vector<IdentifiableValue> identifiable() const { return {}; }
  /// The names of one output sample's entries, Y being the stack of samples of them (the
  /// arm's: theta1 … thetaN, spring1 …, then gearspring<i>, flex<i>: SPEC §11); empty: Y's
  /// entries are not named.
  virtual std::vector<std::string> y_channels() const { return {}; }

  /// Tasks outside the box are an error unless extrapolation is allowed.
  void set_allow_extrapolation(bool allow) { allow_extrapolation_ = allow; }
  bool allow_extrapolation() const { return allow_extrapolation_; }

  /// Adds N(0, stddev²) to every component of Y, from a stream seeded with `seed`.
  /// stddev = 0 disables the noise.
  void SetMeasurementNoise(double stddev, std::uint64_t seed);
  double noise_stddev() const { return noise_stddev_; }
  /// The noise stream's state, so that an interrupted run resumes with the same noise.
  Rng::State noise_state() const { return noise_rng_.state(); }
  void set_noise_state(const Rng::State& state) { noise_rng_.set_state(state); }

 protected:
  Plant() = default;
  Plant(const Plant&) = default;
  Plant& operator=(const Plant&) = default;

  /// The noise-free simulation; p and U are already validated. Must fill result->y
  /// (NY) or set status kDiverged.
  virtual void Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                        const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record,
                        TaskResult* result) = 0;
  /// Jacobian() with its input checked; the default makes NU (forward) or 2·NU (central)
  /// runs of Run(). Called only without measurement noise on this plant (with it, the
  /// default is used: every run draws its noise).
  virtual double DoJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                            const Eigen::Ref<const Eigen::VectorXd>& u,
                            const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                            Differences differences, Eigen::MatrixXd* jacobian);
  /// Checks p (its size, finiteness, and the box unless extrapolation is allowed) and U.
  void CheckTask(const Eigen::Ref<const Eigen::VectorXd>& p,
                 const Eigen::Ref<const Eigen::VectorXd>& u) const;

 private:
  double DefaultJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                         Differences differences, Eigen::MatrixXd* jacobian);

  bool allow_extrapolation_ = false;
  double noise_stddev_ = 0.0;
  Rng noise_rng_{0};
};

/// The time of one task at the bare-stepping cost, the median of five measurements, where
/// the plant can measure it (the arm); nullopt otherwise. The unit of the speed targets.
std::optional<double> BareSteppingTask(const Plant& plant);

/// Runs fn(plant, i) for every i in [0, count) on `threads` clones of the model, each i once
/// (ParallelFor, src/io/parallel.h: its progress line and its refusal naming the first failed
/// i).
void ForEachTaskParallel(const Plant& model, int count, int threads, const std::string& label,
                         const std::function<void(Plant*, int)>& fn);

/// Checks a vector's size and finiteness; throws std::invalid_argument naming `what`.
void CheckVector(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Index expected,
                 const std::string& what);

}  // namespace taskff
