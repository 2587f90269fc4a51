// The held-out evaluation (SPEC §6): frozen learners measured on a fixed set of tasks,
// each job (snapshot, task) on a background worker while learning goes on.
#pragma once

#include <Eigen/Core>
#include <condition_variable>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <queue>
#include <thread>
#include <utility>
#include <vector>

#include "learners/learner.h"
#include "src/experiments/checkpoint.h"
#include "src/plants/plant.h"

namespace taskff {

// Evaluates frozen learners on the held-out set: jobs are (slot, task), done by
// background workers, each with its own copy of the slot's plant (the plant as it was
// when the snapshot was taken: scene events change it); Wait() lets the caller help. A
// slot submitted with refine = J > 1 refines every task after its run 1 with the learner's
// own correction, J − 1 runs more at most (new-task refinement, refinement.h).
// A job that throws (a learner written in Python may) does not end its worker: the
// first exception is kept, the remaining jobs are dropped, and Wait() rethrows it.
class HeldoutPool {
 public:
  HeldoutPool(std::vector<Eigen::VectorXd> tasks, int background) : tasks_(std::move(tasks)) {
    for (int i = 0; i < background; ++i) workers_.emplace_back([this] { Work(false); });
  }

  // The held-out measure is noise-free: a noise-free copy of `plant`, for Submit.
  static std::shared_ptr<const Plant> Prototype(const Plant& plant) {
    std::shared_ptr<Plant> p = plant.Clone();
    p->SetMeasurementNoise(0.0, 0);
    return p;
  }
  ~HeldoutPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  // A slot whose results are already known (restored from a checkpoint).
  int AddCompleted(HeldoutNorms results) {
    std::lock_guard<std::mutex> lock(mutex_);
    slots_.push_back(Slot{nullptr, nullptr, 1, std::move(results)});
    return static_cast<int>(slots_.size()) - 1;
  }

  // The held-out tasks with the learner's Predict on `plant` (a Prototype); a null learner
  // means U = 0. refine: runs per task with the learner's refinement (1: none).
  int Submit(std::shared_ptr<const Learner> learner, std::shared_ptr<const Plant> plant,
             int refine = 1) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int slot = static_cast<int>(slots_.size());
    HeldoutNorms results{std::vector<double>(tasks_.size(), 0.0), 0, {}, 0};
    if (learner && refine > 1)
      results.refined.assign(refine - 1, std::vector<double>(tasks_.size(), 0.0));
    slots_.push_back(Slot{std::move(learner), std::move(plant), refine, std::move(results)});
    for (std::size_t i = 0; i < tasks_.size(); ++i) queue_.push({slot, static_cast<int>(i)});
    cv_.notify_all();
    return slot;
  }

  // Works on the queue until it and every job in flight are done.
  void Wait() {
    Work(true);
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [this] { return queue_.empty() && in_flight_ == 0; });
    if (error_) std::rethrow_exception(error_);
  }

  const std::vector<double>& norms(int slot) const { return slots_[slot].results.norms; }
  int diverged(int slot) const { return slots_[slot].results.diverged; }
  const HeldoutNorms& results(int slot) const { return slots_[slot].results; }
  // The plant runs of a slot: one per task, and those its refinement spent.
  long runs(int slot) const {
    return static_cast<long>(tasks_.size()) + slots_[slot].results.refine_runs;
  }
  const std::vector<Eigen::VectorXd>& tasks() const { return tasks_; }

 private:
  struct Slot {
    std::shared_ptr<const Learner> learner;
    std::shared_ptr<const Plant> plant;
    int refine;
    HeldoutNorms results;
  };

  void Work(bool until_empty);
  // Runs job (slot, task) on the worker's own copies of the plants.
  void RunJob(std::pair<int, int> job, std::map<const Plant*, std::unique_ptr<Plant>>* mine,
              Eigen::VectorXd* u);

  std::vector<Eigen::VectorXd> tasks_;
  std::vector<Slot> slots_;
  std::queue<std::pair<int, int>> queue_;
  int in_flight_ = 0;
  std::exception_ptr error_;  // the first job's exception
  bool stop_ = false;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable done_cv_;
  std::vector<std::thread> workers_;
};

}  // namespace taskff
