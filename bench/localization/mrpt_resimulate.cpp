// amr-bench-mrpt-resimulate: replaces every scan of a simulated rawlog by the one MRPT's own ray caster
// (COccupancyGridMap2D::laserScanSimulator, Gaussian range noise from MRPT's seeded generator) returns at the
// ground-truth pose, so that the localization is tested on scans made by another simulator than ours.
// Usage: amr-bench-mrpt-resimulate IN.rawlog GT.tum MAP OUT.rawlog [range_std=0.01] [seed=1]
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/random/RandomGenerators.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "amr/core/tum.hpp"
#include "amr/io/occupancy_mapping.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/io/rawlog_writer.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/maps/mrpt_conversion.hpp"

int main(int argc, char** argv) {
  if (argc < 5) {
    std::cerr << "usage: amr-bench-mrpt-resimulate IN.rawlog GT.tum MAP OUT.rawlog [range_std=0.01] [seed=1]\n";
    return 2;
  }
  const double sigma = argc > 5 ? std::atof(argv[5]) : 0.01;
  const int seed = argc > 6 ? std::atoi(argv[6]) : 1;
  try {
    auto steps = amr::io::readRawlog(argv[1]);
    const auto gt = amr::readTum(argv[2]);
    const auto at = amr::io::posesAtSteps(steps, gt, 1e-3);
    mrpt::maps::COccupancyGridMap2D m;
    amr::maps::toMrpt(amr::maps::loadMap(argv[3]), m);
    mrpt::random::getRandomGenerator().randomize(uint32_t(seed));
    amr::io::RawlogWriter w(argv[4]);
    size_t scans = 0;
    for (size_t k = 0; k < steps.size(); ++k) {
      if (!at[k]) continue;
      for (auto& s : steps[k].scans) {
        const size_t n = s.ranges.size();
        mrpt::obs::CObservation2DRangeScan obs;
        obs.aperture = float(s.angleIncrement * double(n - 1));
        obs.rightToLeft = true;
        obs.maxRange = s.maxRange;
        // MRPT's beams are symmetric about the sensor axis: rotate the sensor to where ours start.
        const double yaw = s.sensorPose.yaw + s.angleStart + 0.5 * obs.aperture;
        obs.sensorPose = mrpt::poses::CPose3D(s.sensorPose.x, s.sensorPose.y, 0, yaw, 0, 0);
        m.laserScanSimulator(obs, mrpt::poses::CPose2D(at[k]->x, at[k]->y, at[k]->yaw), 0.5f, n, float(sigma), 1, 0.0);
        s.sensorPose.yaw = yaw;
        s.angleStart = -0.5 * obs.aperture;
        for (size_t b = 0; b < n; ++b) {
          s.ranges[b] = obs.getScanRange(b);
          s.valid[b] = obs.getScanRangeValidity(b) && s.ranges[b] < s.maxRange;
        }
        s.rangeStd = sigma;
        ++scans;
      }
      w.write(steps[k]);
    }
    w.commit();
    std::cout << "wrote " << argv[4] << ": " << scans << " scans from MRPT's laserScanSimulator (sigma " << sigma
              << " m, seed " << seed << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "amr-bench-mrpt-resimulate: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
