// The learning loop's side of probing (SPEC §9): the Probes a learner is handed in Explore.
//
// Every probe runs on the run's plant (the true plant, with its measurement noise), is
// counted, and is written as a row of probes.csv (k, i, purpose, p…, ‖Y‖, ‖U‖), flushed,
// so that a killed run's file holds every probe up to the kill and a resume keeps the rows
// of its checkpoint. RunMany simulates a batch on noise-free clones of the plant on
// several threads, then adds each result's noise from the plant's own stream in order:
// the same numbers as one Run after another, for any number of threads.
#pragma once

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "learners/learner.h"

namespace taskff {

class LearningProbes final : public Probes {
 public:
  /// `threads`: how many simulate a RunMany batch (≥ 1).
  explicit LearningProbes(int threads);
  ~LearningProbes() override { CloseLog(); }
  LearningProbes(const LearningProbes&) = delete;
  LearningProbes& operator=(const LearningProbes&) = delete;

  /// Records into `path` (probes.csv) from the first probe on: the file is made, with its
  /// header for np task parameters, when it is not there (a run without probes has none).
  void SetLog(const std::string& path, int np);
  void CloseLog();

  /// The probes of task k's Explore, on `plant`: valid from Begin to End only.
  void Begin(Plant* plant, int task);
  void End() { plant_ = nullptr; }

  long runs() const { return runs_; }                // every probe of the run so far
  void set_runs(long runs) { runs_ = runs; }         // after a resume
  double plant_seconds() const { return plant_s_; }  // their simulation time, since Begin

  TaskResult Run(const Eigen::Ref<const Eigen::VectorXd>& p,
                 const Eigen::Ref<const Eigen::VectorXd>& u, const std::string& purpose) override;
  std::vector<TaskResult> RunMany(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                  const Eigen::Ref<const Eigen::MatrixXd>& u,
                                  const std::string& purpose) override;
  long remaining() const override { return kUnlimited; }

 private:
  void CheckOpen(const std::string& purpose) const;
  void Record(const Eigen::Ref<const Eigen::VectorXd>& p,
              const Eigen::Ref<const Eigen::VectorXd>& u, const std::string& purpose,
              const TaskResult& r);
  // Noise-free clones of `plant_` for the batch threads (re-made when the plant changes).
  std::vector<std::unique_ptr<Plant>>& Workers();

  const int threads_;
  Plant* plant_ = nullptr;
  const Plant* workers_of_ = nullptr;
  std::vector<std::unique_ptr<Plant>> workers_;
  std::string log_path_;
  int np_ = 0;
  std::FILE* log_ = nullptr;
  int task_ = 0;
  int index_ = 0;  // probes of this task
  long runs_ = 0;
  double plant_s_ = 0;
};

}  // namespace taskff
