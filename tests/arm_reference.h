// The arm test's independent reference: a fixed-step RK4 of the arm's 8-state ODE, written
// from SPEC §2 without MuJoCo, against which tests/arm_plant_test.cc checks the plant.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

namespace taskff {
namespace arm_plant_test {

// ---- Independent reference: fixed-step RK4 of the 8-state ODE ----------------------
// x = [q1, q2, q1', q2', γ1, γ2, γ1', γ2']. Links: uniform rods of mass 1 and length 1
// (COM 0.5, inertia 1/12), a point payload mu at the tip of link 2.
struct ReferenceArm {
  double K[2] = {200, 200};
  double J[2] = {2, 2};
  double B[2] = {0, 0};
  double kp[2] = {100, 100};
  double kd[2] = {40, 40};
  double mu = 0;
  double T = 1.5;
  double Tf = 2.0;
  int intervals = 7;  // first-order B-splines: hats at the interior knots
  int samples = 14;

  // Piecewise-linear feedforward through the knot values U (zero at 0 and T), using
  // the piece `span` (chosen from the step midpoint).
  void Feedforward(const Eigen::VectorXd& U, double t, int span, double u[2]) const {
    u[0] = u[1] = 0;
    if (span < 0 || span >= intervals) return;
    const double dt = T / intervals;
    const double w = (t - span * dt) / dt;  // 0 at the left knot, 1 at the right
    for (int c = 0; c < 2; ++c) {
      const double left = span == 0 ? 0.0 : U[2 * (span - 1) + c];
      const double right = span == intervals - 1 ? 0.0 : U[2 * span + c];
      u[c] = (1 - w) * left + w * right;
    }
  }

  Eigen::Matrix<double, 8, 1> Derivative(const Eigen::Matrix<double, 8, 1>& x, double t,
                                         double t_mid, const Eigen::VectorXd& U,
                                         const double lambda[2], const double nu[2]) const {
    const double c2 = std::cos(x[1]), s2 = std::sin(x[1]);
    const double a1 = 1.0 / 12 + 0.25 + 1.0 / 12 + 1.25 + 2 * mu;
    const double a2 = 0.5 + mu;
    const double a3 = 1.0 / 12 + 0.25 + mu;
    Eigen::Matrix2d M;
    M << a1 + 2 * a2 * c2, a3 + a2 * c2, a3 + a2 * c2, a3;
    const Eigen::Vector2d C(-a2 * s2 * (2 * x[2] * x[3] + x[3] * x[3]), a2 * s2 * x[2] * x[2]);
    const Eigen::Vector2d spring(K[0] * (x[0] - x[4]), K[1] * (x[1] - x[5]));
    const Eigen::Vector2d qdd = M.ldlt().solve(-C - spring);
    double s = 1, sd = 0;
    if (t_mid < T) {
      const double r = t / T;
      s = 3 * r * r - 2 * r * r * r;
      sd = (6 * r - 6 * r * r) / T;
    }
    double u[2];
    Feedforward(U, t, t_mid < T ? static_cast<int>(t_mid / (T / intervals)) : intervals, u);
    Eigen::Matrix<double, 8, 1> dx;
    dx[0] = x[2];
    dx[1] = x[3];
    dx[2] = qdd[0];
    dx[3] = qdd[1];
    dx[4] = x[6];
    dx[5] = x[7];
    for (int i = 0; i < 2; ++i) {
      const double qd = lambda[i] + (nu[i] - lambda[i]) * s;
      const double qd_dot = (nu[i] - lambda[i]) * sd;
      const double tau = kp[i] * (qd - x[4 + i]) + kd[i] * (qd_dot - x[6 + i]) + u[i];
      dx[6 + i] = (tau - B[i] * x[6 + i] - K[i] * (x[4 + i] - x[i])) / J[i];
    }
    return dx;
  }

  // Y for task p with `steps_per_unit` RK4 steps per 1/182 s (so steps land on the
  // knots T/7 and the samples 0.5/13).
  Eigen::VectorXd Run(const Eigen::VectorXd& p, const Eigen::VectorXd& U,
                      int steps_per_unit) const {
    const double lambda[2] = {0.0, p[0]};
    const double nu[2] = {p[2], p[1]};
    const double h = 1.0 / 182 / steps_per_unit;
    const int steps = static_cast<int>(std::lround(Tf / h));
    Eigen::Matrix<double, 8, 1> x = Eigen::Matrix<double, 8, 1>::Zero();
    x[0] = x[4] = lambda[0];
    x[1] = x[5] = lambda[1];
    Eigen::VectorXd Y(4 * samples);
    int sample = 0;
    const double sample_dt = (Tf - T) / (samples - 1);
    for (int k = 0; k < steps; ++k) {
      const double t = k * h;
      const double tm = t + 0.5 * h;
      const auto k1 = Derivative(x, t, tm, U, lambda, nu);
      const auto k2 = Derivative(x + 0.5 * h * k1, t + 0.5 * h, tm, U, lambda, nu);
      const auto k3 = Derivative(x + 0.5 * h * k2, t + 0.5 * h, tm, U, lambda, nu);
      const auto k4 = Derivative(x + h * k3, t + h, tm, U, lambda, nu);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      const double t_next = (k + 1) * h;
      if (sample < samples && std::abs(t_next - (T + sample * sample_dt)) < 0.25 * h) {
        Y[4 * sample + 0] = x[0] - nu[0];
        Y[4 * sample + 1] = x[1] - nu[1];
        Y[4 * sample + 2] = x[0] - x[4];
        Y[4 * sample + 3] = x[1] - x[5];
        ++sample;
      }
    }
    EXPECT_EQ(sample, samples);
    return Y;
  }
};

}  // namespace arm_plant_test
}  // namespace taskff
