// GVD build time: amr raster GVD (EDT + medial cells + distance-ordered homotopic thinning + graph) against
// OpenCV's cv::ximgproc::thinning (Zhang-Suen and Guo-Hall) on the same free-space images. scikit-image's
// medial_axis is timed by bench/planning/skimage_medial_axis.py on the PGM this program writes.
// Usage: bench_planning_gvd MAP [MAP...]   (prints a table; writes /tmp/amr_gvd_free_<i>.pgm)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

#include "amr/maps/map_io.hpp"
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
    const double amrMs = bestOf(5, [&] { gvd = planning::buildRasterGvd(cs); });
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
    // --amr-only: skip OpenCV (for profiling).
  const bool amrOnly = std::string(argv[1]) == "--amr-only";
  if (amrOnly) {
    ++argv;
    --argc;
  }
  std::printf("%-40s %10zu %10.1f %12.1f %12.1f %8zu %8zu %8d\n", argv[i], cs.freeMask.size(), amrMs, zs, gh,
                gvd.graph.arcs.size(), gvd.graph.nodes.size(), gvd.graph.components());
    std::printf("  free mask written to %s\n", pgm.c_str());
  }
  return 0;
}
