#pragma once
// Ray casting on an occupancy grid by sphere tracing on its Euclidean distance transform
// (J. C. Hart, "Sphere tracing", The Visual Computer 12, 1996): in open space the ray jumps by
// the distance from its cell to the nearest non-free cell; near obstacles it walks cell by cell
// (J. Amanatides, A. Woo, "A fast voxel traversal algorithm", Eurographics 1987), so the hit is the
// exact entry point of the first occupied cell the ray meets.
#include <cstdint>
#include <vector>

#include "amr/core/pose2.hpp"
#include "amr/maps/distance_transform.hpp"
#include "amr/maps/occupancy_grid.hpp"

namespace amr::maps {

enum class RayResult : uint8_t {
  Hit,       ///< met an occupied cell within range
  MaxRange,  ///< nothing within range
  Unknown,   ///< entered an unknown cell first
  OutOfMap,  ///< left the grid first (or started outside it)
};

struct RayHit {
  RayResult result = RayResult::MaxRange;
  double range = 0;       ///< metres to the hit / the unknown cell / the map border / maxRange
  double nx = 0, ny = 0;  ///< unit surface normal at a Hit (world frame, pointing to free space)
};

class RayCaster {
 public:
  /// Precomputes the distance transform of the non-free cells (occupied and unknown). Unknown cells within
  /// `unknownGapCells` of a free cell count as free: maps built from scans leave unknown speckles between
  /// diverging beams in free space, which must not stop a ray (0 keeps every unknown cell blocking).
  /// Occupied 8-connected blobs of fewer than `minObstacleCells` cells (people, noise left in a map built
  /// from scans) are treated as free too.
  explicit RayCaster(const maps::OccupancyGrid& grid, double unknownGapCells = 0, int minObstacleCells = 0);
  const maps::OccupancyGrid& grid() const { return *grid_; }

  /// Casts from world point (x, y) along world angle `angle` up to `maxRange` metres.
  /// `withNormal` also estimates the surface normal from the distance-field gradient at the hit.
  RayHit cast(double x, double y, double angle, double maxRange, bool withNormal = false) const;
  /// What a range sensor would read (the simulator's ideal beam): the distance to the first occupied or
  /// unknown cell, or `maxRange` when there is none within range or the ray leaves the map first.
  double range(double x, double y, double angle, double maxRange) const {
    const RayHit h = cast(x, y, angle, maxRange);
    return h.result == RayResult::Hit || h.result == RayResult::Unknown ? h.range : maxRange;
  }

  /// Distance (m) from a world point to the nearest occupied-or-unknown cell centre (0 outside).
  double clearance(double x, double y) const;
  /// Cell state at a world point: 0 free, 1 occupied, 2 unknown, 3 outside.
  int stateAt(double x, double y) const;

  /// Counters (for benchmarks): samples taken by the last casts (jumps + cell steps).
  mutable uint64_t samples = 0;

 private:
  double fieldAt(double gx, double gy) const;  // bilinear, in cells
  const maps::OccupancyGrid* grid_;
  // What the cast loop reads: one byte per cell of the grid padded by a ring of "outside" cells (so that no
  // step needs a bounds check), coding occupied / unknown / outside, or a free cell's clearance.
  std::vector<uint8_t> code_;
  int stride_ = 0;          // padded width
  maps::DistanceField df_;  // centre-to-centre distance to the non-free cells: clearance() and normals
  double cosO_ = 1, sinO_ = 0, invRes_ = 1;
};

}  // namespace amr::maps
