#pragma once
// Ray casting on an occupancy grid (Amanatides & Woo voxel traversal).
#include "amr/maps/occupancy_grid.hpp"

namespace amr::io {

/// Distance from (x, y) along `angle` to the boundary of the first blocking cell (occupied, and
/// unknown when `unknownBlocks`), or `maxRange` if none is met within it (leaving the grid = no hit).
/// A ray starting inside a blocking cell returns 0.
double castRay(const maps::OccupancyGrid& grid, double x, double y, double angle, double maxRange,
               bool unknownBlocks = true);

}  // namespace amr::io
