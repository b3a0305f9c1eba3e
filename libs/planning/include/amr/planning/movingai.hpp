#pragma once
// Moving AI grid benchmark scenarios (N. Sturtevant, "Benchmarks for Grid-Based Pathfinding",
// IEEE TCIAIG 4(2), 2012). `.scen`: "version 1" then lines
//   bucket  map  map_width  map_height  start_x  start_y  goal_x  goal_y  optimal_length
// with x = column, y = row counted from the FIRST (top) map row.
#include <filesystem>
#include <string>
#include <vector>

#include "amr/maps/occupancy_grid.hpp"
#include "amr/planning/planner.hpp"

namespace amr::planning {

struct ScenProblem {
  int id = 0;  ///< 0-based line index among problems
  int bucket = 0;
  std::string map;
  int mapWidth = 0, mapHeight = 0;
  int sx = 0, sy = 0, gx = 0, gy = 0;
  double optimal = 0;
};

/// Reads a .scen file; throws BadInput naming the file and line.
std::vector<ScenProblem> readScen(const std::filesystem::path& file);

/// THE mapping of Moving AI coordinates to our grid: cell (x, y_top) of a map of height H loaded by
/// amr::maps::loadMap (which flips rows) is grid cell (x, H-1-y_top); its centre is returned in grid
/// coordinates (x+0.5, H-1-y_top+0.5) — with the default resolution 1 and origin 0 these are metres too.
Point movingAiCellCentre(int x, int yTop, int mapHeight);

}  // namespace amr::planning
