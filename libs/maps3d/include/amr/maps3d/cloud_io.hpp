#pragma once
// 3-D map formats <-> 2-D occupancy grids: OctoMap (.bt/.ot) and PCL point clouds (.pcd).
// This is the only library that includes OctoMap or PCL.
#include <filesystem>
#include <optional>

#include "amr/maps/occupancy_grid.hpp"

namespace amr::maps3d {

struct ProjectionOptions {
  double zMin = 0.05, zMax = 2.0;        ///< the height band projected to 2-D (metres)
  std::optional<double> resolution;      ///< grid cell size (default: the octree's, or 0.05 for clouds)
  bool cloudEmptyCellsFree = false;      ///< clouds say nothing of free space: cells without points unknown unless set
};

/// Occupied cells extruded from z = 0 to `height` as occupied voxels; free cells written as free
/// voxels over the same height. Octree resolution = grid resolution. Binary .bt (or full .ot).
void saveOctomap(const maps::OccupancyGrid& grid, const std::filesystem::path& file, double height = 2.0);
/// Leaves within [zMin, zMax]: a cell is occupied if any occupied leaf falls in it, free if only free
/// leaves do, unknown otherwise.
maps::OccupancyGrid loadOctomap(const std::filesystem::path& file, const ProjectionOptions& opt = {});

/// Occupied cell centres as points at z = 0 (binary PCD).
void savePcd(const maps::OccupancyGrid& grid, const std::filesystem::path& file);
/// Points within [zMin, zMax], voxel-filtered (PCL VoxelGrid, leaf = resolution) and projected.
maps::OccupancyGrid loadPcd(const std::filesystem::path& file, const ProjectionOptions& opt = {});

bool isOctomapFile(const std::filesystem::path& file);
bool isPcdFile(const std::filesystem::path& file);

}  // namespace amr::maps3d
