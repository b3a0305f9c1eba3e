#pragma once
// Shared by the fuzz targets: the parsers read files, so each input is written to a file in a per-process
// scratch folder (on tmpfs when there is one) and the parser is run on it. Bad input must surface as
// amr::BadInput (the apps turn it into exit 2 and one line); any other exception, a crash, a leak or a
// sanitizer report is a bug the fuzzer stops on.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "amr/core/error.hpp"

namespace amr::fuzz {

/// The process's folder for the inputs (in memory where /dev/shm exists), removed when the process exits normally.
inline const std::filesystem::path& scratchDir() {
  struct Scratch {
    std::filesystem::path dir;
    Scratch() {
      const std::filesystem::path shm = "/dev/shm";
      const auto base = std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
      dir = base / ("amr_fuzz_" + std::to_string(::getpid()));
      std::filesystem::create_directories(dir);
    }
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  static const Scratch s;
  return s.dir;
}

inline std::filesystem::path writeInput(const std::string& name, const uint8_t* data, size_t size) {
  const auto f = scratchDir() / name;
  std::ofstream(f, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return f;
}

/// Runs `parse`; BadInput is the expected outcome of bad input, anything else aborts (a finding).
inline int expectOnlyBadInput(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const amr::BadInput&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: not a BadInput: %s\n", e.what());
    std::abort();
  }
  return 0;
}

/// Runs the parser named `target` on one input (fuzz_targets.cpp).
int parse(const char* target, const uint8_t* data, size_t size);

}  // namespace amr::fuzz
