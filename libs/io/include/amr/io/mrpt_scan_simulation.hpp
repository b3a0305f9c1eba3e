#pragma once
// Scans made by another simulator than ours: MRPT's COccupancyGridMap2D::laserScanSimulator (0.5-cell ray
// steps) at each step's true pose, replacing the step's scans with the same beam layout, plus seeded Gaussian
// range noise. Tests and benchmarks use it to check the localization against a reference
// that is not the project's own ray caster.
#include <cstdint>
#include <optional>
#include <vector>

#include "amr/core/pose2.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/maps/occupancy_grid.hpp"

namespace amr::io {

/// Replaces every scan of the steps that have a true pose (`truth[k]`) by MRPT's simulated scan on `map`;
/// returns the number of scans replaced.
size_t resimulateScansWithMrpt(std::vector<RawlogStep>& steps, const std::vector<std::optional<Pose2>>& truth,
                               const maps::OccupancyGrid& map, double rangeStd, uint32_t seed);

}  // namespace amr::io
