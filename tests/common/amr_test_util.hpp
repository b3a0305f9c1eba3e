#pragma once
// Small helpers shared by the test suites (included through amr_add_test).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "shared_datasets.hpp"

namespace amr::test {

/// The folders made by scratchDir / tempDir in this process, removed when it exits normally unless a test failed
/// (then they stay for a look).
struct ScratchDirs {
  std::set<std::filesystem::path> dirs;
  pid_t owner = ::getpid();  // a forked child that exits normally leaves them alone
  ~ScratchDirs() {
    const auto* unit = ::testing::UnitTest::GetInstance();
    if (::getpid() != owner || (unit && unit->Failed())) return;
    std::error_code ec;
    for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
  }
};
inline ScratchDirs& scratchDirs() {
  static ScratchDirs s;
  return s;
}

/// A folder under the system temp directory named after `name` and the process (ctest -j runs the tests of one
/// binary as concurrent processes), created if missing and kept for the rest of the process.
inline std::filesystem::path scratchDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("amr_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  scratchDirs().dirs.insert(d);
  return d;
}

/// The same folder, emptied: a fresh one for each call.
inline std::filesystem::path tempDir(const std::string& name) {
  const auto d = scratchDir(name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct AppResult {
  int code = -1;       ///< exit status (-1 if killed by a signal)
  std::string output;  ///< stdout and stderr together
};

/// Runs build/bin/APP ARGS through the shell, capturing output and exit status.
inline AppResult runApp(const std::string& app, const std::string& args) {
  const std::string cmd = std::string(AMR_BIN_DIR) + "/" + app + " " + args + " 2>&1";
  AppResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// The shared datasets folder, where tests look for public data (shared_datasets.hpp).
using test_data::sharedDatasets;

}  // namespace amr::test
