// The box of admissible task parameters p: lower ≤ p ≤ upper, componentwise.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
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

  /// How a chained sequence links its tasks (each starts where the previous one ended):
  /// pairs (a, b), component a of a task being component b of the task before. By default
  /// (0, 1) for a box of two or more components (the papers' arm: the elbow's start is
  /// the previous goal); a plant sets its own (an arm of N links: every joint's).
  const std::vector<std::pair<int, int>>& chain() const { return chain_; }
  void set_chain(std::vector<std::pair<int, int>> chain) { chain_ = std::move(chain); }

 private:
  Eigen::VectorXd lower_;  // dim
  Eigen::VectorXd upper_;  // dim
  std::vector<std::string> names_;
  std::vector<std::pair<int, int>> chain_;
};

}  // namespace taskff
