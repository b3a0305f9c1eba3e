#pragma once
// Small helpers shared by the test suites (included through amr_add_test).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace amr::test {

/// A fresh, empty folder under the system temp directory, named after the test and the process
/// (ctest -j runs the tests of one binary as concurrent processes).
inline std::filesystem::path tempDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("amr_test_" + name + "_" + std::to_string(::getpid()));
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

/// The shared datasets folder (../shared/datasets), where tests look for public data.
inline std::filesystem::path sharedDatasets() { return AMR_SHARED_DATASETS; }

}  // namespace amr::test
