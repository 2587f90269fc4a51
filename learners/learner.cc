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
  return Json{{"learner", name()}, {"options", options()}, {"state", DoSaveState()}};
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
  DoLoadState(saved["state"]);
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

}  // namespace taskff
