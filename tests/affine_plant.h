// Test helper: a plant exactly affine in U, Y = G(p) U + Z(p), with G and Z inside the
// span of an RBF network: G(p) = Σ_j G_j φ_j(p), Z(p) = Σ_j Z_j φ_j(p). Its optimum is
// known in closed form: U*(p) = −(ρI + GᵀG)⁻¹ GᵀZ.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "src/numerics/random.h"
#include "src/numerics/rbf.h"
#include "src/plants/plant.h"
#include "tests/test_util.h"

namespace taskff {
namespace testing_util {

class AffinePlant final : public Plant {
 public:
  AffinePlant(int nu, int ny, std::uint64_t seed, std::vector<int> nodes = {3, 3},
              double width = 0.75)
      : nu_(nu),
        ny_(ny),
        box_(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), {"p1", "p2"}),
        net_(box_, nodes, width) {
    Rng rng(seed);
    for (int j = 0; j < net_.size(); ++j) {
      Eigen::MatrixXd g(ny, nu);
      for (int i = 0; i < g.size(); ++i) g.data()[i] = rng.Uniform(-1, 1);
      g.topRows(nu) += 2.0 * Eigen::MatrixXd::Identity(nu, nu);  // well conditioned
      gj_.push_back(g);
      Eigen::VectorXd z(ny);
      for (int i = 0; i < ny; ++i) z[i] = rng.Uniform(-1, 1);
      zj_.push_back(z);
    }
  }
  std::string name() const override { return "affine"; }
  int nu() const override { return nu_; }
  int ny() const override { return ny_; }
  const TaskBox& task_box() const override { return box_; }
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<AffinePlant>(*this); }
  const RbfNetwork& network() const { return net_; }

  Eigen::MatrixXd G(const Eigen::VectorXd& p) const {
    const Eigen::VectorXd phi = net_.Regressor(p);
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(ny_, nu_);
    for (int j = 0; j < net_.size(); ++j) g += phi[j] * gj_[j];
    return g;
  }
  Eigen::VectorXd Z(const Eigen::VectorXd& p) const {
    const Eigen::VectorXd phi = net_.Regressor(p);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(ny_);
    for (int j = 0; j < net_.size(); ++j) z += phi[j] * zj_[j];
    return z;
  }
  Eigen::VectorXd Optimum(const Eigen::VectorXd& p, double rho) const {
    const Eigen::MatrixXd g = G(p);
    Eigen::MatrixXd a = g.transpose() * g;
    a.diagonal().array() += rho;
    return -a.ldlt().solve(g.transpose() * Z(p));
  }
  /// Perturbs every G_j by `scale` times a random matrix.
  void PerturbJacobian(double scale, std::uint64_t seed) {
    Rng rng(seed);
    for (Eigen::MatrixXd& g : gj_) {
      for (int i = 0; i < g.size(); ++i) g.data()[i] += scale * rng.Uniform(-1, 1);
    }
  }

 private:
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory*,
                TaskResult* result) override {
    result->y = G(p) * u + Z(p);
  }

  int nu_, ny_;
  TaskBox box_;
  RbfNetwork net_;
  std::vector<Eigen::MatrixXd> gj_;
  std::vector<Eigen::VectorXd> zj_;
};

}  // namespace testing_util
}  // namespace taskff
