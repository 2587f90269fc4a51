#include "src/numerics/bspline.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace taskff {

FeedforwardBasis::FeedforwardBasis(int degree, int intervals, double duration, int channels)
    : degree_(degree), intervals_(intervals), duration_(duration), channels_(channels) {
  std::ostringstream why;
  if (degree < 0 || degree > 3)
    why << "spline degree must be 0, 1, 2 or 3, got " << degree;
  else if (intervals < (degree == 0 ? 1 : 2))
    why << "spline intervals must be at least " << (degree == 0 ? 1 : 2) << ", got " << intervals;
  else if (!(duration > 0) || !std::isfinite(duration))
    why << "motion time T must be positive and finite, got " << duration;
  else if (channels < 1)
    why << "channels must be at least 1, got " << channels;
  if (!why.str().empty()) throw std::invalid_argument("FeedforwardBasis: " + why.str());

  weights_per_channel_ = degree == 0 ? intervals : intervals + degree - 2;
  // Clamped knot vector: degree+1 copies of 0, the interior knots, degree+1 copies of T.
  for (int i = 0; i < degree; ++i) knots_.push_back(0.0);
  for (int j = 0; j <= intervals; ++j) knots_.push_back(knot(j));
  for (int i = 0; i < degree; ++i) knots_.push_back(duration);
  // A coefficient's first span: where its function is nonzero at the span's midpoint (a
  // B-spline function is positive inside its support, zero outside).
  std::vector<double> unit(static_cast<std::size_t>(size()), 0.0), out(channels_);
  for (int k = 0; k < weights_per_channel_; ++k) {
    unit[static_cast<std::size_t>(k) * channels_] = 1.0;
    int s = 0;
    while (s < intervals_ - 1) {
      Evaluate(knot(s) + 0.5 * (knot(s + 1) - knot(s)), s, unit.data(), out.data());
      if (out[0] != 0.0) break;
      ++s;
    }
    first_span_.push_back(s);
    unit[static_cast<std::size_t>(k) * channels_] = 0.0;
  }
}

int FeedforwardBasis::Span(double t) const {
  if (t < 0) return -1;
  if (t >= duration_) return intervals_;
  const int s = static_cast<int>(std::floor(t / duration_ * intervals_));
  return s < intervals_ ? s : intervals_ - 1;
}

void FeedforwardBasis::Evaluate(double t, int span, const double* weights, double* out) const {
  for (int c = 0; c < channels_; ++c) out[c] = 0.0;
  if (span < 0 || span >= intervals_) return;
  if (degree_ == 0) {
    for (int c = 0; c < channels_; ++c) out[c] = weights[span * channels_ + c];
    return;
  }
  // Non-zero basis functions of the span (The NURBS Book, algorithm A2.2). The knot
  // span [k_i, k_{i+1}) with i = span + degree in the clamped vector.
  const int p = degree_;
  const int i = span + p;
  double basis[4];
  double left[4];
  double right[4];
  basis[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - knots_[i + 1 - j];
    right[j] = knots_[i + j] - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = basis[r] / (right[r + 1] + left[j - r]);
      basis[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    basis[j] = saved;
  }
  // basis[r] belongs to clamped function i − p + r; clamped function 0 and the last
  // one are dropped, so weight index = function index − 1.
  const int last = intervals_ + p - 1;
  for (int r = 0; r <= p; ++r) {
    const int function = i - p + r;
    if (function == 0 || function == last) continue;
    const double* w = weights + (function - 1) * channels_;
    for (int c = 0; c < channels_; ++c) out[c] += basis[r] * w[c];
  }
}

Eigen::VectorXd FeedforwardBasis::Evaluate(double t,
                                           const Eigen::Ref<const Eigen::VectorXd>& weights) const {
  if (weights.size() != size()) {
    std::ostringstream os;
    os << "feedforward weights: expected " << size() << ", got " << weights.size();
    throw std::invalid_argument(os.str());
  }
  Eigen::VectorXd w = weights;  // contiguous copy
  Eigen::VectorXd out(channels_);
  Evaluate(t, Span(t), w.data(), out.data());
  return out;
}

}  // namespace taskff
