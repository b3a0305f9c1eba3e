// Skeleton / GVD build time of one tool on a map's free space, as a peer run in amr-eval manifests:
// amr's raster GVD (EDT + medial cells + thinning + graph) or OpenCV's cv::ximgproc::thinning (Zhang-Suen,
// Guo-Hall). scikit-image's medial_axis is bench/eval/skimage_skeleton.py. Best of --repeat runs.
// Usage: peer-skeleton MAP TOOL(amr|zhang-suen|guo-hall) REPEAT OUT_DIR  -> OUT_DIR/metrics.json
#include <algorithm>
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

#include "amr/core/atomic_file.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/planning/retraction.hpp"

using namespace amr;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s MAP amr|zhang-suen|guo-hall REPEAT OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    const std::string tool = argv[2];
    const int repeat = std::max(1, std::atoi(argv[3]));
    const planning::CSpace cs = planning::buildCSpace(maps::loadMap(argv[1]), 0.0, false);
    cv::Mat img(cs.height, cs.width, CV_8U), out;
    for (int r = 0; r < cs.height; ++r)
      for (int c = 0; c < cs.width; ++c) img.at<uint8_t>(cs.height - 1 - r, c) = cs.freeMask[cs.idx(c, r)] ? 255 : 0;
    nlohmann::json m = {{"cells", cs.freeMask.size()}};
    double best = 1e300;
    for (int i = 0; i < repeat; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      if (tool == "amr") {
        const auto gvd = planning::buildRasterGvd(cs);
        m["arcs"] = gvd.graph.arcs.size();
        m["nodes"] = gvd.graph.nodes.size();
      } else if (tool == "zhang-suen" || tool == "guo-hall") {
        cv::ximgproc::thinning(img, out, tool == "zhang-suen" ? cv::ximgproc::THINNING_ZHANGSUEN : cv::ximgproc::THINNING_GUOHALL);
        m["skeleton_pixels"] = cv::countNonZero(out);
      } else {
        std::fprintf(stderr, "peer-skeleton: error: unknown tool '%s'\n", tool.c_str());
        return 2;
      }
      best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    m["build_ms"] = best;
    ensureDirectory(argv[4]);
    writeFileAtomically(std::filesystem::path(argv[4]) / "metrics.json", m.dump(2) + "\n");
    std::printf("%s: %.1f ms on %zu cells\n", tool.c_str(), best, cs.freeMask.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "peer-skeleton: error: %s\n", e.what());
    return 2;
  }
}
