#include "src/experiments/run_logs.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "src/experiments/checkpoint.h"
#include "src/experiments/run_files.h"
#include "src/io/files.h"
#include "src/io/text.h"

namespace taskff {

void PrintProgress(const std::string& name, int task_count, const std::vector<double>& on,
                   double seconds, bool tty) {
  const int k = static_cast<int>(on.size()), window = std::min(k, 20);
  const double recent = std::accumulate(on.end() - window, on.end(), 0.0) / window;
  std::fprintf(stderr, "%staskff run %s: task %d/%d  ‖Y‖ %.4g  mean of last %d %.4g  %.1f s%s",
               tty ? "\r" : "", name.c_str(), k, task_count, on.back(), window, recent, seconds,
               tty ? "" : "\n");
}

void RunLogs::Create(const std::string& dir, int np) {
  WriteFileDurably(dir + "/curve.csv", "k" + PColumns(np) + ",norm_y,norm_u,outcome\n");
  WriteFileDurably(dir + "/timing.csv", "k,propose_us,plant_ms,observe_us,explore_us,probes_ms\n");
}

void RunLogs::Check(const std::string& dir, int np, const std::vector<Eigen::VectorXd>& tasks,
                    const std::vector<double>& norm_y) {
  CheckCurveRows(dir, KeepRows(dir + "/curve.csv", static_cast<int>(tasks.size())), np, tasks,
                 norm_y);
}

void RunLogs::CutBack(const std::string& dir, int np, const std::vector<Eigen::VectorXd>& tasks,
                      const std::vector<double>& norm_y) {
  const int k = static_cast<int>(tasks.size());
  const std::string curve = KeepRows(dir + "/curve.csv", k);
  CheckCurveRows(dir, curve, np, tasks, norm_y);
  WriteFileDurably(dir + "/curve.csv", curve);
  WriteFileDurably(dir + "/timing.csv", KeepRows(dir + "/timing.csv", k));
}

void RunLogs::Open(const std::string& dir) {
  curve_ = std::fopen((dir + "/curve.csv").c_str(), "a");
  timing_ = std::fopen((dir + "/timing.csv").c_str(), "a");
  if (curve_ == nullptr || timing_ == nullptr)
    throw std::runtime_error("cannot write '" + dir + "/curve.csv'");
}

void RunLogs::Close() {
  if (curve_ != nullptr) std::fclose(curve_);
  if (timing_ != nullptr) std::fclose(timing_);
  curve_ = timing_ = nullptr;
}

void RunLogs::Append(int k, const Eigen::VectorXd& p, double norm_y, double norm_u,
                     const char* outcome, const TaskTimes& t) {
  std::fprintf(curve_, "%d", k);
  for (Eigen::Index i = 0; i < p.size(); ++i)
    std::fprintf(curve_, ",%s", FormatDouble(p[i]).c_str());
  std::fprintf(curve_, ",%s,%s,%s\n", FormatDouble(norm_y).c_str(), FormatDouble(norm_u).c_str(),
               outcome);
  std::fflush(curve_);  // a killed run leaves a readable curve up to its last task
  std::fprintf(timing_, "%d,%.3f,%.4f,%.3f,%.3f,%.4f\n", k, t.propose * 1e6, t.plant * 1e3,
               t.observe * 1e6, t.explore * 1e6, t.probes * 1e3);
  std::fflush(timing_);
}

}  // namespace taskff
