#include "src/numerics/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "src/numerics/random.h"

namespace taskff {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int Index(Rng* rng, int n) {
  const int i = static_cast<int>(rng->Uniform() * n);
  return i < n ? i : n - 1;
}

// A seed's R from its sums; a diverged task (Σ y = ∞) makes it 0.
double SeedR(double sum_y0, double sum_y) { return std::isinf(sum_y) ? 0.0 : sum_y0 / sum_y; }

double MedianOf(std::vector<double>* v) {
  std::sort(v->begin(), v->end());
  const std::size_t n = v->size();
  return n % 2 ? (*v)[n / 2] : 0.5 * ((*v)[n / 2 - 1] + (*v)[n / 2]);
}

// 1, ½ or 0: a's own reduction against b's on one cell (a diverged cell's is 0).
double Better(double a0, double a, double b0, double b) {
  const double ra = std::isinf(a) ? 0.0 : a0 / a;
  const double rb = std::isinf(b) ? 0.0 : b0 / b;
  return ra > rb ? 1.0 : ra == rb ? 0.5 : 0.0;
}

double Quantile(const std::vector<double>& sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const std::size_t f = static_cast<std::size_t>(std::floor(h));
  if (f + 1 >= sorted.size() || sorted[f] == sorted[f + 1]) return sorted[f];
  return sorted[f] + (h - static_cast<double>(f)) * (sorted[f + 1] - sorted[f]);
}

bool HasNaN(const HeldoutCells& c) { return c.y0.hasNaN() || c.y.hasNaN(); }

Estimate NoNumber(std::string why) {
  Estimate e;
  e.value = e.lo = e.hi = kNaN;
  e.note = std::move(why);
  return e;
}

}  // namespace

PairedBootstrap::PairedBootstrap(int seeds, int tasks, int resamples, std::uint64_t seed)
    : seeds_(seeds), tasks_(tasks), resamples_(resamples), seed_(seed) {
  std::ostringstream why;
  if (seeds < 1)
    why << "seeds must be at least 1, got " << seeds;
  else if (tasks < 1)
    why << "held-out tasks must be at least 1, got " << tasks;
  else if (resamples < 100 || resamples > 1000000)
    why << "resamples must be in [100, 1000000], got " << resamples;
  else if (static_cast<double>(seeds) * tasks * resamples > 1e8)
    why << seeds << " seeds × " << tasks << " tasks × " << resamples
        << " resamples: more than 10⁸ cells to draw";
  if (!why.str().empty()) throw std::invalid_argument("bootstrap: " + why.str());
}

void PairedBootstrap::Check(const HeldoutCells& c, const char* which) const {
  for (const Eigen::MatrixXd* m : {&c.y0, &c.y}) {
    if (m->rows() != seeds_ || m->cols() != tasks_) {
      std::ostringstream os;
      os << "bootstrap: cells of " << which << " are " << m->rows() << " × " << m->cols()
         << ", expected " << seeds_ << " seeds × " << tasks_ << " tasks";
      throw std::invalid_argument(os.str());
    }
  }
}

// The draws in order: per resample, its S seed indices, then its N task indices (so that
// with one seed the stream is a two-stage bootstrap's, draw for draw). f is called once per
// drawn seed with (resample, draw j, seed index, the resample's tasks).
template <typename F>
void PairedBootstrap::ForEachDraw(F&& f) const {
  Rng rng(seed_);
  std::vector<int> seeds(static_cast<std::size_t>(seeds_)), tasks(static_cast<std::size_t>(tasks_));
  for (int r = 0; r < resamples_; ++r) {
    for (int& s : seeds) s = Index(&rng, seeds_);
    for (int& t : tasks) t = Index(&rng, tasks_);
    for (int j = 0; j < seeds_; ++j) f(r, j, seeds[static_cast<std::size_t>(j)], tasks);
  }
}

std::vector<std::pair<int, int>> PairedBootstrap::Draws(int r) const {
  std::vector<std::pair<int, int>> out;
  ForEachDraw([&](int rr, int, int s, const std::vector<int>& tasks) {
    if (rr == r)
      for (const int t : tasks) out.emplace_back(s, t);
  });
  return out;
}

std::vector<double> PairedBootstrap::ReductionDistribution(const HeldoutCells& a) const {
  Check(a, "a");
  std::vector<double> out(static_cast<std::size_t>(resamples_)), rs(seeds_);
  ForEachDraw([&](int r, int j, int s, const std::vector<int>& tasks) {
    double n0 = 0, n1 = 0;
    for (const int t : tasks) {
      n0 += a.y0(s, t);
      n1 += a.y(s, t);
    }
    rs[j] = SeedR(n0, n1);
    if (j == seeds_ - 1) out[r] = MedianOf(&rs);
  });
  return out;
}

namespace {

// The notes every estimate of these seeds carries.
std::string SeedNote(int seeds) {
  if (seeds == 1) return "one seed: the interval is over held-out tasks alone, not over seeds";
  if (seeds < 5) return "fewer than 5 seeds: the interval is unreliable";
  return "";
}

std::vector<double> SeedReductions(const HeldoutCells& c) {
  std::vector<double> r;
  for (Eigen::Index s = 0; s < c.y.rows(); ++s)
    r.push_back(SeedR(c.y0.row(s).sum(), c.y.row(s).sum()));
  return r;
}

Estimate FromDistribution(double value, std::vector<double> values, int seeds) {
  for (const double v : values)
    if (std::isnan(v)) return NoNumber("undefined on some resamples (both diverged)");
  Estimate e;
  e.value = value;
  PercentileInterval(&values, &e.lo, &e.hi);
  e.note = SeedNote(seeds);
  return e;
}

double RatioOf(double a, double b) { return a == 0 && b == 0 ? kNaN : a / b; }

}  // namespace

Estimate PairedBootstrap::Reduction(const HeldoutCells& a) const {
  Check(a, "a");
  if (HasNaN(a)) return NoNumber("a held-out cell has no value (NaN)");
  std::vector<double> rs = SeedReductions(a);
  return FromDistribution(MedianOf(&rs), ReductionDistribution(a), seeds_);
}

std::vector<double> PairedBootstrap::RatioDistribution(const HeldoutCells& a,
                                                       const HeldoutCells& b) const {
  Check(a, "a");
  Check(b, "b");
  std::vector<double> out(static_cast<std::size_t>(resamples_)), ra(seeds_), rb(seeds_);
  ForEachDraw([&](int r, int j, int s, const std::vector<int>& tasks) {
    double a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    for (const int t : tasks) {
      a0 += a.y0(s, t);
      a1 += a.y(s, t);
      b0 += b.y0(s, t);
      b1 += b.y(s, t);
    }
    ra[j] = SeedR(a0, a1);
    rb[j] = SeedR(b0, b1);
    if (j == seeds_ - 1) out[r] = RatioOf(MedianOf(&ra), MedianOf(&rb));
  });
  return out;
}

Estimate PairedBootstrap::Ratio(const HeldoutCells& a, const HeldoutCells& b) const {
  Check(a, "a");
  Check(b, "b");
  if (HasNaN(a) || HasNaN(b)) return NoNumber("a held-out cell has no value (NaN)");
  std::vector<double> ra = SeedReductions(a), rb = SeedReductions(b);
  const double value = RatioOf(MedianOf(&ra), MedianOf(&rb));
  if (std::isnan(value)) return NoNumber("both diverged");
  return FromDistribution(value, RatioDistribution(a, b), seeds_);
}

Estimate PairedBootstrap::ProbabilityOfImprovement(const HeldoutCells& a,
                                                   const HeldoutCells& b) const {
  Check(a, "a");
  Check(b, "b");
  if (HasNaN(a) || HasNaN(b)) return NoNumber("a held-out cell has no value (NaN)");
  double value = 0;
  for (int s = 0; s < seeds_; ++s)
    for (int t = 0; t < tasks_; ++t) value += Better(a.y0(s, t), a.y(s, t), b.y0(s, t), b.y(s, t));
  value /= static_cast<double>(seeds_) * tasks_;
  std::vector<double> out(static_cast<std::size_t>(resamples_));
  double sum = 0;
  ForEachDraw([&](int r, int j, int s, const std::vector<int>& tasks) {
    if (j == 0) sum = 0;
    for (const int t : tasks) {
      sum += Better(a.y0(s, t), a.y(s, t), b.y0(s, t), b.y(s, t));
    }
    if (j == seeds_ - 1) out[r] = sum / (static_cast<double>(seeds_) * tasks_);
  });
  return FromDistribution(value, std::move(out), seeds_);
}

void PercentileInterval(std::vector<double>* values, double* lo, double* hi) {
  if (values->empty()) throw std::invalid_argument("PercentileInterval: no values");
  std::sort(values->begin(), values->end());
  *lo = Quantile(*values, 0.025);
  *hi = Quantile(*values, 0.975);
}

std::vector<double> PerformanceProfile(const HeldoutCells& a, const std::vector<double>& taus) {
  std::vector<double> own;
  for (Eigen::Index s = 0; s < a.y.rows(); ++s)
    for (Eigen::Index t = 0; t < a.y.cols(); ++t)
      own.push_back(std::isinf(a.y(s, t)) ? 0.0 : a.y0(s, t) / a.y(s, t));
  std::vector<double> fraction;
  for (const double tau : taus) {
    const auto above = std::count_if(own.begin(), own.end(), [&](double r) { return r > tau; });
    fraction.push_back(own.empty() ? kNaN : static_cast<double>(above) / own.size());
  }
  return fraction;
}

std::vector<double> LogGrid(double lo, double hi, int count) {
  if (!(lo > 0) || !(hi > lo) || !std::isfinite(hi) || count < 2 || count > 100000) {
    std::ostringstream os;
    os << "LogGrid: need 0 < lo < hi finite and 2 ≤ count ≤ 100000, got " << lo << ", " << hi
       << ", " << count;
    throw std::invalid_argument(os.str());
  }
  std::vector<double> out;
  for (int i = 0; i < count; ++i)
    out.push_back(std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * i / (count - 1)));
  return out;
}

}  // namespace taskff
