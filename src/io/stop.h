// A request to stop, made by a signal handler (the program's SIGINT and SIGTERM, the Python
// module's StopOnSignals) or by anyone: a run stops between two tasks with its checkpoint
// written (RunInterrupted), or within a long phase of a task at its next step (its last
// checkpoint is where it resumes); a sweep or a comparison starts no further cell and its
// running cells stop the same way. Process-wide, like the signals it serves. Part of the io
// layer, the lowest, so that every layer's long loops can ask.
#pragma once

#include <stdexcept>
#include <string>

namespace taskff {

/// A run stopped by a request (a signal): its checkpoint says where to resume.
struct RunInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Asks every run of this process to stop; `signal` (> 0) is what the caller reports
/// (exit 128 + signal). Async-signal-safe: one lock-free atomic store.
void RequestStop(int signal);
/// The signal of the request to stop, 0 if none.
int StopRequested();
/// Forgets the request (a test that stops runs in-process, or a Python session that goes on).
void ClearStopRequest();
/// Throws RunInterrupted ("stopped during WHAT") if a stop was requested: what a long phase
/// (an identification, a plan, an offline fit) asks at each of its steps, so that a signal is
/// taken within a step, not at the end of the phase.
void ThrowIfStopRequested(const std::string& what);

/// While it lives, SIGINT and SIGTERM request a stop (RequestStop) instead of what they did
/// before, which is restored after: the Python module's long calls, whose C++ loop takes the
/// stop at its next step, however deep.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  struct Saved;
  Saved* saved_;
};

}  // namespace taskff
