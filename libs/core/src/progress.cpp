#include "amr/core/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "amr/core/interrupt.hpp"

namespace amr {

bool Progress::enabled() { return ::isatty(2) == 1; }

Progress::Progress(std::string label, size_t total)
    : label_(std::move(label)), total_(total), active_(enabled()),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() { finish(); }

void Progress::update(size_t done) {
  throwIfInterrupted();  // every progress update is a cancellation point
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100) && done != total_) return;
  last_ = now;
  const double secs = std::chrono::duration<double>(now - start_).count();
  if (total_ > 0)
    std::fprintf(stderr, "\r%s: %zu/%zu (%3.0f%%) %.1f s", label_.c_str(), done, total_,
                 100.0 * double(done) / double(total_), secs);
  else
    std::fprintf(stderr, "\r%s: %zu %.1f s", label_.c_str(), done, secs);
  std::fflush(stderr);
}

void Progress::finish() {
  if (!active_) return;
  std::fprintf(stderr, "\n");
  active_ = false;
}

}  // namespace amr
