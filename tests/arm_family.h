// The arm family's test helpers: an MJCF writer for an elastic-joint arm of N links by the
// convention of src/plants/arm_structure.h (the model a user would write), and an
// independent reference integration of SPEC §10's equations for it, written here without
// MuJoCo: a planar chain of uniform rods, its mass matrix from the links' Jacobians, its
// Coriolis forces from the Christoffel symbols of that matrix (central differences), its
// gravity from the potential, a fixed-step RK4 with the servo at every stage.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace taskff {
namespace arm_family {

// An arm of N = mass.size() links, each a uniform rod along its x axis.
struct ArmSpec {
  std::vector<double> mass{1, 1}, length{1, 1};
  std::vector<double> stiffness{200, 200}, rotor_inertia{2, 2}, drive_damping{0, 0};
  std::vector<double> link_damping{0, 0};
  std::vector<double> link_friction{0, 0}, rotor_friction{0, 0};  // Coulomb (frictionloss)
  std::vector<double> link_armature;  // inertia on q<i> itself (its joint's armature; 0 if absent)
  std::vector<double> force_limit;    // the drives' forcerange ±this (none where 0 or absent)
  double payload = 0;                 // a point mass at the tip (a body "payload")
  bool vertical = false;  // hinge axes along -y, gravity (0 0 -9.81): moves in x-z, loaded
  bool payload_body = true;
  double gravity = 9.81;
  int links() const { return static_cast<int>(mass.size()); }
};

// The MJCF text of the arm (names by the convention: q<i>, gamma<i>, spring<i>, drive<i>).
// v[i], or 0 past its end (the friction fields of an ArmSpec of more links than two).
inline double ValueOr0(const std::vector<double>& v, std::size_t i) {
  return i < v.size() ? v[i] : 0.0;
}

inline std::string ArmXml(const ArmSpec& a) {
  const std::string axis = a.vertical ? "0 -1 0" : "0 0 1";
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"test_arm\">\n<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "<option integrator=\"RK4\" gravity=\"0 0 " << (a.vertical ? -a.gravity : 0.0)
    << "\"><flag contact=\"disable\"/></option>\n<worldbody>\n"
    << "<camera name=\"oblique\" pos=\"0.5 -6 2\" xyaxes=\"1 0 0 0 0.3 0.95\"/>\n"
    << "<camera name=\"top\" pos=\"0.5 0.5 8\" xyaxes=\"1 0 0 0 1 0\"/>\n";
  std::string close;
  double offset = 0;  // the body's position along its parent's x
  for (int i = 0; i < a.links(); ++i) {
    const std::string n = std::to_string(i + 1);
    const double l = a.length[i], m = a.mass[i], inertia = m * l * l / 12;
    x << "<body name=\"rotor" << n << "\" pos=\"" << offset << " 0 0\">"
      << "<joint name=\"gamma" << n << "\" type=\"hinge\" axis=\"" << axis << "\" armature=\""
      << a.rotor_inertia[i] << "\" damping=\"" << a.drive_damping[i] << "\" frictionloss=\""
      << ValueOr0(a.rotor_friction, static_cast<std::size_t>(i)) << "\"/>"
      << "<inertial pos=\"0 0 0\" mass=\"1e-9\" diaginertia=\"1e-12 1e-12 1e-12\"/>"
      << "<geom type=\"sphere\" size=\"0.1\"/></body>\n"
      << "<body name=\"link" << n << "\" pos=\"" << offset << " 0 0\">"
      << "<joint name=\"q" << n << "\" type=\"hinge\" axis=\"" << axis << "\" damping=\""
      << a.link_damping[i] << "\" frictionloss=\""
      << ValueOr0(a.link_friction, static_cast<std::size_t>(i)) << "\" armature=\""
      << ValueOr0(a.link_armature, static_cast<std::size_t>(i)) << "\"/>"
      << "<inertial pos=\"" << l / 2 << " 0 0\" mass=\"" << m << "\" diaginertia=\"1e-4 " << inertia
      << " " << inertia << "\"/>"
      << "<geom type=\"capsule\" fromto=\"0 0 0 " << l << " 0 0\" size=\"0.04\"/>\n";
    close += "</body>";
    offset = l;
  }
  if (a.payload_body) {
    x << "<body name=\"payload\" pos=\"" << offset << " 0 0\"><inertial pos=\"0 0 0\" mass=\""
      << a.payload << "\" diaginertia=\"0 0 0\"/><geom type=\"sphere\" size=\"0.05\"/></body>\n";
  }
  x << close << "\n</worldbody>\n<tendon>\n";
  for (int i = 0; i < a.links(); ++i) {
    const std::string n = std::to_string(i + 1);
    x << "<fixed name=\"spring" << n << "\" stiffness=\"" << a.stiffness[i]
      << "\" springlength=\"0\"><joint joint=\"q" << n << "\" coef=\"1\"/><joint joint=\"gamma" << n
      << "\" coef=\"-1\"/></fixed>\n";
  }
  x << "</tendon>\n<actuator>\n";
  for (int i = 0; i < a.links(); ++i) {
    const std::string n = std::to_string(i + 1);
    x << "<motor name=\"drive" << n << "\" joint=\"gamma" << n << "\" gear=\"1\"";
    if (ValueOr0(a.force_limit, static_cast<std::size_t>(i)) > 0) {
      const double f = a.force_limit[i];
      x << " forcelimited=\"true\" forcerange=\"" << -f << " " << f << "\"";
    }
    x << "/>\n";
  }
  x << "</actuator>\n</mujoco>\n";
  return x.str();
}

inline std::string WriteArm(const std::string& path, const ArmSpec& a) {
  std::ofstream(path) << ArmXml(a);
  return path;
}

// The reference integration of the arm (SPEC §10) with the servo of src/plants/arm_plant.h:
// τ = K*(γ_d − γ) + B*(q_d' − γ') + g(q_d) + u, γ_d = q_d + g(q_d)/K.
struct ReferenceChain {
  ArmSpec arm;
  double kp = 100, kd = 40;
  double friction_velocity = 0.01;  // Coulomb friction F tanh(v / this): sign(v), smoothed
  // What real arms have (SPEC §10), none by default:
  std::vector<double> stiffening;       // K3: the springs' K e + K3 e³
  std::vector<double> torque_limit;     // |τ| ≤ this
  double delay = 0;                     // τ applied = τ commanded this long before (s)
  std::vector<double> servo_stiffness;  // K̂ of the servo's γ_d (default: the arm's K)
  double T = 1.5, Tf = 2.0;
  int intervals = 7, samples = 14;

  int n() const { return arm.links(); }

  // Link i's COM (m_i at l_i/2) and the tip (the payload), and their Jacobians, in the
  // plane (x, y up) of absolute angles θ_i = q_1 + … + q_i.
  void Points(const Eigen::VectorXd& q, std::vector<Eigen::Vector2d>* pos,
              std::vector<Eigen::MatrixXd>* jac) const {
    pos->clear();
    jac->clear();
    Eigen::Vector2d base(0, 0);
    Eigen::MatrixXd base_jac = Eigen::MatrixXd::Zero(2, n());
    double theta = 0;
    for (int i = 0; i <= n(); ++i) {
      if (i == n()) {
        pos->push_back(base);  // the tip
        jac->push_back(base_jac);
        break;
      }
      theta += q[i];
      const Eigen::Vector2d dir(std::cos(theta), std::sin(theta)),
          perp(-std::sin(theta), std::cos(theta));
      Eigen::MatrixXd j = base_jac;
      for (int k = 0; k <= i; ++k) j.col(k) += arm.length[i] / 2 * perp;
      pos->push_back(base + arm.length[i] / 2 * dir);
      jac->push_back(j);
      for (int k = 0; k <= i; ++k) base_jac.col(k) += arm.length[i] * perp;
      base += arm.length[i] * dir;
    }
  }

  Eigen::MatrixXd Mass(const Eigen::VectorXd& q) const {
    std::vector<Eigen::Vector2d> pos;
    std::vector<Eigen::MatrixXd> jac;
    Points(q, &pos, &jac);
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n(), n());
    for (int i = 0; i < n(); ++i) {
      m += arm.mass[i] * jac[i].transpose() * jac[i];
      Eigen::RowVectorXd w = Eigen::RowVectorXd::Zero(n());
      w.head(i + 1).setOnes();  // the link's angular velocity θ_i'
      m += arm.mass[i] * arm.length[i] * arm.length[i] / 12 * w.transpose() * w;
    }
    m += arm.payload * jac[n()].transpose() * jac[n()];
    for (int i = 0; i < n(); ++i)
      m(i, i) += ValueOr0(arm.link_armature, static_cast<std::size_t>(i));
    return m;
  }

  Eigen::VectorXd Gravity(const Eigen::VectorXd& q) const {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n());
    if (!arm.vertical) return g;
    std::vector<Eigen::Vector2d> pos;
    std::vector<Eigen::MatrixXd> jac;
    Points(q, &pos, &jac);
    for (int i = 0; i <= n(); ++i) {
      const double m = i < n() ? arm.mass[i] : arm.payload;
      g += m * arm.gravity * jac[i].row(1).transpose();  // ∂(m g y)/∂q
    }
    return g;
  }

  // C(q, q')_k = Σ_ij (∂M_ki/∂q_j − ½ ∂M_ij/∂q_k) q'_i q'_j.
  Eigen::VectorXd Coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
    const double h = 1e-6;
    std::vector<Eigen::MatrixXd> dm(n());
    for (int j = 0; j < n(); ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      dm[j] = (Mass(qp) - Mass(qm)) / (2 * h);
    }
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n());
    for (int k = 0; k < n(); ++k)
      for (int i = 0; i < n(); ++i)
        for (int j = 0; j < n(); ++j) c[k] += (dm[j](k, i) - 0.5 * dm[k](i, j)) * qd[i] * qd[j];
    return c;
  }

  double Feedforward(const Eigen::VectorXd& u, double t, int span, int c) const {
    if (span < 0 || span >= intervals) return 0;
    const double dt = T / intervals, w = (t - span * dt) / dt;
    const double left = span == 0 ? 0.0 : u[n() * (span - 1) + c];
    const double right = span == intervals - 1 ? 0.0 : u[n() * span + c];
    return (1 - w) * left + w * right;
  }

  // The servo's commanded τ at time t for the state x = [q, q', γ, γ'].
  Eigen::VectorXd Commanded(const Eigen::VectorXd& x, double t, double t_mid,
                            const Eigen::VectorXd& u, const Eigen::VectorXd& lambda,
                            const Eigen::VectorXd& nu) const {
    const int N = n();
    double s = 1, sd = 0;
    if (t_mid < T) {
      const double r = t / T;
      s = 3 * r * r - 2 * r * r * r;
      sd = (6 * r - 6 * r * r) / T;
    }
    const Eigen::VectorXd qref = lambda + (nu - lambda) * s, qref_d = (nu - lambda) * sd;
    const Eigen::VectorXd hold = Gravity(qref);
    const int span = t_mid < T ? static_cast<int>(t_mid / (T / intervals)) : intervals;
    Eigen::VectorXd tau(N);
    for (int i = 0; i < N; ++i) {
      const double gamma_ref = qref[i] + hold[i] / ServoStiffness(i);
      tau[i] = kp * (gamma_ref - x[2 * N + i]) + kd * (qref_d[i] - x[3 * N + i]) + hold[i] +
               Feedforward(u, t, span, i);
    }
    return tau;
  }

  double ServoStiffness(int i) const {
    return servo_stiffness.empty() ? arm.stiffness[i] : servo_stiffness[i];
  }

  // x' for the applied drive torques tau (already delayed and saturated).
  Eigen::VectorXd Derivative(const Eigen::VectorXd& x, const Eigen::VectorXd& tau) const {
    const int N = n();
    const Eigen::VectorXd q = x.segment(0, N), qd = x.segment(N, N), g = x.segment(2 * N, N),
                          gd = x.segment(3 * N, N);
    Eigen::VectorXd spring(N), coulomb(N);
    for (int i = 0; i < N; ++i) {
      const double e = q[i] - g[i];
      spring[i] = arm.stiffness[i] * e + (stiffening.empty() ? 0.0 : stiffening[i] * e * e * e);
      coulomb[i] = ValueOr0(arm.link_friction, static_cast<std::size_t>(i)) *
                       std::tanh(qd[i] / friction_velocity) +
                   arm.link_damping[i] * qd[i];
    }
    Eigen::VectorXd dx(4 * N);
    dx.segment(0, N) = qd;
    dx.segment(N, N) = Mass(q).ldlt().solve(-Coriolis(q, qd) - Gravity(q) - spring - coulomb);
    dx.segment(2 * N, N) = gd;
    for (int i = 0; i < N; ++i) {
      dx[3 * N + i] = (tau[i] - arm.drive_damping[i] * gd[i] -
                       ValueOr0(arm.rotor_friction, static_cast<std::size_t>(i)) *
                           std::tanh(gd[i] / friction_velocity) +
                       spring[i]) /
                      arm.rotor_inertia[i];
    }
    return dx;
  }

  // Y of the task from λ to ν with `steps_per_unit` RK4 steps per 1/182 s. The applied
  // torque: the commanded one `delay` s before (linear between the steps; before t = 0 the
  // torque at rest), clamped to ±torque_limit.
  Eigen::VectorXd Run(const Eigen::VectorXd& lambda, const Eigen::VectorXd& nu,
                      const Eigen::VectorXd& u, int steps_per_unit) const {
    const int N = n();
    const double h = 1.0 / 182 / steps_per_unit;
    const int steps = static_cast<int>(std::lround(Tf / h));
    Eigen::VectorXd x = Eigen::VectorXd::Zero(4 * N);
    const Eigen::VectorXd g0 = Gravity(lambda), goal_hold = Gravity(nu);
    for (int i = 0; i < N; ++i) {
      x[i] = lambda[i];
      x[2 * N + i] = lambda[i] + g0[i] / ServoStiffness(i);
    }
    std::vector<Eigen::VectorXd> history;  // τ commanded at every step's start
    double t_mid = 0;
    const auto applied = [&](const Eigen::VectorXd& state, double t) {
      Eigen::VectorXd tau;
      if (delay > 0) {
        const double at = std::max(0.0, (t - delay) / h);
        const std::size_t j = std::min(static_cast<std::size_t>(at), history.size() - 1);
        const std::size_t next = std::min(j + 1, history.size() - 1);
        const double w = std::min(1.0, at - static_cast<double>(j));
        tau = (1 - w) * history[j] + w * history[next];
      } else {
        tau = Commanded(state, t, t_mid, u, lambda, nu);
      }
      for (int i = 0; i < N; ++i)
        if (!torque_limit.empty()) tau[i] = std::clamp(tau[i], -torque_limit[i], torque_limit[i]);
      return tau;
    };
    Eigen::VectorXd y(2 * N * samples);
    int sample = 0;
    const double sample_dt = (Tf - T) / (samples - 1);
    for (int k = 0; k < steps; ++k) {
      const double t = k * h;
      t_mid = t + 0.5 * h;
      if (delay > 0) history.push_back(Commanded(x, t, t_mid, u, lambda, nu));
      const Eigen::VectorXd k1 = Derivative(x, applied(x, t));
      const Eigen::VectorXd x2 = x + 0.5 * h * k1;
      const Eigen::VectorXd k2 = Derivative(x2, applied(x2, t + 0.5 * h));
      const Eigen::VectorXd x3 = x + 0.5 * h * k2;
      const Eigen::VectorXd k3 = Derivative(x3, applied(x3, t + 0.5 * h));
      const Eigen::VectorXd x4 = x + h * k3;
      const Eigen::VectorXd k4 = Derivative(x4, applied(x4, t + h));
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      if (sample < samples && std::abs((k + 1) * h - (T + sample * sample_dt)) < 0.25 * h) {
        for (int i = 0; i < N; ++i) {
          y[2 * N * sample + i] = x[i] - nu[i];
          y[2 * N * sample + N + i] = x[i] - x[2 * N + i] + goal_hold[i] / ServoStiffness(i);
        }
        ++sample;
      }
    }
    EXPECT_EQ(sample, samples);
    return y;
  }
};

}  // namespace arm_family
}  // namespace taskff
