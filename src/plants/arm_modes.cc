#include "src/plants/arm_modes.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace taskff {

std::vector<double> ModalPeriods(const ArmPlant& plant, double elbow) {
  Eigen::VectorXd q = Eigen::VectorXd::Constant(plant.links(), elbow);
  q[0] = 0.0;
  return ModalPeriods(plant, q);
}

std::vector<double> ModalPeriods(const ArmPlant& plant,
                                 const Eigen::Ref<const Eigen::VectorXd>& q_links) {
  const ArmStructure& arm_ = plant.structure();
  const int links = plant.links();
  const mjModel* m = &plant.model();
  MjDataPtr d(mj_makeData(m));
  const int nv = m->nv;
  const Eigen::VectorXd g0 = plant.GravityTorque(q_links);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m->nq);
  for (int i = 0; i < links; ++i) {
    q0[arm_.qadr[i]] = q_links[i];
    q0[arm_.gadr[i]] = q_links[i] + g0[i] / plant.physical().at(ArmValue::kStiffness, i);
    if (arm_.gearadr[i] >= 0) q0[arm_.gearadr[i]] = q0[arm_.gadr[i]];  // flex: 0  // at rest
  }
  // Generalized force at rest for configuration q: springs (passive), gravity and the
  // servo holding the drives at their reference (ctrl = K* (γ0 − γ) + ĝ).
  auto force = [&](const Eigen::VectorXd& q) {
    mj_resetData(m, d.get());
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = q[i];
    for (int i = 0; i < links; ++i) {
      d->ctrl[arm_.actuator[i]] = plant.kp()[i] * (q0[arm_.gadr[i]] - q[arm_.gadr[i]]) + g0[i];
    }
    mj_forward(m, d.get());
    Eigen::VectorXd f(nv);
    for (int i = 0; i < nv; ++i) f[i] = d->qfrc_passive[i] + d->qfrc_actuator[i] - d->qfrc_bias[i];
    return f;
  };
  mj_resetData(m, d.get());
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = q0[i];
  mj_forward(m, d.get());
  Eigen::MatrixXd mass(nv, nv);
  mj_fullM(m, mass.data(), d->qM);  // symmetric, so row/column order does not matter
  Eigen::MatrixXd stiffness(nv, nv);
  const double eps = 1e-6;
  for (int j = 0; j < nv; ++j) {  // hinge joints: qpos and dof indices coincide
    Eigen::VectorXd qp = q0, qm = q0;
    qp[j] += eps;
    qm[j] -= eps;
    stiffness.col(j) = -(force(qp) - force(qm)) / (2 * eps);
  }
  const Eigen::MatrixXd k_sym = 0.5 * (stiffness + stiffness.transpose());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k_sym, mass);
  std::vector<double> periods;
  for (int i = 0; i < nv; ++i) {
    const double w2 = solver.eigenvalues()[i];
    periods.push_back(w2 > 0 ? 2 * M_PI / std::sqrt(w2) : INFINITY);
  }
  std::sort(periods.rbegin(), periods.rend());
  return periods;
}

}  // namespace taskff
