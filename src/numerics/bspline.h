// Feedforward torque program u(t) from B-spline weights U ([S 6.4], [T 88]).
//
// [0, T] is split into n equal subintervals (knots τ_j = jT/n). For degree ≥ 1 the
// basis is the clamped uniform B-spline basis of that degree with its first and last
// functions dropped, so u(0) = u(T) = 0; for degree 1 these are the triangular
// (first-order) B-splines of the papers, one per interior knot, and the weights are
// the values u(τ_1), …, u(τ_{n-1}). Degree 0 is piecewise constant, one value per
// subinterval (u(0) ≠ 0 is allowed then). u ≡ 0 outside [0, T].
//
// U stacks the weights coefficient by coefficient, channels inside:
// U = [c_1; c_2; …], c_k ∈ R^channels (for degree 1: U = [u(τ1); …; u(τ6)]).
//
// Evaluation takes a span index besides the time: integrator stages evaluate the
// polynomial piece of the step's own span even at a time that rounds onto a knot,
// so piecewise-smooth inputs are integrated exactly piece by piece.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace taskff {

class FeedforwardBasis {
 public:
  /// degree: 0…3; intervals: n ≥ 1 (≥ 2 for degree ≥ 1); duration T > 0; channels ≥ 1.
  FeedforwardBasis(int degree, int intervals, double duration, int channels);

  int degree() const { return degree_; }
  int intervals() const { return intervals_; }
  double duration() const { return duration_; }
  int channels() const { return channels_; }
  /// Weights per channel (n + degree − 2 for degree ≥ 1, n for degree 0).
  int weights_per_channel() const { return weights_per_channel_; }
  /// Length of U.
  int size() const { return weights_per_channel_ * channels_; }

  /// Span of t: 0 … n−1 inside [0, T), −1 before, n at or after T.
  int Span(double t) const;
  /// u(t) from the polynomial piece of `span` (outside 0…n−1: u = 0).
  /// out: channels entries. Allocates nothing.
  void Evaluate(double t, int span, const double* weights, double* out) const;
  /// Convenience: u(t) on its own span.
  Eigen::VectorXd Evaluate(double t, const Eigen::Ref<const Eigen::VectorXd>& weights) const;
  /// The first span in which coefficient k (0 … weights_per_channel − 1) is not zero:
  /// u(t) before the knot τ_s of that span does not depend on it.
  int FirstSpan(int k) const { return first_span_.at(static_cast<std::size_t>(k)); }
  /// Times of the knots τ_0 … τ_n.
  double knot(int j) const { return duration_ * j / intervals_; }

 private:
  int degree_;
  int intervals_;
  double duration_;
  int channels_;
  int weights_per_channel_;
  std::vector<double> knots_;    // clamped knot vector, (degree+1)·2 + n − 1 entries
  std::vector<int> first_span_;  // per coefficient
};

}  // namespace taskff
