// Singular values and the 2-norm condition number of a dense matrix (two-sided Jacobi
// SVD, Eigen::JacobiSVD: accurate also for the small singular values that the RBF
// matrices and ∂Y/∂U have). Compiled in one place: a Jacobi SVD takes seconds of compiler
// time per file that instantiates it, so the library and the tests call these.
#pragma once

#include <Eigen/Core>

namespace taskff {

/// The singular values of a, largest first.
Eigen::VectorXd SingularValues(const Eigen::MatrixXd& a);

/// σ_max / σ_min; infinity when σ_min = 0.
double ConditionNumber(const Eigen::MatrixXd& a);

}  // namespace taskff
