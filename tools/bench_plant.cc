// Benchmark: cost of one arm task (ArmPlant::Run) against a bare mj_step loop over the
// same number of steps on the same model, in the same run: the papers' two-link arm, the
// three-link arm (models/arm3.xml) and the papers' arm in a vertical plane
// (models/arm2_vertical.xml, whose servo compensates gravity). Target: the plant adds at
// most 10 % over bare stepping (the horizontal arms). Prints the ratios after the table.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "src/plants/arm_plant.h"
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

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  taskff::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\n");
  for (int i = 0; i < 3; ++i) {
    const std::string arg = "/" + std::to_string(i);
    const double bare = reporter.time("BM_BareStep" + arg);
    const double run = reporter.time("BM_PlantRun" + arg);
    if (bare > 0 && run > 0) {
      std::printf("%-14s plant / bare mj_step loop = %.3f (target <= 1.10); %.0f tasks/s\n",
                  kModels[i], run / bare, 1e6 / run);
    }
  }
  benchmark::Shutdown();
  return 0;
}
