#include "learners/probed_gauss_newton.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "src/numerics/random.h"

namespace taskff {

namespace {

std::string Who() { return LearnerWho(ProbedGaussNewton::kName); }
constexpr int kCarrySample = 1000;  // points of the box that carry K over to a finer network

}  // namespace

struct ProbedGaussNewton::Config {
  Json options;
  double rho = 0, mu = 0, ridge = 0, forgetting = 1, fd_step = 0, refine_mu = 0;
  double dead_ridge = 0, dead_threshold = kDeadInput;
  int solve_every = 1;
  std::vector<Stage> stages;

  static Config Parse(const Json& options, const LearnerContext& c) {
    OptionReader r(options, Who());
    Config f;
    f.stages.push_back(Stage{0, ReadRbfOptions(&r, c)});
    f.rho = r.Number("rho", 3e-9, "≥ 0", NonNegative);
    f.mu = r.Number("mu", 1e-7, "≥ 0", NonNegative);
    f.ridge = r.Number("ridge", 1e-9, "positive", Positive);
    f.forgetting =
        r.Number("forgetting", 1.0, "in (0, 1]", [](double x) { return x > 0 && x <= 1; });
    f.fd_step = r.Number("fd_step", 1e-3, "positive", Positive);
    f.solve_every = r.Integer("solve_every", 1, 1, 100000);
    f.refine_mu = r.Number("refine_mu", 1e-8, "≥ 0", NonNegative);
    if (r.Raw("dead_ridge") != nullptr)  // recorded only when given
      f.dead_ridge = r.Number("dead_ridge", 0.0, "≥ 0", NonNegative);
    if (r.Raw("dead_threshold") != nullptr)
      f.dead_threshold = r.Number("dead_threshold", kDeadInput, "in (0, 1)",
                                  [](double x) { return x > 0 && x < 1; });
    if (f.rho + f.refine_mu <= 0) r.Fail("refine_mu", f.refine_mu, "rho + refine_mu must be > 0");
    const Json stages = f.ParseStages(&r, c);
    f.options = r.Finish();
    if (!stages.empty()) f.options["stages"] = stages;
    return f;
  }

  // "stages": [{"at": tasks, "nodes": […], "width": w, "kernel": …}, …], in task order; each
  // read as the network options are. Returns them with their defaults filled in.
  Json ParseStages(OptionReader* r, const LearnerContext& c) {
    const Json* given = r->Raw("stages");
    if (given == nullptr) return Json();
    if (!given->is_array())
      r->Fail("stages", *given, "must be an array of {\"at\", \"nodes\", \"width\"}");
    Json resolved = Json::array();
    for (std::size_t i = 0; i < given->size(); ++i) {
      const std::string prefix = "stages[" + std::to_string(i) + "].";
      if (!(*given)[i].is_object())
        r->Fail(prefix.substr(0, prefix.size() - 1), (*given)[i], "must be an object");
      if (!(*given)[i].contains("at"))
        r->Fail(prefix + "at", Json(), "is required: the tasks from which the stage holds");
      OptionReader s((*given)[i], Who(), "option", prefix);
      const int at = s.Integer("at", 0, stages.back().at + 1, 1000000);
      stages.push_back(Stage{at, ReadRbfOptions(&s, c)});
      resolved.push_back(s.Finish());
    }
    return resolved;
  }
};

ProbedGaussNewton::ProbedGaussNewton(const Json& options, const LearnerContext& context)
    : ProbedGaussNewton(Config::Parse(options, context), context, std::in_place) {}

ProbedGaussNewton::ProbedGaussNewton(Config c, const LearnerContext& context, std::in_place_t)
    : LearnerBase(context, std::move(c.options)),
      rho_(c.rho),
      mu_(c.mu),
      ridge_(c.ridge),
      forgetting_(c.forgetting),
      fd_step_(c.fd_step),
      refine_mu_(c.refine_mu),
      dead_ridge_(c.dead_ridge),
      dead_threshold_(c.dead_threshold),
      solve_every_(c.solve_every),
      stages_(std::move(c.stages)),
      net_(stages_.front().net),
      k_(Eigen::MatrixXd::Zero(context.nu, net_.size())) {}

void ProbedGaussNewton::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                                  Eigen::Ref<Eigen::VectorXd> u) const {
  u.noalias() = k_ * net_.Regressor(p);
}

Outcome ProbedGaussNewton::DoObserve(const TaskRecord& /*task*/) {
  return Outcome::kUpdated;  // by the task's model, once Explore has measured its Jacobian
}

// NU probes: the task's Jacobian by forward differences at the U it ran with.
void ProbedGaussNewton::DoExplore(const TaskRecord& task, Probes* probes) {
  if (!task.result.ok()) return;
  const int n = nu();
  const Eigen::MatrixXd tasks = task.p.replicate(1, n);
  Eigen::MatrixXd inputs = task.u.replicate(1, n);
  inputs.diagonal().array() += fd_step_;
  const std::vector<TaskResult> runs = probes->RunMany(tasks, inputs, "jacobian");
  Eigen::MatrixXd j(ny(), n);
  for (int i = 0; i < n; ++i) {
    if (!runs[i].ok()) return;  // a probe diverged: the task is not kept
    j.col(i) = (runs[i].y - task.result.y) / fd_step_;
  }
  AddTask(task.p, task.u, task.result.y, j);
}

void ProbedGaussNewton::AddTask(const Eigen::Ref<const Eigen::VectorXd>& p,
                                const Eigen::Ref<const Eigen::VectorXd>& u,
                                const Eigen::Ref<const Eigen::VectorXd>& y,
                                const Eigen::Ref<const Eigen::MatrixXd>& j) {
  CheckVector(p, np(), Who() + ": task p");
  if (u.size() != nu() || y.size() != ny() || j.rows() != ny() || j.cols() != nu())
    throw std::invalid_argument(Who() + ": a task of the wrong size");
  p_.push_back(p);
  u_.push_back(u);
  y_.push_back(y);
  j_.push_back(j);
  while (stage_ + 1 < stages_.size() && stages_[stage_ + 1].at <= tasks()) GrowTo(stage_ + 1);
  if (tasks() % solve_every_ == 0) Solve();
}

// The certainty-equivalent solve over every task kept, each with its measured model
// (Ĝ_k = J_k, Ẑ_k = Y_k − J_k U_k) and weight λ^(N−k), applied as √w on Φ_k and Ẑ_k.
void ProbedGaussNewton::Solve() {
  CertaintyEquivalentSolver solver(nu(), net_.size(), tasks());
  Eigen::VectorXd phi(net_.size());
  Eigen::VectorXd z(ny());
  double w = 1;
  for (int k = tasks() - 1; k >= 0; --k, w *= forgetting_) {
    net_.Regressor(p_[k], phi);
    z = y_[k];
    z.noalias() -= j_[k] * u_[k];
    const double s = std::sqrt(w);
    const std::vector<int> dead = dead_ridge_ > 0 ? DeadInputs(j_[k]) : std::vector<int>();
    if (dead.empty()) {
      solver.Add(s * phi, j_[k], s * z);
      continue;
    }
    // Its dead inputs pulled towards 0: rows √ρ_d e_iᵀ below Ĝ_k, zeros below Ẑ_k.
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(ny() + static_cast<int>(dead.size()), nu());
    Eigen::VectorXd zz = Eigen::VectorXd::Zero(g.rows());
    g.topRows(ny()) = j_[k];
    zz.head(ny()) = s * z;
    for (std::size_t d = 0; d < dead.size(); ++d)
      g(ny() + static_cast<int>(d), dead[d]) = std::sqrt(dead_ridge_);
    solver.Add(s * phi, g, zz);
  }
  solver.Solve(CertaintyEquivalentOptions{rho_, mu_, ridge_}, k_, &k_);  // K kept if it fails
}

// The network of `stage`, K fitted by least squares to the feedforward of the present one
// at the tasks kept and at a fixed sample of the box.
void ProbedGaussNewton::GrowTo(std::size_t stage) {
  const RbfNetwork& next = stages_[stage].net;
  const TaskBox box = context().box();
  Rng rng(DeriveSeed(static_cast<std::uint64_t>(stage), "probed_gauss_newton growth"));
  const int m = tasks() + kCarrySample;
  Eigen::MatrixXd phi(next.size(), m);
  Eigen::MatrixXd target(nu(), m);
  Eigen::VectorXd q(np());
  for (int i = 0; i < m; ++i) {
    if (i < tasks()) {
      q = p_[i];
    } else {
      for (int a = 0; a < np(); ++a) q[a] = rng.Uniform(box.lower()[a], box.upper()[a]);
    }
    phi.col(i) = next.Regressor(q);
    target.col(i) = k_ * net_.Regressor(q);
  }
  Eigen::MatrixXd normal = phi * phi.transpose();
  normal.diagonal().array() += 1e-9 * normal.trace() / next.size();
  k_ = normal.llt().solve(phi * target.transpose()).transpose();
  net_ = next;
  stage_ = stage;
}

int ProbedGaussNewton::Nearest(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < tasks(); ++k) {
    const double d = (p_[k] - p).squaredNorm();
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

void ProbedGaussNewton::DoRefine(const TaskRecord& first, Refinement* refinement) const {
  const int nearest = Nearest(first.p);
  if (nearest < 0) return;  // nothing learned: no slope to step with
  GaussNewtonRefinement(j_[nearest], rho_, refine_mu_, first.u, first.result, refinement);
}

std::vector<int> ProbedGaussNewton::DeadInputs(const Eigen::MatrixXd& j) const {
  const Eigen::VectorXd norms = j.colwise().norm().transpose();
  const double largest = norms.maxCoeff();
  std::vector<int> dead;
  for (int i = 0; i < nu(); ++i)
    if (norms[i] <= dead_threshold_ * largest) dead.push_back(i);
  return dead;
}

Json ProbedGaussNewton::DoReport() const {
  int dead_tasks = 0, dead_max = 0;
  for (const Eigen::MatrixXd& j : j_) {
    const int dead = static_cast<int>(DeadInputs(j).size());
    dead_tasks += dead > 0 ? 1 : 0;
    dead_max = std::max(dead_max, dead);
  }
  Json report{
      {"tasks", tasks()}, {"tasks_with_dead_inputs", dead_tasks}, {"dead_inputs_max", dead_max}};
  if (dead_tasks > 0) {
    report["note"] = std::to_string(dead_tasks) + " of " + std::to_string(tasks()) +
                     " measured Jacobians have inputs with no effect (up to " +
                     std::to_string(dead_max) + " of " + std::to_string(nu()) +
                     "): the plant is not smooth there (a saturated drive or a stuck joint), "
                     "its probes measured secants, and those weights move by rho and mu alone" +
                     std::string(dead_ridge_ > 0 ? " and dead_ridge, which pulls them to 0" : "");
  }
  return report;
}

Json ProbedGaussNewton::DoSaveState() const {
  const int n = tasks();
  Eigen::MatrixXd p(np(), n), u(nu(), n), y(ny(), n), j(ny() * nu(), n);
  for (int k = 0; k < n; ++k) {
    p.col(k) = p_[k];
    u.col(k) = u_[k];
    y.col(k) = y_[k];
    j.col(k) = Eigen::Map<const Eigen::VectorXd>(j_[k].data(), j.rows());
  }
  return Json{{"K", MatrixToJson(k_, "K")},
              {"p", MatrixToJson(p, "p")},
              {"u", MatrixToJson(u, "u")},
              {"y", MatrixToJson(y, "y")},
              {"jacobians", MatrixToJson(j, "jacobians")}};
}

void ProbedGaussNewton::DoLoadState(const Json& state) {
  const std::string what = "probed_gauss_newton state ";
  const Eigen::MatrixXd p = MatrixFromJson(state.at("p"), what + "p", np(), -1);
  const int n = static_cast<int>(p.cols());
  const Eigen::MatrixXd u = MatrixFromJson(state.at("u"), what + "u", nu(), n);
  const Eigen::MatrixXd y = MatrixFromJson(state.at("y"), what + "y", ny(), n);
  const Eigen::MatrixXd j =
      MatrixFromJson(state.at("jacobians"), what + "jacobians", ny() * nu(), n);
  std::size_t stage = 0;
  while (stage + 1 < stages_.size() && stages_[stage + 1].at <= n) ++stage;
  const RbfNetwork& net = stages_[stage].net;
  Eigen::MatrixXd k = MatrixFromJson(state.at("K"), what + "K", nu(), net.size());
  p_.clear(), u_.clear(), y_.clear(), j_.clear();
  for (int i = 0; i < n; ++i) {
    p_.push_back(p.col(i));
    u_.push_back(u.col(i));
    y_.push_back(y.col(i));
    j_.push_back(Eigen::Map<const Eigen::MatrixXd>(j.col(i).data(), ny(), nu()));
  }
  stage_ = stage;
  net_ = net;
  k_ = std::move(k);
}

}  // namespace taskff
