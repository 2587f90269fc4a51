#include "learners/best_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "src/io/cache.h"
#include "src/io/files.h"
#include "src/numerics/random.h"
#include "src/plants/task_plan.h"

namespace taskff {

// Bumped when the solver changes what it computes for the same options, or the cache what
// it holds (3: the runs of the fit), so that an older cache is not read back as this one's.
constexpr int kSolverVersion = 3;

struct BestFit::Config {
  Json options;
  RbfNetwork net;
  double rho = 0, damping = 0, ridge = 0, tolerance = 0, gradient_tolerance = 0, step_tolerance = 0,
         fd_step = 0;
  int training = 0, training_seed = 0, max_iterations = 0;
  std::string start_state{};
  double start_perturbation = 0;

  explicit Config(RbfNetwork network) : net(std::move(network)) {}

  static Config Parse(const Json& options, const LearnerContext& c) {
    OptionReader r(options, LearnerWho(BestFit::kName));
    if (options.is_object() && options.contains("mu")) {
      r.Fail("mu", options["mu"],
             "replaced by 'damping', the initial damping relative to the largest curvature");
    }
    RbfNetwork net = ReadRbfOptions(&r, c);
    Config f(std::move(net));
    f.rho = r.Number("rho", 1e-6, "≥ 0", NonNegative);
    f.training = r.Integer("training", 400, 1);
    f.training_seed = r.Integer("training_seed", 4242, 0);
    f.damping = r.Number("damping", 1e-6, "positive", Positive);
    f.ridge = r.Number("ridge", 1e-9, "positive", Positive);
    f.max_iterations = r.Integer("max_iterations", 30, 1);
    f.tolerance = r.Number("tolerance", 1e-4, "≥ 0", NonNegative);
    f.gradient_tolerance = r.Number("gradient_tolerance", 1e-6, "≥ 0", NonNegative);
    f.step_tolerance = r.Number("step_tolerance", 1e-8, "≥ 0", NonNegative);
    f.fd_step = r.Number("fd_step", 1e-3, "positive", Positive);
    const Json* start = r.Raw("start_state");
    if (start != nullptr && (!start->is_string() || start->get<std::string>().empty()))
      r.Fail("start_state", *start, "must be the path of a best_fit learner_state.json");
    if (start != nullptr) f.start_state = start->get<std::string>();
    if (start != nullptr)
      f.start_perturbation = r.Number("start_perturbation", 0.0, "≥ 0", NonNegative);
    else if (options.is_object() && options.contains("start_perturbation"))
      r.Fail("start_perturbation", options["start_perturbation"], "applies only with start_state");
    f.options = r.Finish();
    return f;
  }
};

namespace {

// The plant's outputs (and Jacobians, if g is not null) at U_i = KΦ_i for every training
// task, in parallel. Returns the mean cost, or +∞ if a task diverged.
double Evaluate(const Plant& model, const LearnerContext& c, const RbfNetwork& net,
                const Eigen::MatrixXd& training, const Eigen::MatrixXd& k, double rho,
                double fd_step, Eigen::MatrixXd* y, std::vector<Eigen::MatrixXd>* g,
                const std::string& label) {
  const int m = static_cast<int>(training.cols());
  y->resize(c.ny, m);
  if (g != nullptr) g->assign(m, Eigen::MatrixXd());
  Eigen::VectorXd cost(m);
  ForEachTaskParallel(model, m, c.threads, label, [&](Plant* plant, int i) {
    const Eigen::VectorXd p = training.col(i);
    const Eigen::VectorXd u = k * net.Regressor(p);
    const TaskResult r = plant->Run(p, u);
    cost[i] = r.ok() ? r.y.squaredNorm() + rho * u.squaredNorm() : INFINITY;
    y->col(i) = r.ok() ? r.y : Eigen::VectorXd::Zero(c.ny);
    if (g != nullptr && r.ok()) (*g)[i] = CentralDifferenceJacobian(plant, p, u, fd_step);
  });
  return cost.mean();
}

double MeanNorm(const Eigen::MatrixXd& y) { return y.colwise().norm().mean(); }

// max_i max diag(G_iᵀG_i): the largest curvature of the task costs, μ's scale.
double CurvatureScale(const std::vector<Eigen::MatrixXd>& g) {
  double scale = 0;
  for (const Eigen::MatrixXd& gi : g)
    scale = std::max(scale, gi.colwise().squaredNorm().maxCoeff());
  return scale;
}

Json ReportToJson(const BestFitReport& r) {
  return Json{{"cost", r.cost},
              {"mean_norm_y", r.mean_norm_y},
              {"mu", r.mu},
              {"gradient", r.gradient},
              {"iterations", r.iterations},
              {"converged", r.converged},
              {"stopped_by", r.stopped_by},
              {"runs", r.runs}};
}

BestFitReport ReportFromJson(const Json& r) {
  BestFitReport report;
  report.cost = r.at("cost").get<std::vector<double>>();
  report.mean_norm_y = r.at("mean_norm_y").get<std::vector<double>>();
  report.mu = r.at("mu").get<std::vector<double>>();
  report.gradient = r.at("gradient").get<std::vector<double>>();
  report.iterations = IntegerAs<int>(r.at("iterations"), "iterations");
  report.converged = r.at("converged").get<bool>();
  report.stopped_by = r.at("stopped_by").get<std::string>();
  report.runs = r.value("runs", 0L);  // states saved before runs were counted lack it
  return report;
}

}  // namespace

void BestFit::CheckOptions(const Json& options, const LearnerContext& context) {
  Config::Parse(options, context);
}

BestFit::BestFit(const Json& options, const LearnerContext& context)
    : BestFit(Config::Parse(options, context), context, std::in_place) {}

BestFit::BestFit(Config config, const LearnerContext& context, std::in_place_t)
    : LearnerBase(context, std::move(config.net), std::move(config.options)) {
  if (!context.model)
    throw std::invalid_argument(LearnerWho(BestFit::kName) +
                                " needs the plant as its offline model");
  Rng rng(DeriveSeed(static_cast<std::uint64_t>(config.training_seed), "best_fit training"));
  training_.resize(np(), config.training);
  for (int i = 0; i < config.training; ++i) {
    for (int a = 0; a < np(); ++a)
      training_(a, i) = rng.Uniform(context.box_lower[a], context.box_upper[a]);
  }
  if (context.restoring) return;  // K and the report come with the state
  const Json key{{"model", context.model_id},
                 {"centers", MatrixToJson(net_.centers(), "centers")},
                 {"options", options()},
                 {"solver", kSolverVersion}};
  if (LoadCache(key)) return;
  Start(config);
  Fit(config);
  WriteCache(key);
}

// K = 0, or the K of start_state perturbed by start_perturbation × its rms entry.
void BestFit::Start(const Config& o) {
  if (o.start_state.empty()) return;
  const std::string what =
      LearnerWho(BestFit::kName) + ": option 'start_state' = \"" + o.start_state + "\"";
  const Json payload =
      OpenSealedJson(ReadTextFile(o.start_state), kLearnerStateFormat, kLearnerStateVersion, what);
  const Json& saved = payload.at("learner");
  if (saved.value("learner", "") != "best_fit")
    throw std::invalid_argument(what + ": not a best_fit state");
  k_ = MatrixFromJson(saved.at("state").at("K"), what + " K", nu(), net_.size());
  const double rms = k_.norm() / std::sqrt(static_cast<double>(k_.size()));
  Rng rng(DeriveSeed(static_cast<std::uint64_t>(o.training_seed), "best_fit start perturbation"));
  for (Eigen::Index i = 0; i < k_.size(); ++i)
    k_.data()[i] += o.start_perturbation * rms * rng.Normal();
}

// best_fit's objective as the one solver sees it (levenberg_marquardt.h): linearized by
// fresh Jacobians of every training task at K = k_ (not at the start: the first evaluation
// made them), each trial K the certainty-equivalent solve with the damping as its step
// weight μ, its gain ratio the actual decrease of the mean cost over the model's.
class BestFit::FitProblem final : public LeastSquaresProblem {
 public:
  FitProblem(BestFit* fit, const Config& o, const Plant& model)
      : fit_(fit), o_(o), model_(model), solver_(fit->nu(), fit->net_.size(), o.training) {}

  // The first evaluation, with the Jacobians: returns the mean cost at K = k_.
  double Start() {
    cost_ = Evaluate(model_, fit_->context(), fit_->net_, fit_->training_, fit_->k_, o_.rho,
                     o_.fd_step, &y_, &g_, "best_fit Jacobians, iteration 1");
    fresh_ = true;
    return cost_;
  }
  // max_i max diag(G_iᵀG_i) at the start: the damping's scale.
  double CurvatureScale() const { return taskff::CurvatureScale(g_); }
  const Eigen::MatrixXd& y() const { return y_; }

  double Linearize() override {
    ++iteration_;
    if (!fresh_) {
      Evaluate(model_, fit_->context(), fit_->net_, fit_->training_, fit_->k_, o_.rho, o_.fd_step,
               &y_, &g_, "best_fit Jacobians, iteration " + std::to_string(iteration_));
    }
    fresh_ = false;
    const double gradient = fit_->Linearize(o_, y_, g_, &solver_);
    model_before_ = solver_.ModelCost(fit_->k_, o_.rho);
    return gradient;
  }
  bool SolveDamped(double mu) override {
    mu_ = mu;
    if (!solver_.Solve(CertaintyEquivalentOptions{o_.rho, mu, o_.ridge}, fit_->k_, &k_new_))
      return false;
    predicted_ = model_before_ - solver_.ModelCost(k_new_, o_.rho);
    return true;
  }
  double TrialCost() override {
    trial_cost_ = Evaluate(model_, fit_->context(), fit_->net_, fit_->training_, k_new_, o_.rho,
                           o_.fd_step, &y_new_, nullptr, "");
    std::fprintf(stderr, "best_fit: iteration %d, mu %.3g: mean |Y| %.6g, cost %.6g → %.6g%s\n",
                 iteration_, mu_, MeanNorm(y_new_), cost_, trial_cost_,
                 trial_cost_ < cost_ ? "" : " (rejected)");
    return trial_cost_;
  }
  double GainRatio(double actual) const override {
    return static_cast<double>(o_.training) * actual / predicted_;
  }
  void AcceptTrial() override {
    step_ = (k_new_ - fit_->k_).norm();
    fit_->k_ = k_new_;
    y_ = y_new_;
    cost_ = trial_cost_;
    BestFitReport& r = fit_->report_;
    r.cost.push_back(cost_);
    r.mean_norm_y.push_back(MeanNorm(y_));
    r.mu.push_back(mu_);
  }
  double StepNorm() const override { return step_; }
  double ParameterNorm() const override { return fit_->k_.norm(); }

 private:
  BestFit* fit_;
  const Config& o_;
  const Plant& model_;
  CertaintyEquivalentSolver solver_;
  Eigen::MatrixXd y_, y_new_, k_new_;
  std::vector<Eigen::MatrixXd> g_;
  double cost_ = 0, trial_cost_ = 0, model_before_ = 0, predicted_ = 0, mu_ = 0, step_ = 0;
  int iteration_ = 0;
  bool fresh_ = false;
};

void BestFit::Fit(const Config& o) {
  const auto runs = std::make_shared<RunCounter>();  // the fit's own count, for its report
  const CountingPlant model(context().model->Clone(), runs);
  FitProblem problem(this, o, model);
  const double cost = problem.Start();
  report_ = BestFitReport();
  report_.cost = {cost};
  report_.mean_norm_y = {MeanNorm(problem.y())};
  LevenbergMarquardtOptions solver;
  solver.damping = LevenbergMarquardtOptions::Damping::kGainRatio;
  solver.initial_damping = o.damping * problem.CurvatureScale();
  solver.min_damping = 1e-16 * problem.CurvatureScale();
  solver.max_iterations = o.max_iterations;
  solver.cost_tolerance = o.tolerance;
  solver.gradient_tolerance = o.gradient_tolerance;
  solver.step_tolerance = o.step_tolerance;
  const LevenbergMarquardtSummary summary = MinimizeLeastSquares(&problem, cost, solver);
  report_.gradient = summary.gradient;
  report_.iterations = summary.iterations;
  report_.stopped_by = ToString(summary.status);
  report_.converged = summary.converged();
  report_.runs = runs->value();
  std::fprintf(stderr,
               "best_fit: %s (stopped by %s) after %d Jacobian evaluations, mean |Y| %.5g\n",
               report_.converged ? "converged" : "NOT converged", report_.stopped_by.c_str(),
               report_.iterations, report_.mean_norm_y.back());
}

// The linear model of every training task at K = k_ into the solver, Ẑ_i = Y_i − G_i U_i;
// returns the gradient's size ‖Σ_i (G_iᵀY_i + ρU_i)Φ_iᵀ‖_F / M (half the mean cost's).
double BestFit::Linearize(const Config& o, const Eigen::MatrixXd& y,
                          const std::vector<Eigen::MatrixXd>& g,
                          CertaintyEquivalentSolver* solver) const {
  solver->Clear();
  Eigen::MatrixXd gradient = Eigen::MatrixXd::Zero(nu(), net_.size());
  for (int i = 0; i < o.training; ++i) {
    const Eigen::VectorXd phi = net_.Regressor(training_.col(i));
    const Eigen::VectorXd u = k_ * phi;
    solver->Add(phi, g[i], y.col(i) - g[i] * u);
    gradient.noalias() += (g[i].transpose() * y.col(i) + o.rho * u) * phi.transpose();
  }
  return gradient.norm() / o.training;
}

Json BestFit::DoReport() const { return ReportToJson(report_); }

Json BestFit::DoSaveState() const {
  Json state = FixedWeightsLearner::DoSaveState();
  state["report"] = ReportToJson(report_);
  return state;
}

void BestFit::DoLoadState(const Json& state) {
  FixedWeightsLearner::DoLoadState(state);
  report_ = ReportFromJson(state.at("report"));
}

bool BestFit::LoadCache(const Json& key) {
  return context().cache.Read("best_fit", key, "best_fit", [&](const Json& j) {
    const Eigen::MatrixXd k = MatrixFromJson(j.at("K"), "best_fit cache K", nu(), net_.size());
    report_ = ReportFromJson(j.at("report"));
    k_ = k;
    context().CreditModelRuns(report_.runs);
  });
}

void BestFit::WriteCache(const Json& key) const {
  context().cache.Write("best_fit", key,
                        Json{{"K", MatrixToJson(k_, "K")}, {"report", ReportToJson(report_)}},
                        "best_fit");
}

}  // namespace taskff
