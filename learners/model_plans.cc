#include "learners/model_plans.h"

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

TaskPlan ModelPlans::PlanFrom(const Plant& model, const Eigen::Ref<const Eigen::VectorXd>& p,
                              const std::vector<Entry>& starts, bool jacobian) const {
  const std::unique_ptr<Plant> plant = model.Clone();
  TaskPlanOptions o = options_.plan;
  o.final_jacobian = jacobian;
  const Entry* start = options_.warm ? Nearest(starts, p) : nullptr;
  if (start != nullptr) {  // a neighbour's plan worse than none here: none (a run to tell)
    const TaskResult at_zero = plant->Run(p, Eigen::VectorXd::Zero(model.nu()));
    const TaskResult at_start = plant->Run(p, start->u);
    const double zero_cost = at_zero.ok() ? at_zero.y.squaredNorm() : INFINITY;
    const double start_cost =
        at_start.ok() ? at_start.y.squaredNorm() + o.rho * start->u.squaredNorm() : INFINITY;
    if (!(start_cost < zero_cost)) start = nullptr;
  }
  TaskPlan r;
  if (start != nullptr) {
    o.solver.max_iterations = options_.warm_iterations;
    o.broyden_iterations = options_.broyden;
    if (options_.warm_mu > 0) o.solver.initial_damping = options_.warm_mu;
    r = PlanTask(plant.get(), p, start->u, o, start->g.size() > 0 ? &start->g : nullptr);
  } else {
    r = PlanTask(plant.get(), p, Eigen::VectorXd::Zero(model.nu()), o);
  }
  if (r.status == LmStatus::kFailed) r.u = Eigen::VectorXd::Zero(model.nu());  // no plan: U = 0
  return r;
}

TaskPlan ModelPlans::Propose(const Plant& model, const Eigen::Ref<const Eigen::VectorXd>& p,
                             bool jacobian) {
  TaskPlan r = PlanFrom(model, p, recent_, jacobian || options_.warm);
  if (options_.warm && r.status != LmStatus::kFailed) {
    recent_.push_back({p, r.u, r.jacobian});
    if (static_cast<int>(recent_.size()) > options_.window) recent_.erase(recent_.begin());
  }
  return r;
}

Eigen::VectorXd ModelPlans::Predict(const Plant& model, const std::string& model_key,
                                    const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const std::string version = model_key + "#" + std::to_string(changes_);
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
  Eigen::VectorXd u = PlanFrom(model, p, frozen_, false).u;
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
}

namespace {

Json EntriesToJson(const std::vector<ModelPlans::Entry>& entries) {
  Json list = Json::array();
  for (const ModelPlans::Entry& e : entries)
    list.push_back({{"p", MatrixToJson(e.p, "p")},
                    {"u", MatrixToJson(e.u, "u")},
                    {"g", MatrixToJson(e.g, "g")}});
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
                       MatrixFromJson(e.at("g"), what + " g", ny, nu)});
  }
  return entries;
}

}  // namespace

Json ModelPlans::ToJson() const {
  return Json{{"recent", EntriesToJson(recent_)},
              {"frozen", EntriesToJson(frozen_)},
              {"changes", changes_}};
}

void ModelPlans::FromJson(const Json& state, int np, int nu, int ny, const std::string& what) {
  const std::size_t most = static_cast<std::size_t>(options_.window);
  std::vector<Entry> recent =
      EntriesFromJson(state.at("recent"), np, nu, ny, most, what + "recent");
  std::vector<Entry> frozen =
      EntriesFromJson(state.at("frozen"), np, nu, ny, most, what + "frozen");
  const long changes =
      IntegerIn(state.at("changes"), what + "changes", 0, std::numeric_limits<long>::max());
  recent_ = std::move(recent);
  frozen_ = std::move(frozen);
  changes_ = changes;
  memo_ = std::make_shared<Memo>();  // another state: none of the plans memoized is its
}

}  // namespace taskff
