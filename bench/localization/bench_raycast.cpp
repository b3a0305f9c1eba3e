// Beams per second: amr::maps::RayCaster (sphere tracing on the EDT) against MRPT's
// COccupancyGridMap2D::laserScanSimulator on the same map and poses.
// Usage: bench_localization_raycast MAP [poses=2000] [beams=361] [maxRange=30]
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include "amr/maps/ray_casting.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/maps/mrpt_conversion.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_localization_raycast MAP [poses] [beams] [maxRange]\n";
    return 2;
  }
  const auto grid = amr::maps::loadMap(argv[1]);
  const int nPoses = argc > 2 ? std::stoi(argv[2]) : 2000, beams = argc > 3 ? std::stoi(argv[3]) : 361;
  const double maxR = argc > 4 ? std::stod(argv[4]) : 30;
  amr::maps::RayCaster rc(grid);
  mrpt::maps::COccupancyGridMap2D m;
  amr::maps::toMrpt(grid, m);
  // Poses in free cells with clearance.
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> C(0, grid.width() - 1), R(0, grid.height() - 1);
  std::uniform_real_distribution<double> A(-M_PI, M_PI);
  std::vector<amr::Pose2> poses;
  while (int(poses.size()) < nPoses) {
    const int c = C(rng), r = R(rng);
    if (!grid.isFree(c, r)) continue;
    double x, y;
    grid.cellCenter(c, r, x, y);
    if (rc.clearance(x, y) < 0.3) continue;
    poses.push_back({x, y, A(rng)});
  }
  const double fov = M_PI, inc = fov / (beams - 1);
  auto t0 = std::chrono::steady_clock::now();
  double sumOurs = 0;
  for (const auto& p : poses)
    for (int k = 0; k < beams; ++k) sumOurs += rc.cast(p.x, p.y, p.yaw - fov / 2 + k * inc, maxR).range;
  auto t1 = std::chrono::steady_clock::now();
  mrpt::obs::CObservation2DRangeScan scan;
  scan.aperture = float(fov);
  scan.maxRange = float(maxR);
  scan.rightToLeft = true;
  double sumMrpt = 0;
  for (const auto& p : poses) {
    m.laserScanSimulator(scan, mrpt::poses::CPose2D(p.x, p.y, p.yaw), 0.5f, size_t(beams), 0.0f, 1, 0.0);
    for (int k = 0; k < beams; ++k) sumMrpt += scan.getScanRange(size_t(k));
  }
  auto t2 = std::chrono::steady_clock::now();
  const double so = std::chrono::duration<double>(t1 - t0).count(), sm = std::chrono::duration<double>(t2 - t1).count();
  const double nb = double(nPoses) * beams;
  std::cout << "map " << argv[1] << " (" << grid.width() << "x" << grid.height() << " @ " << grid.resolution()
            << " m), " << nPoses << " poses x " << beams << " beams, max range " << maxR << " m\n";
  std::cout << "amr RayCaster (EDT sphere tracing): " << nb / so / 1e6 << " Mbeams/s\n";
  std::cout << "MRPT laserScanSimulator:            " << nb / sm / 1e6 << " Mbeams/s\n";
  std::cout << "ratio amr/MRPT: " << sm / so << "x; mean range amr " << sumOurs / nb << " m, MRPT " << sumMrpt / nb
            << " m\n";
  return 0;
}
