#include "src/plants/lm.h"

#include <unistd.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "src/io/cache.h"

namespace taskff {

bool LmOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!NonNegative(rho))
    os << "rho must be ≥ 0, got " << rho;
  else if (!Positive(mu))
    os << "mu must be positive, got " << mu;
  else if (max_iterations < 1)
    os << "max_iterations must be ≥ 1, got " << max_iterations;
  else if (!Positive(fd_step))
    os << "fd_step must be positive, got " << fd_step;
  else if (!NonNegative(tolerance))
    os << "tolerance must be ≥ 0, got " << tolerance;
  if (why != nullptr) *why = os.str();
  return os.str().empty();
}

Json LmOptions::ToJson() const {
  return Json{{"rho", rho},
              {"mu", mu},
              {"max_iterations", max_iterations},
              {"fd_step", fd_step},
              {"tolerance", tolerance}};
}

LmOptions LmOptions::FromReader(OptionReader* r) { return FromReader(r, LmOptions()); }

LmOptions LmOptions::FromReader(OptionReader* r, const LmOptions& defaults) {
  LmOptions o = defaults;
  o.rho = r->Number("rho", o.rho, "≥ 0", NonNegative);
  o.mu = r->Number("mu", o.mu, "positive", Positive);
  o.max_iterations = r->Integer("max_iterations", o.max_iterations, 1);
  o.fd_step = r->Number("fd_step", o.fd_step, "positive", Positive);
  o.tolerance = r->Number("tolerance", o.tolerance, "≥ 0", NonNegative);
  return o;
}

Eigen::MatrixXd FiniteDifferenceJacobian(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                                         const Eigen::Ref<const Eigen::VectorXd>& u, double step) {
  Eigen::MatrixXd g;
  plant->Jacobian(p, u, Eigen::VectorXd(), step, Differences::kCentral, &g);
  return g;
}

Eigen::MatrixXd ForwardDifferenceJacobian(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                                          const Eigen::Ref<const Eigen::VectorXd>& u,
                                          const Eigen::Ref<const Eigen::VectorXd>& y, double step) {
  Eigen::MatrixXd g;
  plant->Jacobian(p, u, y, step, Differences::kForward, &g);
  return g;
}

namespace {

// ∂Y/∂U at the current point of *res by o's differences; counts the runs.
Eigen::MatrixXd TaskJacobian(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                             const LmOptions& o, LmResult* res) {
  Eigen::MatrixXd g;
  const double runs =
      plant->Jacobian(p, res->u, res->y, o.fd_step,
                      o.forward_differences ? Differences::kForward : Differences::kCentral, &g);
  res->evaluations += static_cast<int>(std::ceil(runs));
  return g;
}

// One task's cost J(U) = ‖Y(U)‖² + ρ‖U‖² as the solver sees it: linearized by central
// differences, the trial point a DampedStep from the current U. Counts its runs in *res.
class TaskCost final : public LeastSquaresProblem {
 public:
  TaskCost(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p, const LmOptions& o,
           LmResult* res)
      : plant_(plant), p_(p), o_(o), res_(res), step_(plant->nu()), s_(plant->nu()) {}

  double Linearize() override {
    const Eigen::MatrixXd g = TaskJacobian(plant_, p_, o_, res_);
    gtg_ = g.transpose() * g;
    grad_ = g.transpose() * res_->y + o_.rho * res_->u;
    if (res_->iterations++ == 0) res_->gradient_start = grad_.norm();
    return grad_.norm();
  }
  bool SolveDamped(double mu) override {
    if (!step_.FromNormal(gtg_, grad_, o_.rho, mu, s_)) return false;
    trial_u_ = res_->u + s_;
    return true;
  }
  double TrialCost() override {
    trial_ = plant_->Run(p_, trial_u_);
    ++res_->evaluations;
    return trial_.ok() ? trial_.y.squaredNorm() + o_.rho * trial_u_.squaredNorm() : INFINITY;
  }
  double GainRatio(double /*actual*/) const override { return NAN; }  // kFixedFactors
  void AcceptTrial() override {
    res_->u = trial_u_;
    res_->y = trial_.y;
  }
  double StepNorm() const override { return s_.norm(); }
  double ParameterNorm() const override { return res_->u.norm(); }

 private:
  Plant* plant_;
  Eigen::VectorXd p_;
  const LmOptions& o_;
  LmResult* res_;
  DampedStep step_;
  Eigen::MatrixXd gtg_;
  Eigen::VectorXd grad_, s_, trial_u_;
  TaskResult trial_;
};

}  // namespace

LmResult MinimizeTask(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                      const Eigen::Ref<const Eigen::VectorXd>& u0, const LmOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("LM options: " + why);
  LmResult res;
  res.u = u0;
  const TaskResult r = plant->Run(p, res.u);
  ++res.evaluations;
  if (!r.ok()) {
    res.message = "initial task diverged: " + r.message;
    return res;
  }
  res.y = r.y;
  LevenbergMarquardtOptions solver;
  solver.max_iterations = o.max_iterations;
  solver.initial_damping = o.mu;
  solver.cost_tolerance = o.tolerance;
  solver.damping = LevenbergMarquardtOptions::Damping::kFixedFactors;
  TaskCost cost(plant, p, o, &res);
  const LevenbergMarquardtSummary summary =
      MinimizeLeastSquares(&cost, res.y.squaredNorm() + o.rho * res.u.squaredNorm(), solver);
  res.status = summary.status;
  res.cost = summary.cost.back();
  if (!o.final_jacobian) return res;
  res.jacobian = TaskJacobian(plant, p, o, &res);
  res.gradient_end = (res.jacobian.transpose() * res.y + o.rho * res.u).norm();
  return res;
}

namespace {

constexpr char kCachePrefix[] = "node_optima";

Json CacheKey(const std::string& model_id, const Eigen::Ref<const Eigen::MatrixXd>& centers,
              const LmOptions& options) {
  // format 2: the cache holds the runs that computed it (older ones are not read back).
  return Json{{"model", model_id},
              {"centers", MatrixToJson(centers, "centers")},
              {"lm", options.ToJson()},
              {"format", 2}};
}

bool LoadCache(const OfflineCache& cache, const Json& key, int na, int nu, int ny,
               NodeOptima* out) {
  return cache.Read(kCachePrefix, key, "node optima", [&](const Json& j) {
    out->u = MatrixFromJson(j.at("u"), "cache u", nu, na);
    out->cost = MatrixFromJson(j.at("cost"), "cache cost", na, 1);
    out->cost_zero = MatrixFromJson(j.at("cost_zero"), "cache cost_zero", na, 1);
    out->runs = IntegerAs<long>(j.at("runs"), "runs");
    out->cached = true;
    out->jacobian.clear();
    for (int i = 0; i < na; ++i) {
      out->jacobian.push_back(MatrixFromJson(j.at("jacobian").at(i), "cache jacobian", ny, nu));
    }
  });
}

void WriteCache(const OfflineCache& cache, const Json& key, const NodeOptima& n) {
  Json j{{"u", MatrixToJson(n.u, "u")},
         {"cost", MatrixToJson(n.cost, "cost")},
         {"cost_zero", MatrixToJson(n.cost_zero, "cost_zero")},
         {"runs", n.runs},
         {"jacobian", Json::array()}};
  for (const Eigen::MatrixXd& g : n.jacobian) j["jacobian"].push_back(MatrixToJson(g, "jacobian"));
  cache.Write(kCachePrefix, key, j, "node optima");
}

}  // namespace

void ForEachTaskParallel(const Plant& model, int count, int threads, const std::string& label,
                         const std::function<void(Plant*, int)>& fn) {
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  const bool tty = isatty(fileno(stderr)) != 0;
  std::mutex mutex;
  std::string failure;
  auto worker = [&] {
    std::unique_ptr<Plant> plant = model.Clone();
    for (int i = next++; i < count; i = next++) {
      try {
        fn(plant.get(), i);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (failure.empty()) failure = std::to_string(i + 1) + ": " + e.what();
      }
      const int finished = ++done;
      if (label.empty()) continue;
      std::lock_guard<std::mutex> lock(mutex);
      if (tty)
        std::fprintf(stderr, "\r%s: %d/%d", label.c_str(), finished, count);
      else if (finished % std::max(1, count / 5) == 0 || finished == count)
        std::fprintf(stderr, "%s: %d/%d\n", label.c_str(), finished, count);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (tty && !label.empty()) std::fprintf(stderr, "\n");
  if (!failure.empty()) throw std::runtime_error(label + " failed at task " + failure);
}

NodeOptima ComputeNodeOptima(const Plant& model, const std::string& model_id,
                             const Eigen::Ref<const Eigen::MatrixXd>& centers,
                             const LmOptions& options, int threads, const OfflineCache& cache) {
  const int na = static_cast<int>(centers.rows());
  NodeOptima out;
  const Json key = CacheKey(model_id, centers, options);
  if (LoadCache(cache, key, na, model.nu(), model.ny(), &out)) {
    return out;
  }
  out.u.resize(model.nu(), na);
  out.cost.resize(na);
  out.cost_zero.resize(na);
  out.jacobian.assign(na, Eigen::MatrixXd());
  std::atomic<long> runs{0};
  ForEachTaskParallel(model, na, threads, "offline LM at the RBF nodes", [&](Plant* plant, int j) {
    const Eigen::VectorXd q = centers.row(j).transpose();
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(plant->nu());
    const LmResult r = MinimizeTask(plant, q, zero, options);
    if (r.status == LmStatus::kFailed) throw std::runtime_error(r.message);
    out.u.col(j) = r.u;  // each j is written by one thread only
    out.jacobian[j] = r.jacobian;
    out.cost[j] = r.cost;
    out.cost_zero[j] = plant->Run(q, zero).y.squaredNorm();
    runs += r.evaluations + 1;
  });
  out.runs = runs;
  WriteCache(cache, key, out);
  return out;
}

}  // namespace taskff
