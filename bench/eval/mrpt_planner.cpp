// MRPT's mrpt::nav::PlannerSimple2D (wavefront on the grid) on one query, as a peer of amr-plan in
// amr-eval manifests. Usage: peer-mrpt-planner MAP START_X,Y GOAL_X,Y RADIUS OUT_DIR
// Writes OUT_DIR/metrics.json {found, length, time_ms, waypoints} (amr-plan's names); exit 3 when no path.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/nav/planners/PlannerSimple2D.h>
#include <nlohmann/json.hpp>

#include "amr/core/app.hpp"
#include "amr/core/atomic_file.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/maps/mrpt_conversion.hpp"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s MAP START_X,Y GOAL_X,Y RADIUS OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    const auto grid = amr::maps::loadMap(argv[1]);
    const auto s = amr::app::parseNumbers(argv[2], 2, "start"), g = amr::app::parseNumbers(argv[3], 2, "goal");
    mrpt::maps::COccupancyGridMap2D mg;
    amr::maps::toMrpt(grid, mg);
    mrpt::nav::PlannerSimple2D mp;
    mp.robotRadius = float(std::stod(argv[4]));
    mp.minStepInReturnedPath = 0.0f;
    mp.occupancyThreshold = 0.5f;
    std::deque<mrpt::math::TPoint2D> path;
    bool notFound = true;
    const auto t0 = std::chrono::steady_clock::now();
    mp.computePath(mg, mrpt::poses::CPose2D(s[0], s[1], 0), mrpt::poses::CPose2D(g[0], g[1], 0), path, notFound);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    double length = 0;
    for (size_t i = 1; i < path.size(); ++i) length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    nlohmann::json m = {{"found", !notFound}, {"time_ms", ms}, {"waypoints", path.size()}};
    if (!notFound) m["length"] = length;
    amr::ensureDirectory(argv[5]);
    amr::writeFileAtomically(std::filesystem::path(argv[5]) / "metrics.json", m.dump(2) + "\n");
    std::printf("PlannerSimple2D: %s, %.3f m in %.2f ms\n", notFound ? "no path" : "path", length, ms);
    return notFound ? 3 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "peer-mrpt-planner: error: %s\n", e.what());
    return 2;
  }
}
