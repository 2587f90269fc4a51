#include "learners/model_plans.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "src/io/text.h"

namespace taskff {

ModelPlans::ModelPlans(const ModelPlanOptions& options, const TaskBox& box)
    : options_(options), lower_(box.lower()), range_(box.upper() - box.lower()) {
  for (Eigen::Index a = 0; a < range_.size(); ++a)
    if (!(range_[a] > 0)) range_[a] = 1;
}

const ModelPlans::Entry* ModelPlans::Nearest(const std::vector<Entry>& entries,
                                             const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const Entry* best = nullptr;
  double closest = std::numeric_limits<double>::infinity();
  for (const Entry& e : entries) {  // the first of equals: the order is the learner's
    const double d = (e.p - p).cwiseQuotient(range_).squaredNorm();
    if (d < closest) closest = d, best = &e;
  }
  return best;
}

Eigen::MatrixXd ModelPlans::Slope(Plant* plant, const Eigen::Ref<const Eigen::VectorXd>& p,
                                  const TaskPlan& r) const {
  const Eigen::MatrixXd& g = r.jacobian;
  Eigen::MatrixXd yp(g.rows(), p.size());
  for (Eigen::Index a = 0; a < p.size(); ++a) {
    Eigen::VectorXd q = p;
    const double h = 1e-5 * range_[a];
    q[a] += h;
    const TaskResult run = plant->Run(q, r.u);
    if (!run.ok()) return {};
    yp.col(a) = (run.y - r.y) / h;
  }
  Eigen::MatrixXd a = g.transpose() * g;
  a.diagonal().array() += options_.plan.rho;
  return -a.ldlt().solve(g.transpose() * yp);
}

TaskPlan ModelPlans::PlanFrom(const Plant& model, const Eigen::Ref<const Eigen::VectorXd>& p,
                              const std::vector<Entry>& starts, bool jacobian,
                              int warm_iterations) const {
  const std::unique_ptr<Plant> plant = model.Clone();
  TaskPlanOptions o = options_.plan;
  o.final_jacobian = jacobian;
  const Entry* start = options_.warm ? Nearest(starts, p) : nullptr;
  Eigen::VectorXd u0;
  TaskResult at_start;
  if (start != nullptr) {  // a neighbour's plan worse than none here: none (a run to tell)
    u0 = start->u;
    if (start->dudp.size() > 0) u0 += start->dudp * (p - start->p);
    const TaskResult at_zero = plant->Run(p, Eigen::VectorXd::Zero(model.nu()));
    at_start = plant->Run(p, u0);
    const double zero_cost = at_zero.ok() ? at_zero.y.squaredNorm() : INFINITY;
    const double start_cost =
        at_start.ok() ? at_start.y.squaredNorm() + o.rho * u0.squaredNorm() : INFINITY;
    if (!(start_cost < zero_cost)) start = nullptr;
  }
  TaskPlan r;
  if (start != nullptr) {
    o.solver.max_iterations = warm_iterations;
    o.broyden_iterations = options_.broyden;
    if (options_.warm_mu > 0) o.solver.initial_damping = options_.warm_mu;
    const bool neighbour = !options_.fresh && start->g.size() > 0;
    r = PlanTaskFrom(plant.get(), p, u0, at_start, o, neighbour ? &start->g : nullptr);
  } else {
    r = PlanTask(plant.get(), p, Eigen::VectorXd::Zero(model.nu()), o);
  }
  if (r.status == LmStatus::kFailed) r.u = Eigen::VectorXd::Zero(model.nu());  // no plan: U = 0
  return r;
}

TaskPlan ModelPlans::Propose(const Plant& model, const Eigen::Ref<const Eigen::VectorXd>& p,
                             bool jacobian) {
  TaskPlan r = PlanFrom(model, p, recent_, jacobian || options_.warm, options_.warm_iterations);
  if (options_.warm && r.status != LmStatus::kFailed) {
    Eigen::MatrixXd dudp;
    if (options_.tangent) dudp = Slope(model.Clone().get(), p, r);
    recent_.push_back({p, r.u, r.jacobian, dudp});
    if (static_cast<int>(recent_.size()) > options_.window) recent_.erase(recent_.begin());
    if (options_.heldout_current && static_cast<int>(current_.size()) < options_.window)
      current_.push_back(recent_.back());
  }
  return r;
}

Eigen::VectorXd ModelPlans::Predict(const Plant& model, const std::string& model_key,
                                    const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const bool current = !current_.empty();
  const std::string version = model_key + "#" + std::to_string(changes_) +
                              (current ? "#" + std::to_string(current_.size()) : "");
  std::string task;
  for (Eigen::Index a = 0; a < p.size(); ++a) task += FormatDouble(p[a]) + ",";
  {
    std::lock_guard<std::mutex> lock(memo_->mutex);
    const auto m = memo_->plans.find(version);
    if (m != memo_->plans.end()) {
      const auto it = m->second.find(task);
      if (it != m->second.end()) return it->second;
    }
  }
  const int iterations =
      options_.heldout_iterations > 0 ? options_.heldout_iterations : options_.warm_iterations;
  Eigen::VectorXd u = PlanFrom(model, p, current ? current_ : frozen_, false, iterations).u;
  std::lock_guard<std::mutex> lock(memo_->mutex);
  if (memo_->plans.count(version) == 0) {  // a model's plans: the last few models' kept
    memo_->order.push_back(version);
    if (memo_->order.size() > Memo::kModels) {
      memo_->plans.erase(memo_->order.front());
      memo_->order.erase(memo_->order.begin());
    }
  }
  memo_->plans[version].emplace(task, u);
  return u;
}

void ModelPlans::ModelChanged() {
  frozen_ = recent_;
  ++changes_;
  current_.clear();
}

namespace {

Json EntriesToJson(const std::vector<ModelPlans::Entry>& entries) {
  Json list = Json::array();
  for (const ModelPlans::Entry& e : entries) {
    list.push_back({{"p", MatrixToJson(e.p, "p")},
                    {"u", MatrixToJson(e.u, "u")},
                    {"g", MatrixToJson(e.g, "g")}});
    if (e.dudp.size() > 0) list.back()["dudp"] = MatrixToJson(e.dudp, "dudp");
  }
  return list;
}

std::vector<ModelPlans::Entry> EntriesFromJson(const Json& list, int np, int nu, int ny,
                                               std::size_t most, const std::string& what) {
  if (!list.is_array() || list.size() > most)
    throw std::invalid_argument(what + ": not a list of at most " + std::to_string(most) +
                                " plans");
  std::vector<ModelPlans::Entry> entries;
  for (const Json& e : list) {
    entries.push_back({MatrixFromJson(e.at("p"), what + " p", np, 1),
                       MatrixFromJson(e.at("u"), what + " u", nu, 1),
                       MatrixFromJson(e.at("g"), what + " g", ny, nu),
                       e.contains("dudp") ? MatrixFromJson(e.at("dudp"), what + " dudp", nu, np)
                                          : Eigen::MatrixXd()});
  }
  return entries;
}

}  // namespace

Json ModelPlans::ToJson() const {
  return Json{{"recent", EntriesToJson(recent_)},
              {"frozen", EntriesToJson(frozen_)},
              {"changes", changes_},
              {"current", EntriesToJson(current_)}};
}

void ModelPlans::FromJson(const Json& state, int np, int nu, int ny, const std::string& what) {
  const std::size_t most = static_cast<std::size_t>(options_.window);
  std::vector<Entry> recent =
      EntriesFromJson(state.at("recent"), np, nu, ny, most, what + "recent");
  std::vector<Entry> frozen =
      EntriesFromJson(state.at("frozen"), np, nu, ny, most, what + "frozen");
  const long changes =
      IntegerIn(state.at("changes"), what + "changes", 0, std::numeric_limits<long>::max());
  std::vector<Entry> current =
      state.contains("current")
          ? EntriesFromJson(state.at("current"), np, nu, ny, most, what + "current")
          : std::vector<Entry>();
  recent_ = std::move(recent);
  frozen_ = std::move(frozen);
  changes_ = changes;
  current_ = std::move(current);
  memo_ = std::make_shared<Memo>();  // another state: none of the plans memoized is its
}

}  // namespace taskff
