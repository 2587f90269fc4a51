#include "learners/learner.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "src/io/text.h"

namespace taskff {

const char* ToString(Outcome outcome) { return NameOf(outcome, kOutcomeNames); }

LearnerContext LearnerContext::ForPlant(const Plant& plant) {
  LearnerContext c;
  c.np = plant.np();
  c.nu = plant.nu();
  c.ny = plant.ny();
  c.box_lower = plant.task_box().lower();
  c.box_upper = plant.task_box().upper();
  c.identifiable = plant.identifiable();
  return c;
}

TaskBox LearnerContext::box() const { return TaskBox::Numbered(box_lower, box_upper); }

void LearnerContext::SetModel(const Plant& plant, std::string id) {
  std::unique_ptr<Plant> copy = plant.Clone();
  copy->SetMeasurementNoise(0.0, 0);  // offline: exact evaluations
  model_runs = std::make_shared<RunCounter>();
  identifiable = copy->identifiable();
  model = std::make_shared<CountingPlant>(std::move(copy), model_runs);
  model_id = std::move(id);
}

void LearnerContext::CreditModelRuns(long runs) const {
  if (model_runs) model_runs->Add(runs);
}

void CheckProbePurpose(const std::string& purpose) {
  const bool ok = !purpose.empty() && purpose.size() <= 40 &&
                  std::all_of(purpose.begin(), purpose.end(), [](char ch) {
                    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
                  });
  if (!ok)
    throw std::invalid_argument("probe purpose \"" + purpose.substr(0, 60) +
                                "\": must be 1 to 40 letters, digits or _");
}

std::vector<TaskResult> Probes::RunMany(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                        const Eigen::Ref<const Eigen::MatrixXd>& u,
                                        const std::string& purpose) {
  if (p.cols() != u.cols())
    throw std::invalid_argument("probes: " + std::to_string(p.cols()) + " tasks and " +
                                std::to_string(u.cols()) + " inputs");
  std::vector<TaskResult> results;
  for (Eigen::Index i = 0; i < p.cols(); ++i) results.push_back(Run(p.col(i), u.col(i), purpose));
  return results;
}

namespace {

// "… has N entries, not M" unless the sizes agree.
void CheckSize(Eigen::Index size, int expected, const std::string& who, const char* what) {
  if (size != expected)
    throw std::invalid_argument(who + ": " + what + " has " + std::to_string(size) +
                                " entries, not " + std::to_string(expected));
}

}  // namespace

void Learner::CheckCall(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Index u_size,
                        const char* method) const {
  const std::string who = LearnerWho(name()) + ": " + method;
  CheckSize(p.size(), np(), who, "p");
  if (!p.allFinite()) throw std::invalid_argument(who + ": p is not finite");
  CheckSize(u_size, nu(), who, "U");
}

void Learner::CheckRecord(const TaskRecord& task, const char* method) const {
  CheckCall(task.p, task.u.size(), method);
  if (task.result.ok())
    CheckSize(task.result.y.size(), ny(), LearnerWho(name()) + ": " + method, "Y");
}

void Learner::CheckOutput(const Eigen::Ref<const Eigen::VectorXd>& p,
                          const Eigen::Ref<const Eigen::VectorXd>& u, const char* method) const {
  if (u.allFinite()) return;
  std::string at;
  for (Eigen::Index i = 0; i < p.size(); ++i) at += (i ? ", " : "") + FormatSignificant(p[i], 6);
  throw std::runtime_error(LearnerWho(name()) + ": " + method +
                           " gave a U that is not finite at p = [" + at + "]");
}

void Learner::Propose(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> u) {
  CheckCall(p, u.size(), "Propose");
  DoPropose(p, u);
  CheckOutput(p, u, "Propose");
}

void Learner::Predict(const Eigen::Ref<const Eigen::VectorXd>& p,
                      Eigen::Ref<Eigen::VectorXd> u) const {
  CheckCall(p, u.size(), "Predict");
  DoPredict(p, u);
  CheckOutput(p, u, "Predict");
}

Outcome Learner::Observe(const TaskRecord& task) {
  CheckRecord(task, "Observe");
  if (!task.result.ok()) return Outcome::kDivergedTask;  // nothing to learn from
  return DoObserve(task);
}

void Learner::Explore(const TaskRecord& task, Probes* probes) {
  CheckRecord(task, "Explore");
  DoExplore(task, probes);
}

void Learner::Refine(const TaskRecord& first, Refinement* refinement) const {
  CheckRecord(first, "Refine");
  if (!first.result.ok())
    throw std::invalid_argument(LearnerWho(name()) + ": Refine: run 1 diverged");
  DoRefine(first, refinement);
}

Json Learner::SaveState() const {
  return Json{{"learner", name()}, {"options", options()}, {"state", State()}};
}

void Learner::LoadState(const Json& saved) {
  if (!saved.is_object() || !saved.contains("learner") || !saved.contains("state")) {
    throw std::invalid_argument("learner state: expected {\"learner\", \"options\", \"state\"}");
  }
  if (saved["learner"] != name()) {
    throw std::invalid_argument("learner state is of learner " + saved["learner"].dump() +
                                ", not '" + name() + "'");
  }
  if (saved.value("options", Json()) != options()) {
    throw std::invalid_argument("learner state of '" + name() + "' was saved with options " +
                                saved.value("options", Json()).dump() + ", this learner has " +
                                options().dump());
  }
  SetState(saved["state"]);
}

Eigen::VectorXd Learner::Propose(const Eigen::Ref<const Eigen::VectorXd>& p) {
  Eigen::VectorXd u(nu());
  Propose(p, u);
  return u;
}

Eigen::VectorXd Learner::Predict(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  Eigen::VectorXd u(nu());
  Predict(p, u);
  return u;
}

FixedWeightsLearner::FixedWeightsLearner(LearnerContext context, RbfNetwork net, Json options)
    : Learner(std::move(context), std::move(options)),
      net_(std::move(net)),
      k_(Eigen::MatrixXd::Zero(nu(), net_.size())) {}

void FixedWeightsLearner::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                                    Eigen::Ref<Eigen::VectorXd> u) const {
  u.noalias() = k_ * net_.Regressor(p);
}

Json FixedWeightsLearner::State() const { return Json{{"K", MatrixToJson(k_, "K")}}; }

void FixedWeightsLearner::SetState(const Json& state) {
  k_ = MatrixFromJson(state.at("K"), name() + " state K", nu(), net_.size());
}

std::vector<int> DefaultRbfGrid(const LearnerContext& c) {
  if (c.np == 2) return {6, 6};
  std::vector<int> nodes;
  for (int a = 0; a < c.np; ++a) {
    const double range = c.box_upper[a] - c.box_lower[a];
    nodes.push_back(std::clamp(static_cast<int>(std::lround(range / (M_PI / 4))) + 1, 2, 9));
  }
  while (NodeCount(nodes, kMaxNodes) > kMaxNodes) {  // the widest axis loses a node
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
                           Refinement* refinement) {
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
    if (c < best_cost) best_u = next_u, best_y = r.y, best_cost = c;
  }
}

void SelfExcitation(std::uint64_t seed, long k, double amplitude, Eigen::Ref<Eigen::VectorXd> xi) {
  Rng rng(DeriveSeed(seed + static_cast<std::uint64_t>(k), "self-excitation"));
  const double bound = amplitude / static_cast<double>(std::max(1L, k));
  for (Eigen::Index i = 0; i < xi.size(); ++i) xi[i] = bound * (2 * rng.Uniform() - 1);
}

}  // namespace taskff
