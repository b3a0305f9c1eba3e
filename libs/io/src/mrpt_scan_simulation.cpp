#include "amr/io/mrpt_scan_simulation.hpp"

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

#include "amr/core/random.hpp"
#include "amr/maps/mrpt_conversion.hpp"

namespace amr::io {

size_t resimulateScansWithMrpt(std::vector<RawlogStep>& steps, const std::vector<std::optional<Pose2>>& truth,
                               const maps::OccupancyGrid& map, double rangeStd, uint32_t seed) {
  mrpt::maps::COccupancyGridMap2D m;
  maps::toMrpt(map, m);
  // MRPT puts a grid's origin on a multiple of its resolution (toMrpt warns): the robot is moved with it, so that it
  // sees the same cells.
  const double shiftX = m.getXMin() - map.origin().x, shiftY = m.getYMin() - map.origin().y;
  // MRPT draws its range noise from its process-wide generator, and re-seeding it did not make a run repeat
  // (the same case gave other scans after another simulation in the same process): MRPT casts the rays
  // noise-free and the noise is ours, seeded.
  Random rng(seed);
  size_t scans = 0;
  for (size_t k = 0; k < steps.size() && k < truth.size(); ++k) {
    if (!truth[k]) continue;
    for (auto& s : steps[k].scans) {
      const size_t n = s.ranges.size();
      if (n < 2) continue;
      mrpt::obs::CObservation2DRangeScan obs;
      obs.aperture = float(s.angleIncrement * double(n - 1));
      obs.rightToLeft = true;
      obs.maxRange = float(s.maxRange);
      // MRPT's beams are symmetric about the sensor axis: rotate the sensor to where ours start.
      const double yaw = s.sensorPose.yaw + s.angleStart + 0.5 * obs.aperture;
      obs.sensorPose = mrpt::poses::CPose3D(s.sensorPose.x, s.sensorPose.y, 0, yaw, 0, 0);
      m.laserScanSimulator(obs, mrpt::poses::CPose2D(truth[k]->x + shiftX, truth[k]->y + shiftY, truth[k]->yaw), 0.5f, n, 0.0f, 1, 0.0);
      s.sensorPose.yaw = yaw;
      s.angleStart = -0.5 * obs.aperture;
      for (size_t b = 0; b < n; ++b) {
        const double r = obs.getScanRange(b);
        s.valid[b] = obs.getScanRangeValidity(b) && r < s.maxRange;
        s.ranges[b] = s.valid[b] ? r + rangeStd * rng.normal() : r;
      }
      s.rangeStd = rangeStd;
      ++scans;
    }
  }
  return scans;
}

}  // namespace amr::io
