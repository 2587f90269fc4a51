// Benchmark: cost of one arm task (ArmPlant::Run) against a bare mj_step loop over the
// same number of steps on the same model, in the same run. Target: the plant adds at
// most 10 % over bare stepping. Prints the ratio after the table.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "src/plants/arm_plant.h"
#include "tools/bench_ratio.h"

namespace {

void BM_BareStep(benchmark::State& state) {
  taskff::ArmPlant plant;
  for (auto _ : state) state.SetIterationTime(plant.TimeBareStepping());
  state.counters["steps"] = plant.steps();
}
BENCHMARK(BM_BareStep)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_PlantRun(benchmark::State& state) {
  taskff::ArmPlant plant;
  const Eigen::VectorXd p = plant.TestMotion();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(plant.nu(), 1.0);
  for (auto _ : state) {
    taskff::TaskResult r = plant.Run(p, u);
    benchmark::DoNotOptimize(r.y.data());
  }
  state.counters["tasks_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantRun)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  taskff::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double bare = reporter.time("BM_BareStep");
  const double run = reporter.time("BM_PlantRun");
  if (bare > 0 && run > 0) {
    std::printf("\nplant / bare mj_step loop = %.3f (target <= 1.10); %.0f tasks/s\n", run / bare,
                1e6 / run);
  }
  benchmark::Shutdown();
  return 0;
}
