#include "learners/learner_toolkit.h"

#include <algorithm>
#include <cmath>

#include "src/numerics/random.h"

namespace taskff {

FixedWeightsLearner::FixedWeightsLearner(LearnerContext context, RbfNetwork net, Json options)
    : Learner(std::move(context), std::move(options)),
      net_(std::move(net)),
      k_(Eigen::MatrixXd::Zero(nu(), net_.size())) {}

void FixedWeightsLearner::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                                    Eigen::Ref<Eigen::VectorXd> u) const {
  u.noalias() = k_ * net_.Regressor(p);
}

Json FixedWeightsLearner::DoSaveState() const { return Json{{"K", MatrixToJson(k_, "K")}}; }

void FixedWeightsLearner::DoLoadState(const Json& state) {
  k_ = MatrixFromJson(state.at("K"), name() + " state K", nu(), net_.size());
}

std::vector<int> DefaultRbfGrid(const LearnerContext& c) {
  if (c.np == 2) return {6, 6};
  std::vector<int> nodes;
  for (int a = 0; a < c.np; ++a) {
    const double range = c.box_upper[a] - c.box_lower[a];
    nodes.push_back(std::clamp(static_cast<int>(std::lround(range / (M_PI / 4))) + 1, 2, 9));
  }
  while (NodeCount(nodes, kMaxNodes) > kMaxDefaultNodes) {  // the widest axis loses a node
    int& widest = *std::max_element(nodes.begin(), nodes.end());
    if (widest <= 2) break;
    --widest;
  }
  return nodes;
}

RbfNetwork ReadRbfOptions(OptionReader* r, const LearnerContext& c) {
  std::vector<int> nodes = DefaultRbfGrid(c);
  nodes = r->IntVector("nodes", nodes, 1, /*allow_empty=*/false, kMaxNodesPerAxis);
  if (static_cast<int>(nodes.size()) != c.np) {
    r->Fail("nodes", nodes, "needs one entry per task parameter (" + std::to_string(c.np) + ")");
  }
  if (NodeCount(nodes, kMaxNodes) > kMaxNodes) {
    r->Fail("nodes", nodes,
            "at most " + std::to_string(kMaxNodes) +
                " nodes in all (the learners' matrices grow with the square of the count)");
  }
  double spacing = 0;
  for (int a = 0; a < c.np && spacing == 0; ++a) {
    if (nodes[a] > 1) spacing = (c.box_upper[a] - c.box_lower[a]) / (nodes[a] - 1);
  }
  if (spacing == 0) spacing = 1;
  const std::vector<double> widths =
      r->NumberOrVector("width", {1.5 * spacing}, c.np,
                        "an array of one width per task parameter (" + std::to_string(c.np) + ")",
                        "positive", Positive);
  const RbfKernel kernel = ParseRbfKernel(r->String("kernel", "gaussian"));
  return RbfNetwork(c.box(), nodes, widths, kernel);
}

void GaussNewtonRefinement(Eigen::MatrixXd g, double rho, double mu,
                           const Eigen::Ref<const Eigen::VectorXd>& u, const TaskResult& first,
                           Refinement* refinement, bool adaptive) {
  const double mu0 = mu;
  const auto cost = [rho](const Eigen::VectorXd& y, const Eigen::VectorXd& v) {
    return y.squaredNorm() + rho * v.squaredNorm();
  };
  Eigen::VectorXd best_u = u, best_y = first.y, step(g.cols());
  double best_cost = cost(best_y, best_u);
  DampedStep damped(static_cast<int>(g.cols()));
  while (refinement->remaining() > 0) {
    if (!damped.Compute(g, best_y, best_u, rho, mu, step)) return;
    const Eigen::VectorXd next_u = best_u + step;
    const TaskResult r = refinement->Apply(next_u);
    if (!r.ok()) return;
    if (step.norm() > 1e-6 * (1 + best_u.norm()))
      g += (r.y - best_y - g * step) * step.transpose() / step.squaredNorm();
    const double c = cost(r.y, next_u);
    if (adaptive) mu = c < best_cost ? std::max(mu0, mu / 3) : 4 * std::max(mu, 1e-12);
    if (c < best_cost) best_u = next_u, best_y = r.y, best_cost = c;
  }
}

void SelfExcitation(std::uint64_t seed, long k, double amplitude, Eigen::Ref<Eigen::VectorXd> xi) {
  Rng rng(DeriveSeed(seed + static_cast<std::uint64_t>(k), "self-excitation"));
  const double bound = amplitude / static_cast<double>(std::max(1L, k));
  for (Eigen::Index i = 0; i < xi.size(); ++i) xi[i] = bound * (2 * rng.Uniform() - 1);
}

}  // namespace taskff
