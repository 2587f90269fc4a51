#include "src/plants/identification.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "src/io/stop.h"
#include "src/io/text.h"
#include "src/numerics/levenberg_marquardt.h"
#include "src/plants/task_plan.h"

namespace taskff {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Which entry of which named value each θ_k is, with its scale, bound and start.
struct Layout {
  std::vector<std::string> key;  // the named value
  std::vector<int> index;        // its entry (−1: a number)
  std::vector<std::string> names;
  Eigen::VectorXd scale, lower, upper, theta0, start;
  Eigen::VectorXd typical, prior;  // σ_k, and the prior in θ (v⁰ / scale)
};

// What the model says of each value it lets an identification fit.
const IdentifiableValue& Describe(const std::vector<IdentifiableValue>& values,
                                  const std::string& key) {
  for (const IdentifiableValue& v : values)
    if (v.name == key) return v;
  throw std::invalid_argument("identification: parameter '" + key +
                              "': the model cannot identify it");
}

// The entries of `values` (a number, or an array) for the keys, in the layout's order.
std::vector<double> Flat(const Json& values, const std::vector<std::string>& parameters) {
  std::vector<double> flat;
  for (const std::string& key : parameters) {
    const Json& v = values.at(key);
    if (v.is_number()) {
      flat.push_back(v.get<double>());
    } else {
      for (const Json& x : v) flat.push_back(x.get<double>());
    }
  }
  return flat;
}

Layout MakeLayout(const Plant& model, const Json& start, const std::vector<std::string>& parameters,
                  const Json& prior) {
  const std::vector<IdentifiableValue> known = model.identifiable();
  std::vector<const IdentifiableValue*> of;
  Layout l;
  std::vector<double> values;
  for (const std::string& key : parameters) {
    const IdentifiableValue& described = Describe(known, key);
    const Json& v = start.at(key);
    const auto add = [&](double x, int index) {
      l.key.push_back(key);
      l.index.push_back(index);
      l.names.push_back(index < 0 ? key : key + "[" + std::to_string(index + 1) + "]");
      values.push_back(x);
      of.push_back(&described);
    };
    if (v.is_number()) {
      add(v.get<double>(), -1);
    } else {
      for (std::size_t i = 0; i < v.size(); ++i) add(v[i].get<double>(), static_cast<int>(i));
    }
  }
  const int n = static_cast<int>(values.size());
  const std::vector<double> centre = Flat(prior, parameters);
  if (static_cast<int>(centre.size()) != n)
    throw std::invalid_argument("identification: the prior is not of the start's shape");
  l.scale.resize(n), l.lower.resize(n), l.upper.resize(n), l.theta0.resize(n), l.start.resize(n);
  l.typical.resize(n), l.prior.resize(n);
  for (int k = 0; k < n; ++k) {
    l.start[k] = values[k];
    l.scale[k] = values[k] > 0 ? values[k] : of[k]->scale;
    l.theta0[k] = values[k] > 0 ? 1.0 : 0.0;
    l.lower[k] = of[k]->may_be_zero ? 0.0 : IdentificationOptions::kMinRelative;
    l.upper[k] = of[k]->upper / l.scale[k];
    l.typical[k] = of[k]->scale;
    l.prior[k] = centre[static_cast<std::size_t>(k)] / l.scale[k];
  }
  return l;
}

Json ValuesOf(const Layout& l, const Eigen::VectorXd& theta) {
  Json v = Json::object();
  for (Eigen::Index k = 0; k < theta.size(); ++k) {
    const double x = l.scale[k] * theta[k];
    if (l.index[k] < 0) {
      v[l.key[k]] = x;
    } else {
      if (!v.contains(l.key[k])) v[l.key[k]] = Json::array();
      v[l.key[k]].push_back(x);
    }
  }
  return v;
}

// c(θ) = Σ_i ‖Y(θ; p_i, U_i) − Y_i‖² as the solver sees it.
class IdentificationProblem final : public LeastSquaresProblem {
 public:
  IdentificationProblem(const Plant& model, const Layout& layout,
                        const std::vector<MeasuredRun>& runs, const IdentificationOptions& o)
      : model_(model), layout_(layout), runs_(runs), o_(o), theta_(layout.theta0) {
    double y2 = 0;
    for (const MeasuredRun& r : runs_) y2 += r.y.squaredNorm();
    // A prior row k: √(w Σ‖Y‖²) (v_k − v⁰_k) / σ_k, v_k = scale_k θ_k.
    prior_rows_ = std::sqrt(o_.prior_weight * y2) * layout_.scale.cwiseQuotient(layout_.typical);
  }

  // The residual at θ; false if a run diverged or the values are refused.
  bool Residual(const Eigen::VectorXd& theta, Eigen::VectorXd* r) {
    std::unique_ptr<Plant> variant;
    try {  // values the model refuses (a friction its step cannot resolve): no such trial
      variant = model_.WithParameters(ValuesOf(layout_, theta));
    } catch (const std::invalid_argument&) {
      return false;
    }
    const int m = static_cast<int>(runs_.size());
    const int ny = static_cast<int>(runs_[0].y.size());
    const Eigen::Index data = static_cast<Eigen::Index>(m) * ny;
    r->resize(data + (o_.prior_weight > 0 ? theta.size() : 0));
    if (o_.prior_weight > 0)
      r->tail(theta.size()) = prior_rows_.cwiseProduct(theta - layout_.prior);
    std::vector<char> ok(m, 0);
    ForEachTaskParallel(*variant, m, o_.threads, "", [&](Plant* plant, int i) {
      const TaskResult result = plant->Run(runs_[i].p, runs_[i].u);
      if (!result.ok()) return;
      r->segment(static_cast<Eigen::Index>(i) * ny, ny) = result.y - runs_[i].y;
      ok[i] = 1;
    });
    runs_made_ += m;
    return std::all_of(ok.begin(), ok.end(), [](char c) { return c != 0; }) && r->allFinite();
  }

  double Start() { return Residual(theta_, &r_) ? r_.squaredNorm() : kInf; }

  double Linearize() override {
    ThrowIfStopRequested("an identification");
    const Eigen::Index n = theta_.size();
    j_.resize(r_.size(), n);
    Eigen::VectorXd rk;
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::VectorXd t = theta_;
      // Backward at the upper bound, where the forward point is not a parameter of the arm.
      const double h = theta_[k] + o_.fd_step <= layout_.upper[k] ? o_.fd_step : -o_.fd_step;
      t[k] += h;
      if (!Residual(t, &rk)) return std::nan("");
      j_.col(k) = (rk - r_) / h;
    }
    jtj_ = j_.transpose() * j_;
    g_ = j_.transpose() * r_;
    return g_.norm();
  }

  bool SolveDamped(double mu) override {
    Eigen::MatrixXd a = jtj_;
    const double floor = 1e-12 * std::max(1e-300, jtj_.trace() / static_cast<double>(a.rows()));
    for (Eigen::Index k = 0; k < a.rows(); ++k) a(k, k) += mu * std::max(jtj_(k, k), floor);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(a);
    if (ldlt.info() != Eigen::Success) return false;
    const Eigen::VectorXd delta = -ldlt.solve(g_);
    trial_ = (theta_ + delta).cwiseMax(layout_.lower).cwiseMin(layout_.upper);
    step_ = trial_ - theta_;
    return trial_.allFinite();
  }

  double TrialCost() override {
    return Residual(trial_, &r_trial_) ? r_trial_.squaredNorm() : kInf;
  }

  double GainRatio(double actual) const override {
    const double predicted = -(2 * g_.dot(step_) + step_.dot(jtj_ * step_));
    return predicted > 0 ? actual / predicted : 0;
  }

  void AcceptTrial() override {
    theta_ = trial_;
    r_ = r_trial_;
    accepted_step_ = step_.norm();
  }
  double StepNorm() const override { return accepted_step_; }
  double ParameterNorm() const override { return theta_.norm(); }

  const Eigen::VectorXd& theta() const { return theta_; }
  // The data's part of the cost, and the prior's, at θ.
  double PriorCost() const {
    return o_.prior_weight > 0 ? prior_rows_.cwiseProduct(theta_ - layout_.prior).squaredNorm() : 0;
  }
  const Eigen::VectorXd& residual() const { return r_; }
  const Eigen::MatrixXd& jtj() const { return jtj_; }
  long runs() const { return runs_made_; }

 private:
  const Plant& model_;
  const Layout& layout_;
  const std::vector<MeasuredRun>& runs_;
  const IdentificationOptions& o_;
  Eigen::VectorXd theta_, trial_, step_, r_, r_trial_, g_;
  Eigen::MatrixXd j_, jtj_;
  Eigen::VectorXd prior_rows_;
  double accepted_step_ = 0;
  long runs_made_ = 0;
};

void CheckRuns(const Plant& model, const std::vector<MeasuredRun>& runs) {
  if (runs.empty()) throw std::invalid_argument("identification: no runs to identify from");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const MeasuredRun& r = runs[i];
    if (r.p.size() != model.np() || r.u.size() != model.nu() || r.y.size() != model.ny() ||
        !r.y.allFinite())
      throw std::invalid_argument("identification: run " + std::to_string(i + 1) +
                                  " is not a measured run of this model (sizes, or Y not finite)");
  }
}

}  // namespace

Json StartValues(const Plant& model, const std::vector<std::string>& names) {
  const Json all = model.parameters();
  Json start = Json::object();
  for (const std::string& name : names) {
    const bool numbers =
        all.is_object() && all.contains(name) &&
        (all[name].is_number() || (all[name].is_array() && !all[name].empty() &&
                                   std::all_of(all[name].begin(), all[name].end(),
                                               [](const Json& x) { return x.is_number(); })));
    if (!numbers)
      throw std::invalid_argument("identification: parameter '" + name + "': the model (plant '" +
                                  model.name() + "') has no such value");
    start[name] = all[name];
  }
  return start;
}

Json Identification::ToJson() const {
  Json j = Json::object();
  for (std::size_t k = 0; k < names.size(); ++k) {
    Json entry = {{"start", start[k]},
                  {"value", value[k]},
                  {"std_error", std::isfinite(std_error[k]) ? Json(std_error[k]) : Json()},
                  {"typical", typical[k]},
                  {"determined", determined[k]}};
    if (!correlated[k].empty()) entry["correlated_with"] = correlated[k];
    j["parameters"][names[k]] = entry;
  }
  std::vector<std::string> undetermined;
  for (std::size_t k = 0; k < names.size(); ++k)
    if (!determined[k]) undetermined.push_back(names[k]);
  if (!undetermined.empty())
    j["note"] = "not determined by these runs (kept near the prior): " + OneOf(undetermined);
  j["cost_start"] = cost_start;
  j["cost"] = cost;
  j["data_cost"] = data_cost;
  j["iterations"] = iterations;
  j["stopped_by"] = stopped_by;
  j["runs"] = runs;
  return j;
}

namespace {

// The standard errors, the determined flags and the strongest correlation of each value,
// from Cov = σ̂² (JᵀJ + P)⁻¹ at the estimate (σ̂² from the data's part of the cost).
void Uncertainty(const Layout& layout, IdentificationProblem* problem, std::size_t data_rows,
                 Identification* id) {
  const Eigen::Index n = problem->theta().size();
  const Eigen::Index m = static_cast<Eigen::Index>(data_rows);
  id->std_error = Eigen::VectorXd::Constant(n, std::nan(""));
  id->typical = layout.typical;
  id->determined.assign(static_cast<std::size_t>(n), false);
  id->correlated.assign(static_cast<std::size_t>(n), "");
  if (!std::isfinite(id->cost) || m <= n || !std::isfinite(problem->Linearize())) return;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(problem->jtj());
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return;
  const Eigen::MatrixXd cov =
      (id->data_cost / static_cast<double>(m - n)) * ldlt.solve(Eigen::MatrixXd::Identity(n, n));
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!(cov(k, k) >= 0)) continue;
    id->std_error[k] = layout.scale[k] * std::sqrt(cov(k, k));
    id->determined[static_cast<std::size_t>(k)] =
        id->std_error[k] < IdentificationOptions::kDetermined * layout.typical[k];
    double strongest = IdentificationOptions::kCorrelated;
    for (Eigen::Index l = 0; l < n; ++l) {
      const double c = cov(k, l) / std::sqrt(cov(k, k) * cov(l, l));
      if (l != k && std::abs(c) > strongest) {
        strongest = std::abs(c);
        id->correlated[static_cast<std::size_t>(k)] = id->names[static_cast<std::size_t>(l)];
      }
    }
  }
}

}  // namespace

Identification Identify(const Plant& model, const Json& start, const std::vector<MeasuredRun>& runs,
                        const IdentificationOptions& o, const Json* prior) {
  CheckRuns(model, runs);
  if (o.parameters.empty()) throw std::invalid_argument("identification: no parameters named");
  const Layout layout = MakeLayout(model, start, o.parameters, prior != nullptr ? *prior : start);
  IdentificationProblem problem(model, layout, runs, o);
  Identification id;
  id.names = layout.names;
  id.start = layout.start;
  id.cost_start = problem.Start();
  LevenbergMarquardtOptions solver;
  solver.damping = LevenbergMarquardtOptions::Damping::kGainRatio;
  solver.initial_damping = 1e-3;
  solver.max_iterations = o.max_iterations;
  solver.cost_tolerance = o.tolerance;
  solver.step_tolerance = 1e-12;
  const LevenbergMarquardtSummary summary = MinimizeLeastSquares(&problem, id.cost_start, solver);
  id.cost = summary.cost.empty() ? id.cost_start : summary.cost.back();
  id.prior_cost = problem.PriorCost();
  id.data_cost = id.cost - id.prior_cost;
  id.iterations = summary.iterations;
  id.stopped_by = ToString(summary.status);
  id.value = layout.scale.cwiseProduct(problem.theta());
  id.values = ValuesOf(layout, problem.theta());
  Uncertainty(layout, &problem, runs.size() * static_cast<std::size_t>(runs[0].y.size()), &id);
  id.runs = problem.runs();
  return id;
}

}  // namespace taskff
