#include "src/plants/analytic_plant.h"

#include <cmath>

namespace taskff {

std::unique_ptr<Plant> AnalyticPlant::FromOptions(OptionReader* /*reader*/,
                                                  const Json& /*object*/) {
  return std::make_unique<AnalyticPlant>();
}

AnalyticPlant::AnalyticPlant()
    : box_(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 1.0), {"p1", "p2"}) {}

std::unique_ptr<Plant> AnalyticPlant::Clone() const {
  return std::make_unique<AnalyticPlant>(*this);
}

double AnalyticPlant::Z(double p1, double p2) {
  return 0.5 * std::exp(p1) + std::cos(M_PI * p1) * std::sin(M_PI * p2);
}

double AnalyticPlant::G(double p2) { return -(1.0 - 0.5 * std::cos(M_PI * p2)); }

void AnalyticPlant::Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                             const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record,
                             TaskResult* result) {
  result->y[0] = Z(p[0], p[1]) + G(p[1]) * u[0];
  if (record != nullptr) {
    record->columns = {"p1", "p2", "u", "y"};
    record->values = {p[0], p[1], u[0], result->y[0]};
  }
}

}  // namespace taskff
