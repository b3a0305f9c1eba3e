#pragma once
// Progress line for long runs: shown on a terminal (stderr is a TTY), silent when piped.
// update() is also a cancellation point: it throws amr::Interrupted after SIGINT/SIGTERM.
#include <chrono>
#include <string>

namespace amr {

class Progress {
 public:
  Progress(std::string label, size_t total);  ///< total 0 = unknown
  ~Progress();
  void update(size_t done);
  void finish();
  static bool enabled();

 private:
  std::string label_;
  size_t total_;
  bool active_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace amr
