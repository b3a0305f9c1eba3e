#pragma once
// SIGINT / SIGTERM during a long run: the handler only records the signal; the run stops at its next
// cancellation point (amr::throwIfInterrupted, also called by every Progress::update), the error path
// writes run.json with "complete": false, and the app exits 128 + signal (130 for SIGINT, 143 for SIGTERM).
#include <stdexcept>
#include <string>

namespace amr {

/// Thrown at a cancellation point after SIGINT or SIGTERM.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }
  int exitCode() const { return 128 + signal_; }

 private:
  int signal_;
};

/// Installs the SIGINT/SIGTERM handlers (app::guardedMain does it for every app).
void installInterruptHandlers();
/// The signal received since the handlers were installed, or 0.
int pendingInterrupt();
/// Throws Interrupted when a signal was received; cheap enough for every loop iteration.
void throwIfInterrupted();

}  // namespace amr
