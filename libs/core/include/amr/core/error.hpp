#pragma once
// Error types shared by every library and app. Apps map them to exit codes:
//   BadInput -> 2, NoSolution -> 3, anything else -> 1.
#include <stdexcept>
#include <string>

namespace amr {

/// Input the user gave us is wrong: a missing/garbled file, a bad field, an impossible value.
/// The message names the file (and line or field) and the problem, on one line.
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A planner (or solver) ran correctly but found no solution.
class NoSolution : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "FILE: what" / "FILE:LINE: what" helpers for BadInput messages.
[[noreturn]] void throwBadInput(const std::string& file, const std::string& what);
[[noreturn]] void throwBadInput(const std::string& file, long line, const std::string& what);

enum ExitCode : int { kExitOk = 0, kExitInternal = 1, kExitBadInput = 2, kExitNoSolution = 3 };

}  // namespace amr
