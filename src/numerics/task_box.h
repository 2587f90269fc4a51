// The box of admissible task parameters p: lower ≤ p ≤ upper, componentwise.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace taskff {

class TaskBox {
 public:
  /// names: one per component, used in error messages ("p2 (elbow goal)").
  TaskBox(Eigen::VectorXd lower, Eigen::VectorXd upper, std::vector<std::string> names);
  /// The same with the components named p1, p2, ….
  static TaskBox Numbered(Eigen::VectorXd lower, Eigen::VectorXd upper);

  int dim() const { return static_cast<int>(lower_.size()); }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const std::string& name(int i) const { return names_[i]; }

  /// True if every component is inside [lower - tol, upper + tol].
  bool Contains(const Eigen::Ref<const Eigen::VectorXd>& p, double tol = 1e-12) const;
  /// Empty if p is inside, else a message naming the first component outside and
  /// its value and bounds.
  std::string Violation(const Eigen::Ref<const Eigen::VectorXd>& p, double tol = 1e-12) const;
  /// Maps unit-cube coordinates z ∈ [0, 1]^n to the box.
  Eigen::VectorXd FromUnit(const Eigen::Ref<const Eigen::VectorXd>& z) const;

 private:
  Eigen::VectorXd lower_;  // dim
  Eigen::VectorXd upper_;  // dim
  std::vector<std::string> names_;
};

}  // namespace taskff
