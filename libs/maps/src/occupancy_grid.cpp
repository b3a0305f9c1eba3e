#include "amr/maps/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "amr/core/error.hpp"

namespace amr::maps {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution, Pose2 origin, int8_t fill)
    : width_(width), height_(height), resolution_(resolution), origin_(origin) {
  if (width <= 0 || height <= 0)
    throw BadInput("grid size " + std::to_string(width) + "x" + std::to_string(height) + " is not positive");
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw BadInput("grid resolution " + std::to_string(resolution) + " is not positive");
  const size_t n = size_t(width) * size_t(height);
  if (n > kMaxCells)
    throw BadInput("grid of " + std::to_string(width) + "x" + std::to_string(height) +
                   " cells is larger than the supported " + std::to_string(kMaxCells) + " cells");
  cells_.assign(n, fill);
}

void OccupancyGrid::cellCenter(int col, int row, double& x, double& y) const {
  origin_.transformPoint((col + 0.5) * resolution_, (row + 0.5) * resolution_, x, y);
}

void OccupancyGrid::worldToGrid(double x, double y, double& gx, double& gy) const {
  const double dx = x - origin_.x, dy = y - origin_.y;
  if (origin_.yaw == 0.0) {
    gx = dx / resolution_;
    gy = dy / resolution_;
    return;
  }
  const double c = std::cos(origin_.yaw), s = std::sin(origin_.yaw);
  gx = (c * dx + s * dy) / resolution_;
  gy = (-s * dx + c * dy) / resolution_;
}

void OccupancyGrid::worldToCell(double x, double y, int& col, int& row) const {
  double gx, gy;
  worldToGrid(x, y, gx, gy);
  col = static_cast<int>(std::floor(gx));
  row = static_cast<int>(std::floor(gy));
}

void OccupancyGrid::bounds(double& xmin, double& ymin, double& xmax, double& ymax) const {
  xmin = ymin = INFINITY;
  xmax = ymax = -INFINITY;
  for (int k = 0; k < 4; ++k) {
    double x, y;
    origin_.transformPoint((k & 1) * width_ * resolution_, (k >> 1) * height_ * resolution_, x, y);
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  }
}

CellCounts OccupancyGrid::counts() const {
  CellCounts c;
  for (int8_t v : cells_) {
    if (v < 0)
      ++c.unknown;
    else if (isOccupiedValue(v))
      ++c.occupied;
    else
      ++c.free;
  }
  return c;
}

}  // namespace amr::maps
