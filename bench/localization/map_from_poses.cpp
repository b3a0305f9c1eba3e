// Occupancy grid from a rawlog and known poses with libs/io's mapper (a stand-in for `amr-map from-rawlog`,
// whose app is not on this branch). Usage: amr-bench-map-from-poses RAWLOG POSES.tum OUT.yaml [resolution]
#include <iostream>

#include "amr/core/tum.hpp"
#include "amr/io/occupancy_mapping.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/maps/map_io.hpp"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: amr-bench-map-from-poses RAWLOG POSES.tum OUT.yaml [resolution]\n";
    return 2;
  }
  try {
    const auto steps = amr::io::readRawlog(argv[1]);
    const auto traj = amr::readTum(argv[2]);
    const auto at = amr::io::posesAtSteps(steps, traj);
    std::vector<amr::io::RawlogStep> s2;
    std::vector<amr::Pose2> p2;
    for (size_t i = 0; i < steps.size(); ++i)
      if (at[i] && !steps[i].scans.empty()) {
        s2.push_back(steps[i]);
        p2.push_back(*at[i]);
      }
    amr::io::OccupancyMappingOptions opt;
    if (argc > 4) opt.resolution = std::stod(argv[4]);
    size_t used = 0;
    const auto grid = amr::io::buildOccupancyMap(s2, p2, opt, &used);
    amr::maps::saveMap(grid, argv[3]);
    std::cout << "wrote " << argv[3] << ": " << grid.width() << " x " << grid.height() << ", " << s2.size()
              << " scans, " << used << " beams\n";
  } catch (const std::exception& e) {
    std::cerr << "amr-bench-map-from-poses: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
