#pragma once
// Starting a child process without a shell (posix_spawn), its output into files: the batch runner's runs and
// the plotting layer's renderer.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace amr {

/// Starts argv[0] (a path) with argv, stdout into `out` and stderr into `err` (into `out` too when `err` is
/// empty), both truncated. Returns the child's pid, or -1 when it could not be started.
pid_t spawnWithOutput(const std::vector<std::string>& argv, const std::filesystem::path& out,
                      const std::filesystem::path& err = {});

}  // namespace amr
