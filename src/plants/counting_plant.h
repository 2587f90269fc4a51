// A plant that counts its runs (SPEC §9: every plant run is counted by purpose).
//
// The offline model a learner is given (LearnerContext::model) is one of these: every run
// a learner makes of it, on any of its clones and threads, adds one to a shared counter,
// and a cached offline result adds the runs that made it (Credit), so that a fit read back
// from the cache reports what it cost, not zero.
#pragma once

#include <atomic>
#include <memory>

#include "src/plants/wrapped_plant.h"

namespace taskff {

/// Runs counted across threads, and the time they took (summed over threads; runs credited
/// from a cache took none); shared by a counting plant and its clones.
class RunCounter {
 public:
  void Add(long runs) { runs_.fetch_add(runs, std::memory_order_relaxed); }
  long value() const { return runs_.load(std::memory_order_relaxed); }
  void AddNanoseconds(long long ns) { ns_.fetch_add(ns, std::memory_order_relaxed); }
  double seconds() const { return 1e-9 * static_cast<double>(ns_.load(std::memory_order_relaxed)); }

 private:
  std::atomic<long> runs_{0};
  std::atomic<long long> ns_{0};
};

/// Forwards every run to `inner` (noise-free: the wrapper adds its own noise, off by
/// default) and counts it in `counter`; clones share the counter.
class CountingPlant final : public WrappedPlant {
 public:
  CountingPlant(std::unique_ptr<Plant> inner, std::shared_ptr<RunCounter> counter);

  std::unique_ptr<Plant> Clone() const override;
  /// The inner plant's variant, counting its runs in this plant's counter.
  std::unique_ptr<Plant> WithParameters(const Json& values) const override;
  const std::shared_ptr<RunCounter>& counter() const { return counter_; }

 protected:
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& u, Trajectory* record,
                TaskResult* result) override;
  /// The inner plant's Jacobian, counting the runs it reports (rounded up) and its time.
  double DoJacobian(const Eigen::Ref<const Eigen::VectorXd>& p,
                    const Eigen::Ref<const Eigen::VectorXd>& u,
                    const Eigen::Ref<const Eigen::VectorXd>& y, double step,
                    Differences differences, Eigen::MatrixXd* jacobian) override;

 private:
  std::shared_ptr<RunCounter> counter_;
};

}  // namespace taskff
