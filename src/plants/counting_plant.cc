#include "src/plants/counting_plant.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace taskff {

namespace {
long long NanosecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() -
                                                              start)
      .count();
}
}  // namespace

CountingPlant::CountingPlant(std::unique_ptr<Plant> inner, std::shared_ptr<RunCounter> counter)
    : WrappedPlant(std::move(inner)), counter_(std::move(counter)) {
  if (!counter_) throw std::logic_error("CountingPlant: a plant and a counter");
}

std::unique_ptr<Plant> CountingPlant::Clone() const {
  auto clone = std::make_unique<CountingPlant>(inner().Clone(), counter_);
  clone->set_allow_extrapolation(allow_extrapolation());
  return clone;
}

std::unique_ptr<Plant> CountingPlant::WithParameters(const Json& values) const {
  auto variant = std::make_unique<CountingPlant>(inner().WithParameters(values), counter_);
  variant->set_allow_extrapolation(allow_extrapolation());
  return variant;
}

void CountingPlant::Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                             const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record,
                             TaskResult* result) {
  counter_->Add(1);
  const auto start = std::chrono::steady_clock::now();
  *result = inner().RunWithoutNoise(p, u, record);
  counter_->AddNanoseconds(NanosecondsSince(start));
}

double CountingPlant::DoJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                                 const Eigen::Ref<const Eigen::VectorXd>& u,
                                 const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                                 Differences differences, Eigen::MatrixXd* jacobian) {
  const auto start = std::chrono::steady_clock::now();
  double runs = 0;
  try {
    runs = inner().Jacobian(p, u, y, step, differences, jacobian);
  } catch (...) {
    counter_->AddNanoseconds(NanosecondsSince(start));
    throw;
  }
  counter_->Add(static_cast<long>(std::ceil(runs)));
  counter_->AddNanoseconds(NanosecondsSince(start));
  return runs;
}

}  // namespace taskff
