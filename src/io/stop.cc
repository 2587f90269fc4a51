#include "src/io/stop.h"

#include <signal.h>

#include <atomic>

namespace taskff {

namespace {

std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler stores it");

}  // namespace

void RequestStop(int signal) { stop_signal.store(signal > 0 ? signal : 1); }
int StopRequested() { return stop_signal.load(); }
void ClearStopRequest() { stop_signal.store(0); }

void ThrowIfStopRequested(const std::string& what) {
  if (StopRequested() != 0) throw RunInterrupted("stopped during " + what);
}

namespace {

void OnSignal(int signal) { RequestStop(signal); }  // async-signal-safe: an atomic store

}  // namespace

struct StopOnSignals::Saved {
  struct sigaction interrupt, terminate;
};

StopOnSignals::StopOnSignals() : saved_(new Saved) {
  struct sigaction action = {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &saved_->interrupt);
  sigaction(SIGTERM, &action, &saved_->terminate);
}

StopOnSignals::~StopOnSignals() {
  sigaction(SIGINT, &saved_->interrupt, nullptr);
  sigaction(SIGTERM, &saved_->terminate, nullptr);
  delete saved_;
}

}  // namespace taskff
