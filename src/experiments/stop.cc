#include "src/experiments/stop.h"

#include <atomic>

namespace taskff {

namespace {

std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler stores it");

}  // namespace

void RequestStop(int signal) { stop_signal.store(signal > 0 ? signal : 1); }
int StopRequested() { return stop_signal.load(); }
void ClearStopRequest() { stop_signal.store(0); }

}  // namespace taskff
