#pragma once
// Where tests look for the public datasets (kept apart from amr_test_util.hpp so that a module's own test
// namespace can use it without amr::test becoming ambiguous there).
#include <cstdlib>
#include <filesystem>

namespace amr::test_data {

/// $AMR_SHARED_DATASETS when set, else the folder configured at build time (../shared/datasets).
inline std::filesystem::path sharedDatasets() {
  const char* env = std::getenv("AMR_SHARED_DATASETS");
  return env && *env ? std::filesystem::path(env) : std::filesystem::path(AMR_SHARED_DATASETS);
}

}  // namespace amr::test_data
