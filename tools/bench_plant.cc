// Benchmark: cost of one arm task (ArmPlant::Run) against a bare mj_step loop over the
// same number of steps on the same model, in the same run: the papers' two-link arm, the
// three-link arm (models/arm3.xml) and the papers' arm in a vertical plane
// (models/arm2_vertical.xml, whose servo compensates gravity). Target: the plant adds at
// most 10 % over bare stepping (the horizontal arms). Prints the ratios after the table.
//
// And the cost of ∂Y/∂U on the papers' arm: Plant::Jacobian (forward differences, each
// perturbed run from its weight's first knot) against NU full runs, and a linearization
// along the trajectory priced by MuJoCo's mjd_transitionFD (one call per step, forward
// differences) against mj_step: what a trajectory's linearization would cost in runs.
// And a task's plan as identified_model makes it (src/plants/task_plan.h: 20 LM iterations of
// forward differences at rho 3e-9, from U = 0, on the papers' arm), with the Jacobians
// from the knots and of full runs: seconds of one core (the target: 1 s).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "src/plants/arm_plant.h"
#include "src/plants/task_plan.h"
#include "tools/bench_ratio.h"

namespace {

// The arms: 0 the papers', 1 three links, 2 the papers' in a vertical plane.
const char* const kModels[] = {"flexible_arm", "arm3", "arm2_vertical"};

taskff::ArmPlant Arm(int which) {
  taskff::ArmOptions o;
  o.model_path = std::string(TASKFF_SOURCE_DIR) + "/models/" + kModels[which] + ".xml";
  return taskff::ArmPlant(o);
}

void BM_BareStep(benchmark::State& state) {
  const taskff::ArmPlant plant = Arm(static_cast<int>(state.range(0)));
  for (auto _ : state) state.SetIterationTime(plant.TimeBareStepping());
  state.counters["steps"] = plant.steps();
}
BENCHMARK(BM_BareStep)->UseManualTime()->Unit(benchmark::kMicrosecond)->DenseRange(0, 2);

void BM_PlantRun(benchmark::State& state) {
  taskff::ArmPlant plant = Arm(static_cast<int>(state.range(0)));
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(plant.nu(), 1.0);
  for (auto _ : state) {
    taskff::TaskResult r = plant.Run(p, u);
    benchmark::DoNotOptimize(r.y.data());
  }
  state.counters["tasks_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantRun)->Unit(benchmark::kMicrosecond)->DenseRange(0, 2);

void BM_JacobianFromKnots(benchmark::State& state) {
  taskff::ArmPlant plant = Arm(0);
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(plant.nu(), 1.0);
  const Eigen::VectorXd y = plant.Run(p, u).y;
  Eigen::MatrixXd g;
  for (auto _ : state) {
    plant.Run(p, u);  // as a solver does: the run at U, then its Jacobian
    plant.Jacobian(p, u, y, 1e-3, taskff::Differences::kForward, &g);
    benchmark::DoNotOptimize(g.data());
  }
}
BENCHMARK(BM_JacobianFromKnots)->Unit(benchmark::kMicrosecond);

void BM_JacobianOfFullRuns(benchmark::State& state) {
  taskff::ArmPlant plant = Arm(0);
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(plant.nu(), 1.0);
  for (auto _ : state) {
    plant.Run(p, u);
    for (int j = 0; j < plant.nu(); ++j) {
      Eigen::VectorXd up = u;
      up[j] += 1e-3;
      benchmark::DoNotOptimize(plant.Run(p, up).y.data());
    }
  }
}
BENCHMARK(BM_JacobianOfFullRuns)->Unit(benchmark::kMicrosecond);

// One step's transition matrices A, B against one step, on the arm mid-motion (no servo:
// mjd_transitionFD perturbs ctrl, which the servo would overwrite).
void StepOrTransition(benchmark::State& state, bool transition) {
  const taskff::ArmPlant plant = Arm(0);
  const mjModel* m = &plant.model();
  taskff::MjDataPtr d(mj_makeData(m));
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = 0.5 + 0.1 * i;
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = 1.0;
  const int nx = 2 * m->nv + m->na;
  std::vector<mjtNum> a(static_cast<std::size_t>(nx * nx)), b(static_cast<std::size_t>(nx * m->nu));
  for (auto _ : state) {
    if (transition) {
      mjd_transitionFD(m, d.get(), 1e-6, 0, a.data(), b.data(), nullptr, nullptr);
    } else {
      mj_step(m, d.get());
      for (int i = 0; i < m->nq; ++i) d->qpos[i] = 0.5 + 0.1 * i;
      for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0;
    }
    benchmark::DoNotOptimize(a.data());
  }
}
void BM_OneStep(benchmark::State& state) { StepOrTransition(state, false); }
void BM_TransitionFD(benchmark::State& state) { StepOrTransition(state, true); }
BENCHMARK(BM_OneStep)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_TransitionFD)->Unit(benchmark::kNanosecond);

// The arm behind the plant interface alone: Jacobians of full runs (Plant's default).
class FullRuns final : public taskff::Plant {
 public:
  explicit FullRuns(const taskff::ArmPlant& arm) : arm_(arm) {}
  std::string name() const override { return arm_.name(); }
  int nu() const override { return arm_.nu(); }
  int ny() const override { return arm_.ny(); }
  const taskff::TaskBox& task_box() const override { return arm_.task_box(); }
  std::unique_ptr<taskff::Plant> Clone() const override { return std::make_unique<FullRuns>(arm_); }

 protected:
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& u, taskff::Trajectory* record,
                taskff::TaskResult* result) override {
    *result = arm_.RunWithoutNoise(p, u, record);
  }

 private:
  taskff::ArmPlant arm_;
};

// range(0): 0 the Jacobians from the knots, 1 of full runs.
void BM_PlanOneTask(benchmark::State& state) {
  taskff::ArmPlant arm = Arm(0);
  FullRuns full(arm);
  taskff::Plant* plant = state.range(0) == 0 ? static_cast<taskff::Plant*>(&arm) : &full;
  const Eigen::VectorXd p = arm.TestMotion();
  taskff::TaskPlanOptions o;
  o.rho = 3e-9;
  o.solver.max_iterations = 20;
  o.differences = taskff::Differences::kForward;
  o.final_jacobian = false;
  int runs = 0;
  for (auto _ : state) {
    const taskff::TaskPlan r = taskff::PlanTask(plant, p, Eigen::VectorXd::Zero(arm.nu()), o);
    runs = r.evaluations;
    benchmark::DoNotOptimize(r.u.data());
  }
  state.counters["runs"] = runs;
}
BENCHMARK(BM_PlanOneTask)->Unit(benchmark::kMillisecond)->DenseRange(0, 1)->Iterations(3);

// Calls print(time of a, time of b) when both benchmarks ran (a filter may leave one out).
template <class Print>
void IfBothRan(const taskff::RatioReporter& reporter, const std::string& a, const std::string& b,
               Print print) {
  const double ta = reporter.time(a);
  const double tb = reporter.time(b);
  if (ta > 0 && tb > 0) print(ta, tb);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  taskff::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\n");
  for (int i = 0; i < 3; ++i) {
    const std::string arg = "/" + std::to_string(i);
    IfBothRan(reporter, "BM_BareStep" + arg, "BM_PlantRun" + arg, [&](double bare, double run) {
      std::printf("%-14s plant / bare mj_step loop = %.3f (target <= 1.10); %.0f tasks/s\n",
                  kModels[i], run / bare, 1e6 / run);
    });
  }
  IfBothRan(
      reporter, "BM_JacobianFromKnots", "BM_JacobianOfFullRuns", [](double knots, double full) {
        std::printf("Jacobian from the knots / of full runs (each with its run at U) = %.3f\n",
                    knots / full);
      });
  IfBothRan(reporter, "BM_OneStep", "BM_TransitionFD", [](double step, double transition) {
    std::printf(
        "mjd_transitionFD / mj_step = %.2f: a linearization along the trajectory costs %.1f runs "
        "(A and B at every step), before ∂u/∂U and the servo's feedback\n",
        transition / step, transition / step);
  });
  IfBothRan(reporter, "BM_PlanOneTask/0", "BM_PlanOneTask/1", [](double plan, double plan_full) {
    std::printf(
        "a task's plan: %.2f s of one core (target <= 1), %.2f s with Jacobians of full "
        "runs (ratio %.3f)\n",
        plan * 1e-3, plan_full * 1e-3, plan / plan_full);
  });
  benchmark::Shutdown();
  return 0;
}
