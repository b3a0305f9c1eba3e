// Grid ray casting after J. Amanatides and A. Woo, "A Fast Voxel Traversal Algorithm for Ray
// Tracing", Eurographics 1987: step cell by cell, always crossing the nearer of the next vertical
// (tMaxX) or horizontal (tMaxY) cell boundary, so every cell the ray touches is visited once.
#include "amr/io/ray_casting.hpp"

#include <cmath>
#include <limits>

namespace amr::io {

double castRay(const maps::OccupancyGrid& grid, double x, double y, double angle, double maxRange,
               bool unknownBlocks) {
  const double res = grid.resolution();
  double gx, gy;  // continuous grid coordinates (cells)
  grid.worldToGrid(x, y, gx, gy);
  const double a = angle - grid.origin().yaw;
  const double dx = std::cos(a), dy = std::sin(a);
  int col = int(std::floor(gx)), row = int(std::floor(gy));
  auto blocks = [&](int c, int r) {
    const int8_t v = grid.at(c, r);
    return maps::OccupancyGrid::isOccupiedValue(v) || (unknownBlocks && v < 0);
  };
  const double inf = std::numeric_limits<double>::infinity();
  const int stepX = dx > 0 ? 1 : -1, stepY = dy > 0 ? 1 : -1;
  const double tDeltaX = dx != 0 ? std::abs(1.0 / dx) : inf;  // in cells of path length
  const double tDeltaY = dy != 0 ? std::abs(1.0 / dy) : inf;
  double tMaxX = dx > 0 ? (col + 1 - gx) * tDeltaX : dx < 0 ? (gx - col) * tDeltaX : inf;
  double tMaxY = dy > 0 ? (row + 1 - gy) * tDeltaY : dy < 0 ? (gy - row) * tDeltaY : inf;
  const double tEnd = maxRange / res;
  double t = 0;
  while (t <= tEnd) {
    if (!grid.inside(col, row)) {
      // Outside: keep going only while the ray may still enter the grid.
      const bool leaving = (col < 0 && stepX < 0) || (col >= grid.width() && stepX > 0) ||
                           (row < 0 && stepY < 0) || (row >= grid.height() && stepY > 0);
      if (leaving) return maxRange;
    } else if (blocks(col, row)) {
      return std::min(maxRange, t * res);
    }
    if (tMaxX < tMaxY) {
      t = tMaxX;
      tMaxX += tDeltaX;
      col += stepX;
    } else {
      t = tMaxY;
      tMaxY += tDeltaY;
      row += stepY;
    }
  }
  return maxRange;
}

}  // namespace amr::io
