#pragma once
// A 2-D occupancy grid with ROS/nav2 cell semantics: -1 unknown, 0 free ... 100 occupied.
// Cell (col, row) with row 0 at the bottom (lowest y), like ROS OccupancyGrid and MRPT grids;
// images (row 0 at the top) are flipped on I/O. `origin` is the pose of the lower-left corner
// of cell (0, 0) in the world, as in a map_server YAML.
#include <cstdint>
#include <vector>

#include "amr/core/pose2.hpp"

namespace amr::maps {

struct CellCounts {
  size_t free = 0, occupied = 0, unknown = 0;
};

class OccupancyGrid {
 public:
  static constexpr int8_t kUnknown = -1;
  static constexpr int8_t kFree = 0;
  static constexpr int8_t kOccupied = 100;
  /// Values >= this are occupied (used for "scale"/"raw" maps with intermediate values).
  static constexpr int8_t kOccupiedFrom = 50;
  /// Largest grid we agree to allocate (cells); larger requests throw BadInput.
  static constexpr size_t kMaxCells = size_t(1) << 31;

  OccupancyGrid() = default;
  /// Throws BadInput for a non-positive size or resolution, or more than kMaxCells cells.
  OccupancyGrid(int width, int height, double resolution, Pose2 origin = {}, int8_t fill = kUnknown);

  int width() const { return width_; }
  int height() const { return height_; }
  size_t size() const { return cells_.size(); }
  bool empty() const { return cells_.empty(); }
  double resolution() const { return resolution_; }
  const Pose2& origin() const { return origin_; }
  void setOrigin(const Pose2& o) { origin_ = o; }

  bool inside(int col, int row) const { return col >= 0 && row >= 0 && col < width_ && row < height_; }
  size_t index(int col, int row) const { return size_t(row) * size_t(width_) + size_t(col); }
  int8_t at(int col, int row) const { return cells_[index(col, row)]; }
  int8_t& at(int col, int row) { return cells_[index(col, row)]; }
  const std::vector<int8_t>& cells() const { return cells_; }
  std::vector<int8_t>& cells() { return cells_; }

  static bool isOccupiedValue(int8_t v) { return v >= kOccupiedFrom; }
  static bool isFreeValue(int8_t v) { return v >= 0 && v < kOccupiedFrom; }
  bool isOccupied(int col, int row) const { return isOccupiedValue(at(col, row)); }
  bool isFree(int col, int row) const { return isFreeValue(at(col, row)); }
  bool isUnknown(int col, int row) const { return at(col, row) < 0; }

  /// World coordinates of a cell's centre.
  void cellCenter(int col, int row, double& x, double& y) const;
  /// World point -> cell containing it (may be outside the grid: check inside()).
  void worldToCell(double x, double y, int& col, int& row) const;
  /// World point -> continuous grid coordinates in cells (cell (c, r) spans [c, c+1) x [r, r+1)).
  void worldToGrid(double x, double y, double& gx, double& gy) const;
  /// Axis-aligned world bounds of the grid (with origin yaw, of its rotated rectangle).
  void bounds(double& xmin, double& ymin, double& xmax, double& ymax) const;

  CellCounts counts() const;

 private:
  int width_ = 0, height_ = 0;
  double resolution_ = 0.05;
  Pose2 origin_;
  std::vector<int8_t> cells_;
};

}  // namespace amr::maps
