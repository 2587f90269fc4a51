// The analytic illustrative plant of [T 83] (SPEC §2):
//   Y = 0.5 e^{p1} + cos(π p1) sin(π p2) − (1 − 0.5 cos(π p2)) U,
// scalar U and Y, p in the unit square. Affine in U with G(p) = −(1 − 0.5 cos π p2)
// and Z(p) = 0.5 e^{p1} + cos(π p1) sin(π p2), so the optimum is known in closed form.
#pragma once

#include "src/io/json_util.h"
#include "src/plants/plant.h"

namespace taskff {

class AnalyticPlant final : public Plant {
 public:
  AnalyticPlant();
  /// The plant registry's builder: the analytic plant has no options of its own.
  static std::unique_ptr<Plant> FromOptions(OptionReader* reader, const Json& object);

  std::string name() const override { return "analytic"; }
  int nu() const override { return 1; }
  int ny() const override { return 1; }
  const TaskBox& task_box() const override { return box_; }
  std::unique_ptr<Plant> Clone() const override;

  /// Z(p) = Y at U = 0.
  static double Z(double p1, double p2);
  /// G(p) = ∂Y/∂U.
  static double G(double p2);

 private:
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record,
                TaskResult* result) override;

  TaskBox box_;
};

}  // namespace taskff
