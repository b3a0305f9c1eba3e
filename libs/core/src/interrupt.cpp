#include "amr/core/interrupt.hpp"

#include <csignal>
#include <cstring>

namespace amr {

namespace {
volatile std::sig_atomic_t g_signal = 0;

extern "C" void onInterrupt(int sig) {
  if (g_signal != 0) {  // a second signal while the first is being handled: leave at once
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
  g_signal = sig;
}
}  // namespace

Interrupted::Interrupted(int signal)
    : std::runtime_error(std::string("interrupted by ") + (signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal")),
      signal_(signal) {}

void installInterruptHandlers() {
  g_signal = 0;  // a new run
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int pendingInterrupt() { return g_signal; }

void throwIfInterrupted() {
  if (g_signal != 0) throw Interrupted(g_signal);
}

}  // namespace amr
