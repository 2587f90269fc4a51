#include "src/numerics/task_box.h"

#include <sstream>
#include <stdexcept>

namespace taskff {

TaskBox::TaskBox(Eigen::VectorXd lower, Eigen::VectorXd upper, std::vector<std::string> names)
    : lower_(std::move(lower)), upper_(std::move(upper)), names_(std::move(names)) {
  if (lower_.size() != upper_.size() || static_cast<Eigen::Index>(names_.size()) != lower_.size()) {
    throw std::invalid_argument("TaskBox: lower, upper and names must have the same size");
  }
  if (dim() >= 2) chain_ = {{0, 1}};
  for (int i = 0; i < dim(); ++i) {
    if (!(lower_[i] <= upper_[i])) {
      std::ostringstream os;
      os << "TaskBox: " << names_[i] << ": lower bound " << lower_[i]
         << " is not below upper bound " << upper_[i];
      throw std::invalid_argument(os.str());
    }
  }
}

TaskBox TaskBox::Numbered(Eigen::VectorXd lower, Eigen::VectorXd upper) {
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < lower.size(); ++i) names.push_back("p" + std::to_string(i + 1));
  return TaskBox(std::move(lower), std::move(upper), std::move(names));
}

bool TaskBox::Contains(const Eigen::Ref<const Eigen::VectorXd>& p, double tol) const {
  return Violation(p, tol).empty();
}

std::string TaskBox::Violation(const Eigen::Ref<const Eigen::VectorXd>& p, double tol) const {
  std::ostringstream os;
  if (p.size() != lower_.size()) {
    os << "task parameter vector has " << p.size() << " components, expected " << dim();
    return os.str();
  }
  os.precision(17);
  for (int i = 0; i < dim(); ++i) {
    if (!(p[i] >= lower_[i] - tol && p[i] <= upper_[i] + tol)) {  // also catches NaN
      os << "task parameter " << names_[i] << " = " << p[i] << " is outside the task box ["
         << lower_[i] << ", " << upper_[i] << "]";
      return os.str();
    }
  }
  return {};
}

Eigen::VectorXd TaskBox::FromUnit(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  return lower_ + (upper_ - lower_).cwiseProduct(z);
}

}  // namespace taskff
