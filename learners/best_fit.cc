#include "learners/best_fit.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "src/certainty_equivalent.h"
#include "src/csv.h"
#include "src/lm.h"
#include "src/random.h"

namespace taskff {

struct BestFit::Config {
  Json options;
  RbfNetwork net;
  double rho, mu, ridge, tolerance, fd_step;
  int training, training_seed, max_iterations;

  static Config Parse(const Json& options, const LearnerContext& c) {
    OptionReader r(options, "learner 'best_fit'");
    RbfNetwork net = ReadRbfOptions(&r, c);
    const double rho = r.Number("rho", 1e-6, "≥ 0", NonNegative);
    const int training = r.Integer("training", 400, 1);
    const int training_seed = r.Integer("training_seed", 4242, 0);
    const double mu = r.Number("mu", 1e-6, "positive", Positive);
    const double ridge = r.Number("ridge", 1e-9, "positive", Positive);
    const int max_iterations = r.Integer("max_iterations", 30, 1);
    const double tolerance = r.Number("tolerance", 1e-3, "≥ 0", NonNegative);
    const double fd_step = r.Number("fd_step", 1e-3, "positive", Positive);
    return Config{r.Finish(), std::move(net), rho,           mu, ridge, tolerance, fd_step,
                  training,   training_seed,  max_iterations};
  }
};

namespace {

// The plant's outputs (and Jacobians, if g is not null) at U_i = KΦ_i for every training
// task, in parallel. Returns the mean cost, or +∞ if a task diverged.
double Evaluate(const LearnerContext& c, const RbfNetwork& net, const Eigen::MatrixXd& training,
                const Eigen::MatrixXd& k, double rho, double fd_step, Eigen::MatrixXd* y,
                std::vector<Eigen::MatrixXd>* g, const std::string& label) {
  const int m = static_cast<int>(training.cols());
  y->resize(c.ny, m);
  if (g != nullptr) g->assign(m, Eigen::MatrixXd());
  Eigen::VectorXd cost(m);
  ForEachTaskParallel(*c.model, m, c.threads, label, [&](Plant* plant, int i) {
    const Eigen::VectorXd p = training.col(i);
    const Eigen::VectorXd u = k * net.Regressor(p);
    const TaskResult r = plant->Run(p, u);
    cost[i] = r.ok() ? r.y.squaredNorm() + rho * u.squaredNorm() : INFINITY;
    y->col(i) = r.ok() ? r.y : Eigen::VectorXd::Zero(c.ny);
    if (g != nullptr && r.ok()) (*g)[i] = FiniteDifferenceJacobian(plant, p, u, fd_step);
  });
  return cost.mean();
}

double MeanNorm(const Eigen::MatrixXd& y) { return y.colwise().norm().mean(); }

Json ReportToJson(const BestFitReport& r) {
  return Json{{"cost", r.cost},
              {"mean_norm_y", r.mean_norm_y},
              {"iterations", r.iterations},
              {"converged", r.converged}};
}

}  // namespace

void BestFit::CheckOptions(const Json& options, const LearnerContext& context) {
  Config::Parse(options, context);
}

BestFit::BestFit(const Json& options, const LearnerContext& context)
    : BestFit(Config::Parse(options, context), context, std::in_place) {}

BestFit::BestFit(Config config, const LearnerContext& context, std::in_place_t)
    : FixedWeightsLearner(context, std::move(config.net)), options_(std::move(config.options)) {
  if (!context.model)
    throw std::invalid_argument("learner 'best_fit' needs the plant as its offline model");
  Rng rng(DeriveSeed(static_cast<std::uint64_t>(config.training_seed), "best_fit training"));
  training_.resize(np(), config.training);
  for (int i = 0; i < config.training; ++i) {
    for (int a = 0; a < np(); ++a)
      training_(a, i) = rng.Uniform(context.box_lower[a], context.box_upper[a]);
  }
  const Json key{{"model", context.model_id},
                 {"centers", MatrixToJson(net_.centers(), "centers")},
                 {"options", options_}};
  const std::string cache = context.cache_dir.empty() ? ""
                                                      : context.cache_dir + "/best_fit_" +
                                                            Fnv1a64Hex(key.dump()) + ".json";
  if (!cache.empty() && LoadCache(cache, key)) return;
  Fit(config);
  if (!cache.empty()) WriteCache(cache, key);
}

void BestFit::Fit(const Config& o) {
  const LearnerContext& c = context();
  Eigen::MatrixXd y;
  std::vector<Eigen::MatrixXd> g;
  double cost = Evaluate(c, net_, training_, k_, o.rho, o.fd_step, &y, &g, "");
  report_ = BestFitReport{{cost}, {MeanNorm(y)}, 0, false};
  double mu = o.mu;
  CertaintyEquivalentSolver solver(nu(), net_.size(), o.training);
  for (report_.iterations = 1; report_.iterations <= o.max_iterations; ++report_.iterations) {
    if (report_.iterations > 1) {
      const std::string label =
          "best_fit Jacobians, iteration " + std::to_string(report_.iterations);
      Evaluate(c, net_, training_, k_, o.rho, o.fd_step, &y, &g, label);
    }
    solver.Clear();
    for (int i = 0; i < o.training; ++i) {
      const Eigen::VectorXd u = k_ * net_.Regressor(training_.col(i));
      solver.Add(net_.Regressor(training_.col(i)), g[i], y.col(i) - g[i] * u);
    }
    bool accepted = false;
    for (int attempt = 0; attempt < 12 && !accepted; ++attempt, mu *= 4) {
      Eigen::MatrixXd k_new;
      if (!solver.Solve(CertaintyEquivalentOptions{o.rho, mu, o.ridge}, k_, &k_new)) continue;
      Eigen::MatrixXd y_new;
      const double cost_new =
          Evaluate(c, net_, training_, k_new, o.rho, o.fd_step, &y_new, nullptr, "");
      if (!(cost_new < cost)) continue;
      accepted = true;
      report_.converged = cost - cost_new <= o.tolerance * cost_new;
      k_ = k_new;
      cost = cost_new;
      report_.cost.push_back(cost);
      report_.mean_norm_y.push_back(MeanNorm(y_new));
      mu = std::max(mu / 3, 1e-300);
    }
    std::fprintf(stderr, "best_fit: iteration %d, mean |Y| %.5g, cost %.5g, mu %.3g%s\n",
                 report_.iterations, report_.mean_norm_y.back(), cost, mu,
                 accepted ? "" : " (no descent)");
    if (!accepted) report_.converged = true;  // no descent left at this scale
    if (report_.converged) break;
  }
  report_.iterations = std::min(report_.iterations, o.max_iterations);
}

bool BestFit::LoadCache(const std::string& file, const Json& key) {
  return ReadJsonCache(file, key, "best_fit", [&](const Json& j) {
    const Eigen::MatrixXd k = MatrixFromJson(j.at("K"), "best_fit cache K", nu(), net_.size());
    const Json& r = j.at("report");
    report_ = BestFitReport{r.at("cost").get<std::vector<double>>(),
                            r.at("mean_norm_y").get<std::vector<double>>(),
                            r.at("iterations").get<int>(), r.at("converged").get<bool>()};
    k_ = k;
  });
}

void BestFit::WriteCache(const std::string& file, const Json& key) const {
  WriteJsonCache(file, key, Json{{"K", MatrixToJson(k_, "K")}, {"report", ReportToJson(report_)}},
                 "best_fit");
}

}  // namespace taskff
