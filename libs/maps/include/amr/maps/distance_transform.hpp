#pragma once
// Exact Euclidean distance transform of a binary grid, after P. Felzenszwalb and D. Huttenlocher,
// "Distance Transforms of Sampled Functions", Theory of Computing 8(19), 2012: two passes of the
// 1-D lower envelope of parabolas, O(cells).
#include <cstdint>
#include <vector>

#include "amr/maps/occupancy_grid.hpp"

namespace amr::maps {

struct DistanceField {
  int width = 0, height = 0;
  std::vector<float> dist;     ///< distance in cells from each cell centre to the nearest seed cell centre
  std::vector<int32_t> nearest;  ///< index (row * width + col) of that seed, -1 if there is none
  float at(int col, int row) const { return dist[size_t(row) * size_t(width) + size_t(col)]; }
};

/// `seed[i] != 0` marks the cells distances are measured to. With no seed at all, every distance
/// is +inf. `withNearest` also fills the feature transform (nearest seed per cell).
DistanceField euclideanDistanceTransform(const std::vector<uint8_t>& seed, int width, int height,
                                         bool withNearest = false);

/// Seeds = occupied cells (and unknown ones if `unknownIsObstacle`).
std::vector<uint8_t> obstacleMask(const OccupancyGrid& grid, bool unknownIsObstacle);

/// Configuration space of a disc robot of `radius` metres: a cell is occupied when its centre is
/// within `radius` of the centre of an obstacle cell (occupied, and unknown if `unknownIsObstacle`).
/// Other cells keep their value.
OccupancyGrid inflate(const OccupancyGrid& grid, double radius, bool unknownIsObstacle = true);

}  // namespace amr::maps
