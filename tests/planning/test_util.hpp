#pragma once
// Shared helpers for the planning tests: programmatic grids and dataset paths.
#include <filesystem>
#include <string>
#include <vector>

#include "amr/maps/occupancy_grid.hpp"
#include "shared_datasets.hpp"

namespace amr::planning::test {

inline std::filesystem::path dataset(const std::string& rel) { return amr::test_data::sharedDatasets() / rel; }

/// Grid from rows of text, FIRST string = TOP row: '.' free, '#' occupied, '?' unknown. Resolution 1.
inline maps::OccupancyGrid gridFromText(const std::vector<std::string>& rows, double res = 1.0) {
  const int H = int(rows.size()), W = int(rows[0].size());
  maps::OccupancyGrid g(W, H, res, {}, maps::OccupancyGrid::kFree);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const char ch = rows[size_t(y)][size_t(x)];
      g.at(x, H - 1 - y) = ch == '#' ? maps::OccupancyGrid::kOccupied : ch == '?' ? maps::OccupancyGrid::kUnknown
                                                                                 : maps::OccupancyGrid::kFree;
    }
  return g;
}

}  // namespace amr::planning::test
