// Benchmark: cost of one arm task (ArmPlant::Run) against a bare mj_step loop over the
// same number of steps on the same model, in the same run. Target: the plant adds at
// most 10 % over bare stepping. Prints the ratio after the table.
#include <cstdio>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "src/arm_plant.h"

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

// Remembers each benchmark's time per iteration, to print ratios at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration || run.aggregate_name == "median") {
        times_[run.run_name.function_name] = run.GetAdjustedRealTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  double time(const std::string& name) const {
    auto it = times_.find(name);
    return it == times_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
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
