// Beams per second: amr::maps::RayCaster (sphere tracing on the EDT) against MRPT's
// COccupancyGridMap2D::laserScanSimulator on the same map and poses, doing the same work.
// Usage: bench_localization_raycast MAP [poses=2000] [beams=361] [maxRange=30] [repeats=5] [only=both|amr|mrpt] [modes=ab|a|b]
//
// Both casters get the same three-valued grid (occupied >= 50, free, unknown), the same sensor poses and
// the same beam angles. Two modes:
//  (a) "localization": the grid as it is. Both stop at the first occupied *or unknown* cell: ours reports
//      Unknown there, MRPT 2.5.8 (threshold 0.5) reports an invalid beam (its loop continues only while a
//      cell is more free than the threshold; an unknown cell, log-odds 0, ends it).
//  (b) "unknown as free": unknown cells are made free in the grid both casters get, so every ray runs to
//      an occupied cell, the map border or the maximum range (long rays: the worst case for MRPT's walk).
// A beam's range is compared as "distance to the hit, or maxRange when there is no hit" for both
// (MRPT's invalid beams and our Unknown / OutOfMap / MaxRange results).
// MRPT steps RAYTRACE_STEP_SIZE_IN_CELL_UNITS (0.8) cells per sample and stops after round(maxRange / res)
// samples, i.e. at 0.8 maxRange: it is given maxRange / 0.8 so that both trace rays of the same length.
// Timing: best of `repeats` alternating runs of each (the machine may be shared). For instruction counts run e.g.
//   valgrind --tool=callgrind --toggle-collect='*castAllAmr*' bench_localization_raycast MAP 200 361 30 1 amr a
// (or --toggle-collect='*castAllMrpt*' ... mrpt a) and divide Ir by the beams printed.
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>

#include "amr/maps/map_io.hpp"
#include "amr/maps/mrpt_conversion.hpp"
#include "amr/maps/ray_casting.hpp"

namespace {
using amr::maps::OccupancyGrid;

struct Setup {
  std::vector<amr::Pose2> poses;
  int beams = 361;
  double fov = M_PI, maxR = 30;
};

// The timed loops (kept out of line so that callgrind can count them alone with --toggle-collect).
__attribute__((noinline)) void castAllAmr(const amr::maps::RayCaster& rc, const Setup& s, std::vector<float>& out) {
  const double inc = s.fov / (s.beams - 1);
  size_t j = 0;
  for (const auto& p : s.poses)
    for (int k = 0; k < s.beams; ++k) {
      const amr::maps::RayHit h = rc.cast(p.x, p.y, p.yaw - s.fov / 2 + k * inc, s.maxR);
      out[j++] = float(h.result == amr::maps::RayResult::Hit ? h.range : s.maxR);
    }
}

__attribute__((noinline)) void castAllMrpt(const mrpt::maps::COccupancyGridMap2D& m, double dx, double dy,
                                           const Setup& s, std::vector<float>& out) {
  mrpt::obs::CObservation2DRangeScan scan;
  scan.aperture = float(s.fov);
  scan.maxRange = float(s.maxR / mrpt::maps::COccupancyGridMap2D::RAYTRACE_STEP_SIZE_IN_CELL_UNITS);
  scan.rightToLeft = true;
  size_t j = 0;
  for (const auto& p : s.poses) {
    m.laserScanSimulator(scan, mrpt::poses::CPose2D(p.x + dx, p.y + dy, p.yaw), 0.5f, size_t(s.beams), 0.0f, 1, 0.0);
    for (int k = 0; k < s.beams; ++k)
      out[j++] = scan.getScanRangeValidity(size_t(k)) ? scan.getScanRange(size_t(k)) : float(s.maxR);
  }
}

template <class F>
void timeOnce(double& best, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

void runMode(const char* name, const OccupancyGrid& grid, const Setup& s, int repeats, const std::string& only) {
  const amr::maps::RayCaster rc(grid);
  mrpt::maps::COccupancyGridMap2D m;
  amr::maps::toMrpt(grid, m);
  // MRPT may move the origin to a multiple of the resolution: give it poses in its own frame.
  const double dx = m.getXMin() - grid.origin().x, dy = m.getYMin() - grid.origin().y;
  const size_t nb = s.poses.size() * size_t(s.beams);
  std::vector<float> ra(nb), rm(nb);
  const bool doA = only != "mrpt", doM = only != "amr";
  // Alternate the two so that both see the same machine load; keep the best run of each.
  double ta = 1e300, tm = 1e300;
  for (int i = 0; i < repeats; ++i) {
    if (doA) timeOnce(ta, [&] { castAllAmr(rc, s, ra); });
    if (doM) timeOnce(tm, [&] { castAllMrpt(m, dx, dy, s, rm); });
  }
  std::printf("(%s) %zu beams\n", name, nb);
  if (doA) std::printf("  amr RayCaster:           %7.3f Mbeams/s\n", double(nb) / ta / 1e6);
  if (doM) std::printf("  MRPT laserScanSimulator: %7.3f Mbeams/s\n", double(nb) / tm / 1e6);
  if (!doA || !doM) return;
  // Agreement: mean ranges, beams on which only one of them hits something, mean |difference| where both hit.
  double sa = 0, sm = 0, sd = 0;
  size_t both = 0, onlyA = 0, onlyM = 0;
  const float noHit = float(s.maxR);
  for (size_t j = 0; j < nb; ++j) {
    sa += ra[j];
    sm += rm[j];
    const bool ha = ra[j] < noHit, hm = rm[j] < noHit;
    if (ha && hm) {
      ++both;
      sd += std::abs(double(ra[j]) - rm[j]);
    }
    onlyA += ha && !hm;
    onlyM += hm && !ha;
  }
  std::printf("  ratio amr/MRPT: %.2fx\n", tm / ta);
  std::printf("  mean range amr %.4f m, MRPT %.4f m (difference %.2f cells); hits: both %.1f%%, only amr %.2f%%, "
              "only MRPT %.2f%%; mean |amr - MRPT| on common hits %.2f cells\n",
              sa / double(nb), sm / double(nb), (sm - sa) / double(nb) / grid.resolution(), 100.0 * both / double(nb),
              100.0 * onlyA / double(nb), 100.0 * onlyM / double(nb), both ? sd / double(both) / grid.resolution() : 0.0);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
      std::cerr << "usage: bench_localization_raycast MAP [poses=2000] [beams=361] [maxRange=30] [repeats=5] "
                 "[only=both|amr|mrpt] [modes=ab|a|b]\n";
    return 2;
  }
  const OccupancyGrid loaded = amr::maps::loadMap(argv[1]);
  Setup s;
  const int nPoses = argc > 2 ? std::stoi(argv[2]) : 2000;
  s.beams = argc > 3 ? std::stoi(argv[3]) : 361;
  s.maxR = argc > 4 ? std::stod(argv[4]) : 30;
  const int repeats = argc > 5 ? std::stoi(argv[5]) : 5;
  const std::string only = argc > 6 ? argv[6] : "both", modes = argc > 7 ? argv[7] : "ab";
  // One three-valued grid for both (MRPT's log-odds would otherwise round intermediate values differently).
  OccupancyGrid grid = loaded, open = loaded;
  size_t unknown = 0;
  for (size_t i = 0; i < grid.size(); ++i) {
    const int8_t v = loaded.cells()[i];
    grid.cells()[i] = v < 0 ? OccupancyGrid::kUnknown : (OccupancyGrid::isOccupiedValue(v) ? OccupancyGrid::kOccupied : OccupancyGrid::kFree);
    open.cells()[i] = v < 0 ? OccupancyGrid::kFree : grid.cells()[i];
    unknown += v < 0;
  }
  // Poses in free cells with 0.3 m clearance from occupied and unknown cells.
  const amr::maps::RayCaster rc(grid);
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> C(0, grid.width() - 1), R(0, grid.height() - 1);
  std::uniform_real_distribution<double> A(-M_PI, M_PI);
  while (int(s.poses.size()) < nPoses) {
    const int c = C(rng), r = R(rng);
    if (!grid.isFree(c, r)) continue;
    double x, y;
    grid.cellCenter(c, r, x, y);
    if (rc.clearance(x, y) < 0.3) continue;
    s.poses.push_back({x, y, A(rng)});
  }
  std::printf("map %s (%dx%d @ %g m, %.1f%% unknown), %d poses x %d beams over %g deg, max range %g m, best of %d\n",
              argv[1], grid.width(), grid.height(), grid.resolution(), 100.0 * unknown / double(grid.size()), nPoses,
              s.beams, s.fov * 180 / M_PI, s.maxR, repeats);
  if (modes.find('a') != std::string::npos) runMode("a: localization, unknown cells stop rays", grid, s, repeats, only);
  if (modes.find('b') != std::string::npos) runMode("b: unknown cells made free for both", open, s, repeats, only);
  return 0;
}
