#include "src/plants/plant.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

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

TaskResult Plant::RunWithoutNoise(const Eigen::Ref<const Eigen::VectorXd>& p,
                                  const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record) {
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

}  // namespace taskff
