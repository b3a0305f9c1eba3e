// GVD build time: amr raster GVD (EDT + medial cells + distance-ordered homotopic thinning + graph) against
// OpenCV's cv::ximgproc::thinning (Zhang-Suen and Guo-Hall) on the same free-space images. scikit-image's
// medial_axis is timed by bench/planning/skimage_medial_axis.py on the PGM this program writes.
// Usage: bench_planning_gvd MAP [MAP...]   (prints a table; writes /tmp/amr_gvd_free_<i>.pgm)
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

#include "amr/maps/map_io.hpp"
#include "amr/maps/distance_transform.hpp"
#include "amr/planning/retraction.hpp"

using namespace amr;
using Clock = std::chrono::steady_clock;

template <class F>
double bestOf(int n, F&& f) {
  double best = 1e300;
  for (int i = 0; i < n; ++i) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  return best;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MAP [MAP...]\n", argv[0]);
    return 2;
  }
  // --app MAP RADIUS [MODE]: what amr-plan --method retraction runs (map, C-space of the robot, then the
  // planner's setup), a first (cold) run and warm runs, against the exact EDT of the same C-space. MODE: `app`
  // (default, as amr-plan: keepFreedMemory, then the heap reserved on huge pages for the map), `keep-heap`
  // (keepFreedMemory without the huge-page reserve), `glibc` (malloc defaults).
  if (std::string(argv[1]) == "--app" && argc >= 4) {
    const std::string mode = argc >= 5 ? argv[4] : "app";
    if (mode != "glibc") planning::keepFreedMemory();
    const maps::OccupancyGrid grid = maps::loadMap(argv[2]);
    if (mode == "app") planning::keepFreedMemory(planning::kHeapBytesPerCell * grid.size());
    const double radius = std::atof(argv[3]);
    const planning::CSpace cs = planning::buildCSpace(grid, radius, false);
    std::vector<uint8_t> seed(cs.freeMask.size());
    for (size_t k = 0; k < seed.size(); ++k) seed[k] = !cs.freeMask[k];
    std::printf("mode %s\n", mode.c_str());
    auto cpuMs = [] {
      rusage u{};
      getrusage(RUSAGE_SELF, &u);
      return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e3;
    };
    auto faults = [] {
      rusage u{};
      getrusage(RUSAGE_SELF, &u);
      return long(u.ru_minflt);
    };
    for (int i = 0; i < 5; ++i) {
      const double c0 = cpuMs();
      const long f0 = faults();
      auto t0 = Clock::now();
      auto planner = planning::makePlanner("retraction");
      planner->setup(cs);
      const double setupMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      const double setupCpu = cpuMs() - c0;
      const long setupFaults = faults() - f0;
      const double gvdMs = planner->setupStats()["gvd_build_ms"].get<double>();
      const double e0 = cpuMs();
      t0 = Clock::now();
      const auto df = maps::euclideanDistanceTransform(seed, cs.width, cs.height, false);
      const double edtMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      const double edtCpu = cpuMs() - e0;
      std::printf("run %d: setup %.1f ms wall / %.1f ms cpu, %ld page faults (gvd_build %.1f ms); exact EDT %.1f ms "
                  "wall / %.1f ms cpu; cpu ratio %.2f\n",
                  i, setupMs, setupCpu, setupFaults, gvdMs, edtMs, edtCpu, setupCpu / std::max(edtCpu, 1e-3));
    }
    return 0;
  }
  // --amr-only: skip OpenCV (for profiling).
  const bool amrOnly = std::string(argv[1]) == "--amr-only";
  if (amrOnly) {
    ++argv;
    --argc;
  }
  std::printf("%-40s %10s %10s %12s %12s %8s %8s %8s\n", "map", "cells", "amr_ms", "cv_zs_ms", "cv_gh_ms",
              "arcs", "nodes", "comps");
  for (int i = 1; i < argc; ++i) {
    const maps::OccupancyGrid grid = maps::loadMap(argv[i]);
    const planning::CSpace cs = planning::buildCSpace(grid, 0.0, false);
    planning::RasterGvd gvd;
    const double amrMs = bestOf(5, [&] {
      const auto t0 = Clock::now();
      gvd = planning::buildRasterGvd(cs);
      if (amrOnly) std::printf("  run %.1f ms\n", std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    });
    // The same free mask as an 8-bit image (row 0 at the top, as the PGM).
    cv::Mat img(cs.height, cs.width, CV_8U);
    for (int r = 0; r < cs.height; ++r)
      for (int c = 0; c < cs.width; ++c) img.at<uint8_t>(cs.height - 1 - r, c) = cs.freeMask[cs.idx(c, r)] ? 255 : 0;
    const std::string pgm = "/tmp/amr_gvd_free_" + std::to_string(i) + ".pgm";
    cv::imwrite(pgm, img);
    cv::Mat out;
    if (amrOnly) {
      std::printf("%-40s %10zu %10.1f\n", argv[i], cs.freeMask.size(), amrMs);
      continue;
    }
    const double zs = bestOf(3, [&] { cv::ximgproc::thinning(img, out, cv::ximgproc::THINNING_ZHANGSUEN); });
    const double gh = bestOf(3, [&] { cv::ximgproc::thinning(img, out, cv::ximgproc::THINNING_GUOHALL); });
    std::printf("%-40s %10zu %10.1f %12.1f %12.1f %8zu %8zu %8d\n", argv[i], cs.freeMask.size(), amrMs, zs, gh,
                gvd.graph.arcs.size(), gvd.graph.nodes.size(), gvd.graph.components());
    std::printf("  free mask written to %s\n", pgm.c_str());
  }
  return 0;
}
