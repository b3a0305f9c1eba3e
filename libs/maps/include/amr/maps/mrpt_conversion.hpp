#pragma once
// Conversions to and from MRPT's occupancy grid (cells: log-odds of being free).
#include "amr/maps/occupancy_grid.hpp"

namespace mrpt::maps {
class COccupancyGridMap2D;
}

namespace amr::maps {
/// MRPT grid -> ours: exact p = 0.5 cells are unknown, others get round(100 (1 - p_free)).
OccupancyGrid fromMrpt(const mrpt::maps::COccupancyGridMap2D& m);
/// Ours -> MRPT grid (origin yaw must be 0). Unknown cells become p = 0.5.
void toMrpt(const OccupancyGrid& g, mrpt::maps::COccupancyGridMap2D& m);
}  // namespace amr::maps
