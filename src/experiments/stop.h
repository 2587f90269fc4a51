// A request to stop, made by a signal handler (the program's SIGINT and SIGTERM) or by
// anyone: a run stops between two tasks with its checkpoint written (RunInterrupted), a
// sweep or a comparison starts no further cell and its running cells stop the same way.
// Process-wide, like the signals it serves.
#pragma once

namespace taskff {

/// Asks every run of this process to stop; `signal` (> 0) is what the caller reports
/// (exit 128 + signal). Async-signal-safe: one lock-free atomic store.
void RequestStop(int signal);
/// The signal of the request to stop, 0 if none.
int StopRequested();
/// Forgets the request (a test that stops runs in-process, or a Python session that goes on).
void ClearStopRequest();

}  // namespace taskff
