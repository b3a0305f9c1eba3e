// Builds an occupancy grid from an MRPT simplemap with MRPT itself
// (COccupancyGridMap2D::loadFromSimpleMap) and saves it in any amr map format.
// Usage: amr-bench-simplemap2grid IN.simplemap[.gz] OUT.(yaml|png|gridmap) [resolution=0.05]
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimpleMap.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/serialization/CArchive.h>

#include <iostream>
#include <string>

#include "amr/maps/map_io.hpp"
#include "amr/maps/mrpt_conversion.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: amr-bench-simplemap2grid IN.simplemap[.gz] OUT.yaml [resolution]\n";
    return 2;
  }
  try {
    mrpt::maps::CSimpleMap sm;
    mrpt::io::CFileGZInputStream f(argv[1]);
    auto ar = mrpt::serialization::archiveFrom(f);
    ar >> sm;
    const float res = argc > 3 ? std::stof(argv[3]) : 0.05f;
    mrpt::maps::COccupancyGridMap2D grid(-10, 10, -10, 10, res);
    grid.insertionOptions.maxDistanceInsertion = 15;
    grid.insertionOptions.maxOccupancyUpdateCertainty = 0.55f;
    grid.insertionOptions.considerInvalidRangesAsFreeSpace = true;
    grid.loadFromSimpleMap(sm);
    amr::maps::OccupancyGrid g = amr::maps::fromMrpt(grid);
    // Trinary: MRPT's probabilities -> occupied (>= 50), free, unknown (exactly 0.5).
    for (auto& v : g.cells())
      if (v >= 0) v = v >= 50 ? amr::maps::OccupancyGrid::kOccupied : amr::maps::OccupancyGrid::kFree;
    amr::maps::saveMap(g, argv[2]);
    std::cout << "wrote " << argv[2] << ": " << g.width() << " x " << g.height() << " cells of " << res << " m, "
              << sm.size() << " keyframes\n";
  } catch (const std::exception& e) {
    std::cerr << "amr-bench-simplemap2grid: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
