// A Google Benchmark reporter that remembers each benchmark's time per iteration (the
// median where repetitions are aggregated), by name and arguments ("BM_Solve/500"), so
// that a program can print ratios between benchmarks measured in the same run.
#pragma once

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace taskff {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration || run.aggregate_name == "median") {
        const std::string& args = run.run_name.args;
        times_[run.run_name.function_name + (args.empty() ? "" : "/" + args)] =
            run.GetAdjustedRealTime();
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

}  // namespace taskff
