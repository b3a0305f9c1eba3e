// Any amr map -> any amr map format (e.g. a ROS YAML map -> MRPT .gridmap for pf-localization).
// Usage: amr-bench-convert-map IN OUT
#include <iostream>

#include "amr/maps/map_io.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: amr-bench-convert-map IN OUT\n";
    return 2;
  }
  try {
    amr::maps::saveMap(amr::maps::loadMap(argv[1]), argv[2]);
  } catch (const std::exception& e) {
    std::cerr << "amr-bench-convert-map: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
