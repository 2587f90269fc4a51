#include "src/experiments/heldout_pool.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "src/experiments/refinement.h"

namespace taskff {

void HeldoutPool::Work(bool until_empty) {
  std::map<const Plant*, std::unique_ptr<Plant>> mine;  // a copy per prototype
  Eigen::VectorXd u;
  std::chrono::steady_clock::time_point progress =
      std::chrono::steady_clock::now();  // a line every 10 s while a caller waits
  while (true) {
    std::pair<int, int> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (until_empty) {
        if (queue_.empty()) return;
        if (std::chrono::steady_clock::now() - progress > std::chrono::seconds(10)) {
          std::fprintf(stderr, "taskff: held-out evaluation: %zu task runs to go\n", queue_.size());
          progress = std::chrono::steady_clock::now();
        }
      } else {
        cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopping
      }
      job = queue_.front();
      queue_.pop();
      ++in_flight_;
    }
    try {
      RunJob(job, &mine, &u);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
      while (!queue_.empty()) queue_.pop();  // the run stops: nothing else to measure
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --in_flight_;
    }
    done_cv_.notify_all();
  }
}

void HeldoutPool::RunJob(std::pair<int, int> job,
                         std::map<const Plant*, std::unique_ptr<Plant>>* mine, Eigen::VectorXd* u) {
  std::shared_ptr<const Learner> learner;
  std::shared_ptr<const Plant> prototype;
  int refine = 1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    learner = slots_[job.first].learner;
    prototype = slots_[job.first].plant;
    refine = slots_[job.first].refine;
  }
  std::unique_ptr<Plant>& plant = (*mine)[prototype.get()];
  if (!plant) plant = prototype->Clone();
  u->resize(plant->nu());
  const Eigen::VectorXd& p = tasks_[job.second];
  if (learner)
    learner->Predict(p, *u);
  else
    u->setZero();
  const TaskResult r = plant->Run(p, *u);
  const double first = r.ok() ? r.y.norm() : INFINITY;
  std::vector<double> refined;  // ‖Y‖ after 1 … refine runs
  int spent = 0;
  if (learner && refine > 1) {
    TaskRefinement refinement(plant.get(), p, refine - 1, first);
    if (r.ok()) learner->Refine(TaskRecord{p, *u, r}, &refinement);
    refinement.Close();
    refined = refinement.NormsByRuns();
    spent = refinement.runs();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  HeldoutNorms& results = slots_[job.first].results;
  results.norms[job.second] = first;
  if (!r.ok()) ++results.diverged;
  for (std::size_t j = 1; j < refined.size(); ++j) results.refined[j - 1][job.second] = refined[j];
  results.refine_runs += spent;
}

}  // namespace taskff
