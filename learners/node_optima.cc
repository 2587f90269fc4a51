#include "learners/node_optima.h"

#include <atomic>
#include <stdexcept>

namespace taskff {

namespace {

constexpr char kCachePrefix[] = "node_optima";

Json CacheKey(const std::string& model_id, const Eigen::Ref<const Eigen::MatrixXd>& centers,
              const TaskPlanOptions& options) {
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

NodeOptima ComputeNodeOptima(const Plant& model, const std::string& model_id,
                             const Eigen::Ref<const Eigen::MatrixXd>& centers,
                             const TaskPlanOptions& options, int threads,
                             const OfflineCache& cache) {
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
    const TaskPlan r = PlanTask(plant, q, zero, options);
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

NodeOptima OfflineNodeOptima(const LearnerContext& c, const RbfNetwork& net,
                             const TaskPlanOptions& lm, const std::string& learner) {
  if (!c.model) {
    throw std::invalid_argument("learner '" + learner + "' needs an offline model plant");
  }
  NodeOptima nodes = ComputeNodeOptima(*c.model, c.model_id, net.centers(), lm, c.threads, c.cache);
  if (nodes.cached) c.CreditModelRuns(nodes.runs);
  return nodes;
}

}  // namespace taskff
