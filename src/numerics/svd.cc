#include "src/numerics/svd.h"

#include <Eigen/SVD>
#include <cmath>

namespace taskff {

Eigen::VectorXd SingularValues(const Eigen::MatrixXd& a) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
}

double ConditionNumber(const Eigen::MatrixXd& a) {
  const Eigen::VectorXd sv = SingularValues(a);
  return sv[sv.size() - 1] > 0 ? sv[0] / sv[sv.size() - 1] : INFINITY;
}

}  // namespace taskff
