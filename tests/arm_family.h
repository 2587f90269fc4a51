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
  // Passive joints (SPEC §11), per link, none where 0 or absent: a hinge flex<i> at this
  // fraction of the link's length, with its spring and damper; a gear between rotor and link
  // of this inertia, with the motor-side spring (the arm-side is `stiffness`) and damping.
  std::vector<double> flex_at, flex_stiffness, flex_damping;
  std::vector<double> gear_inertia, gear_stiffness, gear_damping;
  std::vector<double> force_limit;  // the drives' forcerange ±this (none where 0 or absent)
  double payload = 0;               // a point mass at the tip (a body "payload")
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
  double offset = 0;                                  // the body's position along its parent's x
  const auto rod = [&](double mass, double length) {  // a uniform rod along x from 0
    x << "<inertial pos=\"" << length / 2 << " 0 0\" mass=\"" << mass << "\" diaginertia=\"1e-4 "
      << mass * length * length / 12 << " " << mass * length * length / 12 << "\"/>"
      << "<geom type=\"capsule\" fromto=\"0 0 0 " << length << " 0 0\" size=\"0.04\"/>\n";
  };
  for (int i = 0; i < a.links(); ++i) {
    const std::string n = std::to_string(i + 1);
    const std::size_t k = static_cast<std::size_t>(i);
    const double l = a.length[i], m = a.mass[i], at = ValueOr0(a.flex_at, k) * l;
    x << "<body name=\"rotor" << n << "\" pos=\"" << offset << " 0 0\">"
      << "<joint name=\"gamma" << n << "\" type=\"hinge\" axis=\"" << axis << "\" armature=\""
      << a.rotor_inertia[i] << "\" damping=\"" << a.drive_damping[i] << "\" frictionloss=\""
      << ValueOr0(a.rotor_friction, k) << "\"/>"
      << "<inertial pos=\"0 0 0\" mass=\"1e-9\" diaginertia=\"1e-12 1e-12 1e-12\"/>"
      << "<geom type=\"sphere\" size=\"0.1\"/></body>\n";
    if (ValueOr0(a.gear_inertia, k) > 0) {
      x << "<body name=\"gearbody" << n << "\" pos=\"" << offset << " 0 0\">"
        << "<joint name=\"gear" << n << "\" type=\"hinge\" axis=\"" << axis << "\" armature=\""
        << a.gear_inertia[k] << "\" damping=\"" << ValueOr0(a.gear_damping, k) << "\"/>"
        << "<inertial pos=\"0 0 0\" mass=\"1e-9\" diaginertia=\"1e-12 1e-12 1e-12\"/></body>\n";
    }
    x << "<body name=\"link" << n << "\" pos=\"" << offset << " 0 0\">"
      << "<joint name=\"q" << n << "\" type=\"hinge\" axis=\"" << axis << "\" damping=\""
      << a.link_damping[i] << "\" frictionloss=\"" << ValueOr0(a.link_friction, k)
      << "\" armature=\"" << ValueOr0(a.link_armature, k) << "\"/>";
    if (at > 0) {  // two rods: before the hinge and after it
      rod(m * at / l, at);
      x << "<body name=\"link" << n << "b\" pos=\"" << at << " 0 0\"><joint name=\"flex" << n
        << "\" type=\"hinge\" axis=\"" << axis << "\" stiffness=\"" << a.flex_stiffness[k]
        << "\" damping=\"" << ValueOr0(a.flex_damping, k) << "\"/>";
      rod(m * (l - at) / l, l - at);
      close += "</body>";
    } else {
      rod(m, l);
    }
    close += "</body>";
    offset = l - at;
  }
  if (a.payload_body) {
    x << "<body name=\"payload\" pos=\"" << offset << " 0 0\"><inertial pos=\"0 0 0\" mass=\""
      << a.payload << "\" diaginertia=\"0 0 0\"/><geom type=\"sphere\" size=\"0.05\"/></body>\n";
  }
  x << close << "\n</worldbody>\n<tendon>\n";
  for (int i = 0; i < a.links(); ++i) {
    const std::string n = std::to_string(i + 1);
    const bool gear = ValueOr0(a.gear_inertia, static_cast<std::size_t>(i)) > 0;
    x << "<fixed name=\"spring" << n << "\" stiffness=\"" << a.stiffness[i]
      << "\" springlength=\"0\"><joint joint=\"q" << n << "\" coef=\"1\"/><joint joint=\""
      << (gear ? "gear" : "gamma") << n << "\" coef=\"-1\"/></fixed>\n";
    if (gear) {
      x << "<fixed name=\"gearspring" << n << "\" stiffness=\"" << a.gear_stiffness[i]
        << "\" springlength=\"0\"><joint joint=\"gear" << n << "\" coef=\"1\"/><joint joint=\"gamma"
        << n << "\" coef=\"-1\"/></fixed>\n";
    }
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

  // The chain's coordinates c (SPEC §11): per link q_i, then flex_i where it has a hinge;
  // segment s of the chain begins at coordinate s (the rods before and after a hinge).
  struct Chain {
    std::vector<int> link, flex;       // link i's coordinates (flex: −1 where rigid)
    std::vector<double> length, mass;  // of each segment
    std::vector<int> gear;             // link i's gear index in [0, G), or −1
    int gears = 0;
    int size() const { return static_cast<int>(length.size()); }
  };
  Chain MakeChain() const {
    Chain c;
    for (int i = 0; i < n(); ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const double l = arm.length[i], at = ValueOr0(arm.flex_at, k) * l;
      c.link.push_back(c.size());
      c.length.push_back(at > 0 ? at : l);
      c.mass.push_back(arm.mass[i] * c.length.back() / l);
      c.flex.push_back(at > 0 ? c.size() : -1);
      if (at > 0) {
        c.length.push_back(l - at);
        c.mass.push_back(arm.mass[i] * (l - at) / l);
      }
      c.gear.push_back(ValueOr0(arm.gear_inertia, k) > 0 ? c.gears++ : -1);
    }
    return c;
  }

  // Each segment's COM (at its middle) and the tip (the payload), with their Jacobians in
  // the chain's coordinates, in the plane (x, y up) of absolute angles: a segment's angle is
  // the sum of the coordinates up to its own.
  void Points(const Chain& ch, const Eigen::VectorXd& c, std::vector<Eigen::Vector2d>* pos,
              std::vector<Eigen::MatrixXd>* jac) const {
    pos->clear();
    jac->clear();
    const int C = ch.size();
    Eigen::Vector2d base(0, 0);
    Eigen::MatrixXd base_jac = Eigen::MatrixXd::Zero(2, C);
    double theta = 0;
    for (int s = 0; s < C; ++s) {
      theta += c[s];
      const double l = ch.length[static_cast<std::size_t>(s)];
      const Eigen::Vector2d dir(std::cos(theta), std::sin(theta)),
          perp(-std::sin(theta), std::cos(theta));
      Eigen::MatrixXd j = base_jac;
      for (int k = 0; k <= s; ++k) j.col(k) += l / 2 * perp;
      pos->push_back(base + l / 2 * dir);
      jac->push_back(j);
      for (int k = 0; k <= s; ++k) base_jac.col(k) += l * perp;
      base += l * dir;
    }
    pos->push_back(base);  // the tip
    jac->push_back(base_jac);
  }

  Eigen::MatrixXd Mass(const Chain& ch, const Eigen::VectorXd& c) const {
    std::vector<Eigen::Vector2d> pos;
    std::vector<Eigen::MatrixXd> jac;
    Points(ch, c, &pos, &jac);
    const int C = ch.size();
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(C, C);
    for (int s = 0; s < C; ++s) {
      const double ms = ch.mass[static_cast<std::size_t>(s)],
                   l = ch.length[static_cast<std::size_t>(s)];
      m += ms * jac[s].transpose() * jac[s];
      Eigen::RowVectorXd w = Eigen::RowVectorXd::Zero(C);
      w.head(s + 1).setOnes();  // the segment's angular velocity
      m += ms * l * l / 12 * w.transpose() * w;
    }
    m += arm.payload * jac[C].transpose() * jac[C];
    for (int i = 0; i < n(); ++i) {
      const int q = ch.link[static_cast<std::size_t>(i)];
      m(q, q) += ValueOr0(arm.link_armature, static_cast<std::size_t>(i));
    }
    return m;
  }

  // The gravity forces on the chain's coordinates (a vertical arm has no passive joints).
  Eigen::VectorXd Gravity(const Chain& ch, const Eigen::VectorXd& c) const {
    const int C = ch.size();
    Eigen::VectorXd g = Eigen::VectorXd::Zero(C);
    if (!arm.vertical) return g;
    std::vector<Eigen::Vector2d> pos;
    std::vector<Eigen::MatrixXd> jac;
    Points(ch, c, &pos, &jac);
    for (int s = 0; s <= C; ++s) {
      const double m = s < C ? ch.mass[static_cast<std::size_t>(s)] : arm.payload;
      g += m * arm.gravity * jac[s].row(1).transpose();  // ∂(m g y)/∂c
    }
    return g;
  }

  // C(c, c')_k = Σ_ij (∂M_ki/∂c_j − ½ ∂M_ij/∂c_k) c'_i c'_j.
  Eigen::VectorXd Coriolis(const Chain& ch, const Eigen::VectorXd& c,
                           const Eigen::VectorXd& cd) const {
    const double h = 1e-6;
    const int C = ch.size();
    std::vector<Eigen::MatrixXd> dm(C);
    for (int j = 0; j < C; ++j) {
      Eigen::VectorXd cp = c, cm = c;
      cp[j] += h;
      cm[j] -= h;
      dm[j] = (Mass(ch, cp) - Mass(ch, cm)) / (2 * h);
    }
    Eigen::VectorXd f = Eigen::VectorXd::Zero(C);
    for (int k = 0; k < C; ++k)
      for (int i = 0; i < C; ++i)
        for (int j = 0; j < C; ++j) f[k] += (dm[j](k, i) - 0.5 * dm[k](i, j)) * cd[i] * cd[j];
    return f;
  }

  double Feedforward(const Eigen::VectorXd& u, double t, int span, int c) const {
    if (span < 0 || span >= intervals) return 0;
    const double dt = T / intervals, w = (t - span * dt) / dt;
    const double left = span == 0 ? 0.0 : u[n() * (span - 1) + c];
    const double right = span == intervals - 1 ? 0.0 : u[n() * span + c];
    return (1 - w) * left + w * right;
  }

  // The state x = [c (C), c' (C), γ (N), γ' (N), gear (G), gear' (G)].
  // The servo's commanded τ at time t for the state x.
  Eigen::VectorXd Commanded(const Chain& ch, const Eigen::VectorXd& x, double t, double t_mid,
                            const Eigen::VectorXd& u, const Eigen::VectorXd& lambda,
                            const Eigen::VectorXd& nu) const {
    const int N = n(), C = ch.size();
    double s = 1, sd = 0;
    if (t_mid < T) {
      const double r = t / T;
      s = 3 * r * r - 2 * r * r * r;
      sd = (6 * r - 6 * r * r) / T;
    }
    const Eigen::VectorXd qref = lambda + (nu - lambda) * s, qref_d = (nu - lambda) * sd;
    const Eigen::VectorXd hold = Gravity(ch, qref);  // C = N where gravity acts
    const int span = t_mid < T ? static_cast<int>(t_mid / (T / intervals)) : intervals;
    Eigen::VectorXd tau(N);
    for (int i = 0; i < N; ++i) {
      const double gamma_ref = qref[i] + hold[i] / ServoStiffness(i);
      tau[i] = kp * (gamma_ref - x[2 * C + i]) + kd * (qref_d[i] - x[2 * C + N + i]) + hold[i] +
               Feedforward(u, t, span, i);
    }
    return tau;
  }

  double ServoStiffness(int i) const {
    return servo_stiffness.empty() ? arm.stiffness[i] : servo_stiffness[i];
  }

  // x' for the applied drive torques tau (already delayed and saturated).
  Eigen::VectorXd Derivative(const Chain& ch, const Eigen::VectorXd& x,
                             const Eigen::VectorXd& tau) const {
    const int N = n(), C = ch.size(), G = ch.gears;
    const Eigen::VectorXd c = x.segment(0, C), cd = x.segment(C, C), g = x.segment(2 * C, N),
                          gd = x.segment(2 * C + N, N), r = x.segment(2 * C + 2 * N, G),
                          rd = x.segment(2 * C + 2 * N + G, G);
    Eigen::VectorXd force = Eigen::VectorXd::Zero(C);  // on the chain's coordinates
    Eigen::VectorXd dx(2 * C + 2 * N + 2 * G);
    for (int i = 0; i < N; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const int q = ch.link[k], f = ch.flex[k], gi = ch.gear[k];
      const double drive_side = gi >= 0 ? r[gi] : g[i];  // spring<i>: q − gear, or q − γ
      const double e = c[q] - drive_side;
      const double spring =
          arm.stiffness[i] * e + (stiffening.empty() ? 0.0 : stiffening[i] * e * e * e);
      force[q] += spring + ValueOr0(arm.link_friction, k) * std::tanh(cd[q] / friction_velocity) +
                  arm.link_damping[i] * cd[q];
      if (f >= 0) force[f] += arm.flex_stiffness[k] * c[f] + ValueOr0(arm.flex_damping, k) * cd[f];
      // The rotor's torques: the drive's, friction, and the spring it holds (to the gear or link).
      const double held = gi >= 0 ? arm.gear_stiffness[k] * (r[gi] - g[i]) : spring;
      dx[2 * C + N + i] =
          (tau[i] - arm.drive_damping[i] * gd[i] -
           ValueOr0(arm.rotor_friction, k) * std::tanh(gd[i] / friction_velocity) + held) /
          arm.rotor_inertia[i];
      if (gi >= 0) {  // the gear between the two springs
        dx[2 * C + 2 * N + G + gi] = (spring - arm.gear_stiffness[k] * (r[gi] - g[i]) -
                                      ValueOr0(arm.gear_damping, k) * rd[gi]) /
                                     arm.gear_inertia[k];
      }
    }
    dx.segment(0, C) = cd;
    dx.segment(C, C) = Mass(ch, c).ldlt().solve(-Coriolis(ch, c, cd) - Gravity(ch, c) - force);
    dx.segment(2 * C, N) = gd;
    dx.segment(2 * C + 2 * N, G) = rd;
    return dx;
  }

  // Y of the task from λ to ν with `steps_per_unit` RK4 steps per 1/182 s. The applied
  // torque: the commanded one `delay` s before (linear between the steps; before t = 0 the
  // torque at rest), clamped to ±torque_limit.
  Eigen::VectorXd Run(const Eigen::VectorXd& lambda, const Eigen::VectorXd& nu,
                      const Eigen::VectorXd& u, int steps_per_unit) const {
    const int N = n();
    const Chain ch = MakeChain();
    const int C = ch.size(), G = ch.gears, F = C - N;
    const double h = 1.0 / 182 / steps_per_unit;
    const int steps = static_cast<int>(std::lround(Tf / h));
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * C + 2 * N + 2 * G);
    const Eigen::VectorXd g0 = Gravity(ch, lambda), goal_hold = Gravity(ch, nu);
    for (int i = 0; i < N; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      x[ch.link[k]] = lambda[i];
      x[2 * C + i] = lambda[i] + g0[i] / ServoStiffness(i);
      if (ch.gear[k] >= 0) x[2 * C + 2 * N + ch.gear[k]] = x[2 * C + i];
    }
    std::vector<Eigen::VectorXd> history;  // τ commanded at every step's start
    double t_mid = 0;
    const auto applied = [&](const Eigen::VectorXd& state, double t) {
      Eigen::VectorXd tau;
      if (delay > 0) {
        const double at = std::max(0.0, (t - delay) / h);
        const std::size_t last = history.size() - 1;
        if (at > static_cast<double>(last)) {  // δ < h: toward the command now
          const double t_last = static_cast<double>(last) * h;
          const double w = (t - delay - t_last) / (t - t_last);
          tau = (1 - w) * history[last] + w * Commanded(ch, state, t, t_mid, u, lambda, nu);
        } else {
          const std::size_t j = std::min(static_cast<std::size_t>(at), last);
          const std::size_t next = std::min(j + 1, last);
          const double w = std::min(1.0, at - static_cast<double>(j));
          tau = (1 - w) * history[j] + w * history[next];
        }
      } else {
        tau = Commanded(ch, state, t, t_mid, u, lambda, nu);
      }
      for (int i = 0; i < N; ++i)
        if (!torque_limit.empty()) tau[i] = std::clamp(tau[i], -torque_limit[i], torque_limit[i]);
      return tau;
    };
    const int per_sample = 2 * N + G + F;
    Eigen::VectorXd y(per_sample * samples);
    int sample = 0;
    const double sample_dt = (Tf - T) / (samples - 1);
    for (int k = 0; k < steps; ++k) {
      const double t = k * h;
      t_mid = t + 0.5 * h;
      if (delay > 0) history.push_back(Commanded(ch, x, t, t_mid, u, lambda, nu));
      const Eigen::VectorXd k1 = Derivative(ch, x, applied(x, t));
      const Eigen::VectorXd x2 = x + 0.5 * h * k1;
      const Eigen::VectorXd k2 = Derivative(ch, x2, applied(x2, t + 0.5 * h));
      const Eigen::VectorXd x3 = x + 0.5 * h * k2;
      const Eigen::VectorXd k3 = Derivative(ch, x3, applied(x3, t + 0.5 * h));
      const Eigen::VectorXd x4 = x + h * k3;
      const Eigen::VectorXd k4 = Derivative(ch, x4, applied(x4, t + h));
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      if (sample < samples && std::abs((k + 1) * h - (T + sample * sample_dt)) < 0.25 * h) {
        // [θ − ν; the springs' deflections: spring<i>, then the gears', then the hinges']
        double* out = y.data() + per_sample * sample;
        for (int i = 0; i < N; ++i) {
          const std::size_t ik = static_cast<std::size_t>(i);
          const double q = x[ch.link[ik]], flex = ch.flex[ik] >= 0 ? x[ch.flex[ik]] : 0.0;
          const double drive_side =
              ch.gear[ik] >= 0 ? x[2 * C + 2 * N + ch.gear[ik]] : x[2 * C + i];
          out[i] = q + flex - nu[i];
          out[N + i] = q - drive_side + goal_hold[i] / ServoStiffness(i);
        }
        double* extra = out + 2 * N;
        for (int i = 0; i < N; ++i)
          if (ch.gear[static_cast<std::size_t>(i)] >= 0)
            *extra++ = x[2 * C + 2 * N + ch.gear[static_cast<std::size_t>(i)]] - x[2 * C + i];
        for (int i = 0; i < N; ++i)
          if (ch.flex[static_cast<std::size_t>(i)] >= 0)
            *extra++ = x[ch.flex[static_cast<std::size_t>(i)]];
        ++sample;
      }
    }
    EXPECT_EQ(sample, samples);
    return y;
  }
};

}  // namespace arm_family
}  // namespace taskff
