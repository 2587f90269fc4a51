#include "src/plants/plant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "src/io/parallel.h"

namespace taskff {

std::unique_ptr<Plant> Plant::WithParameters(const Json& /*values*/) const {
  throw std::invalid_argument("plant '" + name() + "' has no physical parameters to set");
}

const char* ToString(TaskStatus status) { return NameOf(status, kTaskStatusNames); }

void CheckVector(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Index expected,
                 const std::string& what) {
  if (v.size() != expected) {
    std::ostringstream os;
    os << what << ": expected " << expected << " values, got " << v.size();
    throw std::invalid_argument(os.str());
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      std::ostringstream os;
      os << what << "[" << i + 1 << "] = " << v[i] << " is not finite";
      throw std::invalid_argument(os.str());
    }
  }
}

void Plant::SetMeasurementNoise(double stddev, std::uint64_t seed) {
  if (!(stddev >= 0) || !std::isfinite(stddev)) {
    std::ostringstream os;
    os << "measurement noise stddev must be finite and ≥ 0, got " << stddev;
    throw std::invalid_argument(os.str());
  }
  noise_stddev_ = stddev;
  noise_rng_ = Rng(seed);
}

TaskResult Plant::Run(const Eigen::Ref<const Eigen::VectorXd>& p,
                      const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record) {
  TaskResult result = RunWithoutNoise(p, u, record);
  AddMeasurementNoise(&result);
  return result;
}

void Plant::CheckTask(const Eigen::Ref<const Eigen::VectorXd>& p,
                      const Eigen::Ref<const Eigen::VectorXd>& u) const {
  CheckVector(p, np(), name() + ": task parameters p");
  CheckVector(u, nu(), name() + ": feedforward U");
  if (!allow_extrapolation_) {
    const std::string violation = task_box().Violation(p);
    if (!violation.empty()) {
      throw std::invalid_argument(
          name() + ": " + violation +
          " (outside the task box; the plant option allow_extrapolation runs it anyway)");
    }
  }
}

TaskResult Plant::RunWithoutNoise(const Eigen::Ref<const Eigen::VectorXd>& p,
                                  const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record) {
  CheckTask(p, u);
  TaskResult result;
  result.y.resize(ny());
  Simulate(p, u, record, &result);
  if (result.ok()) {
    for (Eigen::Index i = 0; i < result.y.size(); ++i) {
      if (!std::isfinite(result.y[i])) {
        result.status = TaskStatus::kDiverged;
        result.message = "non-finite output Y";
        break;
      }
    }
  }
  if (!result.ok()) result.y.setConstant(std::numeric_limits<double>::quiet_NaN());
  return result;
}

double Plant::Jacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                       const Eigen::Ref<const Eigen::VectorXd>& u,
                       const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                       Differences differences, Eigen::MatrixXd* jacobian) {
  CheckTask(p, u);
  if (differences != Differences::kCentral) CheckVector(y, ny(), name() + ": Y at U");
  if (!(step > 0) || !std::isfinite(step)) {
    std::ostringstream os;
    os << name() << ": a Jacobian's difference step must be positive and finite, got " << step;
    throw std::invalid_argument(os.str());
  }
  jacobian->resize(ny(), nu());
  if (noise_stddev_ > 0) return DefaultJacobian(p, u, y, step, differences, jacobian);
  return DoJacobian(p, u, y, step, differences, jacobian);
}

double Plant::DoJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                         Differences differences, Eigen::MatrixXd* jacobian) {
  return DefaultJacobian(p, u, y, step, differences, jacobian);
}

double Plant::DefaultJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                              const Eigen::Ref<const Eigen::VectorXd>& u,
                              const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                              Differences differences, Eigen::MatrixXd* jacobian) {
  const bool central = differences == Differences::kCentral;
  Eigen::VectorXd up = u, um = u;
  for (int j = 0; j < nu(); ++j) {
    up[j] = u[j] + step;
    um[j] = u[j] - step;
    const TaskResult rp = Run(p, up);
    const TaskResult rm = central ? Run(p, um) : TaskResult();
    if (!rp.ok() || !rm.ok()) {
      throw std::runtime_error(name() + ": finite-difference Jacobian: the task perturbed in U[" +
                               std::to_string(j + 1) +
                               "] diverged: " + (rp.ok() ? rm.message : rp.message));
    }
    jacobian->col(j) =
        central ? Eigen::VectorXd((rp.y - rm.y) / (2 * step)) : Eigen::VectorXd((rp.y - y) / step);
    up[j] = um[j] = u[j];
  }
  return (central ? 2.0 : 1.0) * nu();
}

void Plant::AddMeasurementNoise(TaskResult* result) {
  if (!result->ok() || noise_stddev_ <= 0) return;
  for (Eigen::Index i = 0; i < result->y.size(); ++i)
    result->y[i] += noise_stddev_ * noise_rng_.Normal();
  if (!std::isfinite(result->y.squaredNorm())) {  // a noise so large that ‖Y‖ overflows
    result->status = TaskStatus::kDiverged;
    result->message =
        "the measured Y (with noise of stddev " + std::to_string(noise_stddev_) + ") is not finite";
    result->y.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
}

void ForEachTaskParallel(const Plant& model, int count, int threads, const std::string& label,
                         const std::function<void(Plant*, int)>& fn) {
  std::vector<std::unique_ptr<Plant>> clones;
  for (int t = 0; t < std::max(1, threads); ++t) clones.push_back(model.Clone());
  ParallelFor(count, threads, label, [&](int worker, int i) { fn(clones[worker].get(), i); });
}

std::optional<double> BareSteppingTask(const Plant& plant) {
  std::vector<double> t;
  for (int i = 0; i < 5; ++i) {
    const std::optional<double> s = plant.TimeBareSteppingTask();
    if (!s) return std::nullopt;
    t.push_back(*s);
  }
  std::sort(t.begin(), t.end());
  return t[2];
}

}  // namespace taskff
