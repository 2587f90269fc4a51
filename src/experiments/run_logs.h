// The two logs a run appends to after every task (docs/cli.md: a run's folder): curve.csv
// (the task, ‖Y‖, ‖U‖ and the learner's outcome) and timing.csv (where the task's time
// went), flushed per task so that a killed run leaves them readable to its last task, and
// cut back to its checkpoint's tasks when it resumes.
#pragma once

#include <Eigen/Core>
#include <cstdio>
#include <string>
#include <vector>

namespace taskff {

/// One task's wall-clock time (s), by where it went.
struct TaskTimes {
  double propose = 0;  // the learner's Propose
  double plant = 0;    // the task's run
  double observe = 0;  // the learner's Observe
  double explore = 0;  // the learner's Explore, less its probes' runs
  double probes = 0;   // the probes' runs
  double physics() const { return plant + probes; }
  double learner() const { return propose + observe + explore; }
};

/// The progress line of a run after its tasks so far (stderr): the task, its ‖Y‖, the mean of
/// the last 20 and the time; rewritten in place on a terminal.
void PrintProgress(const std::string& name, int task_count, const std::vector<double>& norm_y,
                   double seconds, bool tty);

class RunLogs {
 public:
  RunLogs() = default;
  ~RunLogs() { Close(); }
  RunLogs(const RunLogs&) = delete;
  RunLogs& operator=(const RunLogs&) = delete;

  /// The logs of a new run in dir: their headers (np task parameters).
  static void Create(const std::string& dir, int np);
  /// Refuses (std::invalid_argument) logs whose rows before the checkpoint are not the
  /// checkpoint's tasks (CheckCurveRows: a curve.csv of another run), writing nothing.
  static void Check(const std::string& dir, int np, const std::vector<Eigen::VectorXd>& tasks,
                    const std::vector<double>& norm_y);
  /// The logs of a resumed run cut back to its checkpoint's tasks, checked as Check does.
  static void CutBack(const std::string& dir, int np, const std::vector<Eigen::VectorXd>& tasks,
                      const std::vector<double>& norm_y);

  /// Opens both to append. Throws std::runtime_error if they cannot be written.
  void Open(const std::string& dir);
  void Close();
  /// Task k's rows.
  void Append(int k, const Eigen::VectorXd& p, double norm_y, double norm_u, const char* outcome,
              const TaskTimes& times);

 private:
  std::FILE* curve_ = nullptr;
  std::FILE* timing_ = nullptr;
};

}  // namespace taskff
