// amr-bench-mrpt-resimulate: replaces every scan of a simulated rawlog by the one MRPT's own ray caster
// (COccupancyGridMap2D::laserScanSimulator, Gaussian range noise from MRPT's seeded generator) returns at the
// ground-truth pose, so that the localization is tested on scans made by another simulator than ours.
// Usage: amr-bench-mrpt-resimulate IN.rawlog GT.tum MAP OUT.rawlog [range_std=0.01] [seed=1]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "amr/core/tum.hpp"
#include "amr/io/occupancy_mapping.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/io/mrpt_scan_simulation.hpp"
#include "amr/io/rawlog_writer.hpp"
#include "amr/maps/map_io.hpp"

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
    const size_t scans = amr::io::resimulateScansWithMrpt(steps, at, amr::maps::loadMap(argv[3]), sigma, uint32_t(seed));
    amr::io::RawlogWriter w(argv[4]);
    for (size_t k = 0; k < steps.size(); ++k)
      if (at[k]) w.write(steps[k]);
    w.commit();
    std::cout << "wrote " << argv[4] << ": " << scans << " scans from MRPT's laserScanSimulator (sigma " << sigma
              << " m, seed " << seed << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "amr-bench-mrpt-resimulate: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
