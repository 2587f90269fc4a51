// taskff eval: a saved learner state (learner_state.json) evaluated on tasks: ‖Y‖ with zero
// and with the learned feedforward per task, and R (src/experiments/saved_learner.h).
#include <cstdio>
#include <optional>

#include "src/cli/cli.h"
#include "src/experiments/experiment.h"
#include "src/io/text.h"

namespace taskff::cli {

namespace {

class Eval final : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* e =
        app.add_subcommand("eval", "Evaluate a saved learner state (learner_state.json) on tasks.");
    e->add_option("state", state_, "learner_state.json written by taskff run")->required();
    e->add_option("--tasks", tasks_,
                  "Tasks 'p1,p2,p3;p1,p2,p3;...' (default: the scene's held-out set)");
    e->add_option("--heldout", heldout_,
                  "Evaluate on a fresh uniform set of this many tasks instead")
        ->check(CLI::Range(1, kMaxHeldoutCount));
    return e;
  }

  int Run() override {
    SavedLearner saved = LoadSavedLearner(state_, DefaultCacheDir());
    const std::vector<Eigen::VectorXd> tasks = Tasks(saved);
    const TaskEvaluation e = EvaluateLearner(*saved.learner, saved.plant.get(), tasks);
    std::printf("task  p  |Y(U=0)|  |Y(U learned)|\n");
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      std::printf("%zu  [", i + 1);
      for (Eigen::Index j = 0; j < tasks[i].size(); ++j)
        std::printf("%s%.4f", j ? ", " : "", tasks[i][j]);
      std::printf("]  %s  %s\n", FormatDouble(e.norm_y0[i]).c_str(),
                  FormatDouble(e.norm_y[i]).c_str());
    }
    std::printf("R = mean|Y(U=0)| / mean|Y| = %s over %zu tasks\n",
                RField(RankedR(e.reduction)).c_str(), tasks.size());
    return kExitOk;
  }

 private:
  // --tasks, else --heldout fresh tasks, else the scene's held-out set.
  std::vector<Eigen::VectorXd> Tasks(const SavedLearner& saved) const {
    if (tasks_ && heldout_) throw std::invalid_argument("--tasks and --heldout exclude each other");
    if (heldout_)
      return MakeTasks(TaskGenerator::kUniform, saved.plant->task_box(), *heldout_, 4242);
    if (!tasks_) return HeldoutTasks(saved.scene, saved.plant->task_box());
    if (tasks_->empty())
      throw std::invalid_argument("--tasks is empty: give tasks as 'p1,p2,p3;p1,p2,p3'");
    std::vector<Eigen::VectorXd> tasks;
    const std::vector<std::string> items = SplitAt(*tasks_, ';');
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string what = "--tasks: task " + std::to_string(i + 1);
      const std::vector<double> v = ParseNumberList(items[i], ',', what);
      if (static_cast<int>(v.size()) != saved.learner->np()) {
        throw std::invalid_argument(what + " '" + items[i] + "' has " + std::to_string(v.size()) +
                                    " values, the learner expects " +
                                    std::to_string(saved.learner->np()));
      }
      tasks.push_back(ToVector(v));
    }
    return tasks;
  }

  std::string state_;
  std::optional<std::string> tasks_;
  std::optional<int> heldout_;
};

}  // namespace

std::unique_ptr<Command> EvalCommand() { return std::make_unique<Eval>(); }

}  // namespace taskff::cli
