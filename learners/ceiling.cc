#include "learners/ceiling.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "src/io/cache.h"
#include "src/io/text.h"

namespace taskff {

namespace {

std::vector<double> Key(const Eigen::Ref<const Eigen::VectorXd>& p) {
  return std::vector<double>(p.data(), p.data() + p.size());
}

Json OptimumToJson(const std::vector<double>& p, const TaskOptimum& o) {
  return Json{{"p", p},
              {"u", std::vector<double>(o.u.data(), o.u.data() + o.u.size())},
              {"cost", o.cost},
              {"cost_zero", o.cost_zero},
              {"gradient_ratio", o.gradient_ratio},
              {"iterations", o.iterations},
              {"converged", o.converged},
              {"status", o.status},
              {"runs", o.runs}};
}

TaskOptimum OptimumFromJson(const Json& j, int nu, const std::string& what) {
  TaskOptimum o;
  o.u = MatrixFromJson(Json{{"rows", nu}, {"cols", 1}, {"data", j.at("u")}}, what + " u", nu, 1);
  o.cost = j.at("cost").get<double>();
  o.cost_zero = j.at("cost_zero").get<double>();
  o.gradient_ratio = j.at("gradient_ratio").get<double>();
  o.iterations = IntegerAs<int>(j.at("iterations"), "iterations");
  o.converged = j.at("converged").get<bool>();
  o.runs = j.value("runs", 0L);  // states saved before runs were counted lack it
  o.status = j.value("status", o.converged ? "cost" : "max_iterations");
  return o;
}

}  // namespace

namespace {

struct Config {
  Json options;
  TaskPlanOptions lm;
  bool online;
};

Config Parse(const Json& options) {
  OptionReader r(options, LearnerWho(Ceiling::kName));
  TaskPlanOptions defaults;
  defaults.rho = 1e-7;
  defaults.solver.initial_damping = 1e-6;
  defaults.solver.max_iterations = 30;
  defaults.solver.cost_tolerance = 1e-6;
  const TaskPlanOptions lm = TaskPlanOptions::FromReader(&r, defaults);
  const bool online = r.Bool("online", false);
  return Config{r.Finish(), lm, online};
}

}  // namespace

void Ceiling::CheckOptions(const Json& options, const LearnerContext& /*context*/) {
  Parse(options);
}

Ceiling::Ceiling(const Json& options, const LearnerContext& context)
    : LearnerBase(context, Parse(options).options), memory_(std::make_shared<Memory>()) {
  const Config config = Parse(options);
  lm_ = config.lm;
  online_ = config.online;
  if (!context.model)
    throw std::invalid_argument(LearnerWho(Ceiling::kName) +
                                " needs the plant as its offline model");
}

TaskOptimum Ceiling::Solve(const Eigen::VectorXd& p) const {
  // format 2: the cache holds the runs of the solve (older ones are not read back).
  const Json key{{"model", context().model_id}, {"lm", lm_.ToJson()}, {"p", Key(p)}, {"format", 2}};
  TaskOptimum o;
  if (context().cache.Read("ceiling", key, "ceiling",
                           [&](const Json& j) { o = OptimumFromJson(j, nu(), "ceiling cache"); })) {
    context().CreditModelRuns(o.runs);
    return o;
  }
  const auto runs = std::make_shared<RunCounter>();  // this solve's own count
  const std::unique_ptr<Plant> plant =
      std::make_unique<CountingPlant>(context().model->Clone(), runs);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nu());
  const TaskPlan r = PlanTask(plant.get(), p, zero, lm_);
  if (r.status == LmStatus::kFailed)
    throw std::runtime_error(LearnerWho(Ceiling::kName) + ": " + r.message);
  o.u = r.u;
  o.cost = r.cost;
  o.cost_zero = plant->Run(p, zero).y.squaredNorm();
  o.gradient_ratio = r.gradient_start > 0 ? r.gradient_end / r.gradient_start : 0;
  o.iterations = r.iterations;
  o.converged = r.converged();
  o.status = ToString(r.status);
  o.runs = runs->value();
  context().cache.Write("ceiling", key, OptimumToJson(Key(p), o), "ceiling");
  return o;
}

TaskOptimum Ceiling::Optimum(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const std::vector<double> key = Key(p);
  {
    std::unique_lock<std::mutex> lock(memory_->mutex);
    memory_->solved.wait(lock, [&] { return memory_->solving.count(key) == 0; });
    const auto it = memory_->optima.find(key);
    if (it != memory_->optima.end()) return it->second;
    memory_->solving.insert(key);
  }
  // Solved outside the lock: the held-out workers solve their tasks side by side; one
  // asking for the p another is solving waits above (each p is solved, and counted, once).
  TaskOptimum o;
  try {
    o = Solve(p);
  } catch (...) {
    std::lock_guard<std::mutex> lock(memory_->mutex);
    memory_->solving.erase(key);
    memory_->solved.notify_all();
    throw;
  }
  std::lock_guard<std::mutex> lock(memory_->mutex);
  memory_->optima.emplace(key, o);
  memory_->solving.erase(key);
  memory_->solved.notify_all();
  ReportProgress(memory_->optima.size());
  return o;
}

void Ceiling::ReportProgress(std::size_t known) {
  if (known % 10 == 0) std::fprintf(stderr, "ceiling: %zu task optima known\n", known);
}

void Ceiling::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                        Eigen::Ref<Eigen::VectorXd> u) const {
  u = Optimum(p).u;
}

void Ceiling::DoPropose(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> u) {
  if (online_)
    DoPredict(p, u);
  else
    u.setZero();
}

Json Ceiling::DoReport() const {
  std::vector<double> ratios;
  int converged = 0, iterations = 0;
  std::map<std::string, int> stopped_by;  // the solver's status: why each solve stopped
  {
    std::lock_guard<std::mutex> lock(memory_->mutex);
    for (const auto& [p, o] : memory_->optima) {
      ratios.push_back(o.gradient_ratio);
      converged += o.converged ? 1 : 0;
      iterations = std::max(iterations, o.iterations);
      ++stopped_by[o.status];
    }
  }
  if (ratios.empty()) return Json{{"tasks", 0}};
  std::sort(ratios.begin(), ratios.end());
  Json report{{"tasks", ratios.size()},
              {"converged", converged},
              {"stopped_by", stopped_by},
              {"gradient_ratio_max", ratios.back()},
              {"gradient_ratio_median", ratios[ratios.size() / 2]},
              {"iterations_max", iterations}};
  // A solve that stopped with no descent or at its iteration limit, its gradient not small:
  // where Y(U) is only piecewise smooth (friction, torque limits) the finite-difference
  // Jacobian is a secant, not a derivative, and that task's ceiling is a lower bound.
  const auto count = [&](const char* status) {
    const auto it = stopped_by.find(status);
    return it == stopped_by.end() ? 0 : it->second;
  };
  const int stalled = count("no_descent") + count("max_iterations");
  if (stalled > 0) {
    report["note"] = std::to_string(stalled) + " of " + std::to_string(ratios.size()) +
                     " solves stopped before converging (no descent or the iteration limit; "
                     "gradient ratio up to " +
                     FormatDouble(ratios.back()) +
                     "): where Y(U) is only piecewise smooth (friction, torque limits) the "
                     "finite-difference Jacobian is a secant, and those tasks' optima are "
                     "lower bounds";
  }
  return report;
}

Json Ceiling::DoSaveState() const {
  Json optima = Json::array();
  std::lock_guard<std::mutex> lock(memory_->mutex);
  for (const auto& [p, o] : memory_->optima) optima.push_back(OptimumToJson(p, o));
  return Json{{"optima", optima}};
}

void Ceiling::DoLoadState(const Json& state) {
  std::map<std::vector<double>, TaskOptimum> optima;
  for (const Json& j : state.at("optima")) {
    const std::vector<double> p = j.at("p").get<std::vector<double>>();
    if (static_cast<int>(p.size()) != np())
      throw std::invalid_argument("ceiling state: a task of the wrong size");
    optima.emplace(p, OptimumFromJson(j, nu(), "ceiling state"));
  }
  long runs = 0;  // a resumed run has spent them all the same (SPEC §9)
  for (const auto& [p, o] : optima) runs += o.runs;
  context().CreditModelRuns(runs);
  std::lock_guard<std::mutex> lock(memory_->mutex);
  memory_->optima = std::move(optima);
}

}  // namespace taskff
