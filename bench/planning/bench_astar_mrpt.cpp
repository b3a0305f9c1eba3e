// A* (amr, octile, no corner cutting) against MRPT's mrpt::nav::PlannerSimple2D (wavefront on the grid)
// on the same queries: Moving AI scenarios (all problems) or seeded random free start/goal pairs.
// Usage: bench_planning_astar_mrpt MAP [--scen FILE] [--queries N] [--radius R] [--seed S]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/nav/planners/PlannerSimple2D.h>

#include "amr/maps/map_io.hpp"
#include "amr/maps/mrpt_conversion.hpp"
#include "amr/planning/astar.hpp"
#include "amr/planning/movingai.hpp"

using namespace amr;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MAP [--scen FILE] [--queries N] [--radius R] [--seed S]\n", argv[0]);
    return 2;
  }
  std::string scen;
  int nq = 50;
  double radius = 0;
  unsigned seed = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--scen")) scen = argv[i + 1];
    else if (!std::strcmp(argv[i], "--queries")) nq = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--radius")) radius = std::stod(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seed")) seed = unsigned(std::stoul(argv[i + 1]));
  }
  const maps::OccupancyGrid grid = maps::loadMap(argv[1]);
  const planning::CSpace cs = planning::buildCSpace(grid, radius, false);
  mrpt::maps::COccupancyGridMap2D mg;
  maps::toMrpt(grid, mg);
  std::vector<std::pair<planning::Point, planning::Point>> qs;  // grid coordinates
  if (!scen.empty()) {
    for (const auto& p : planning::readScen(scen))
      qs.push_back({planning::movingAiCellCentre(p.sx, p.sy, p.mapHeight), planning::movingAiCellCentre(p.gx, p.gy, p.mapHeight)});
  } else {
    std::mt19937 rng(seed);
    std::vector<size_t> freeCells;
    for (size_t i = 0; i < cs.freeMask.size(); ++i)
      if (cs.freeMask[i]) freeCells.push_back(i);
    std::uniform_int_distribution<size_t> pick(0, freeCells.size() - 1);
    while (int(qs.size()) < nq) {
      const size_t a = freeCells[pick(rng)], b = freeCells[pick(rng)];
      const int ac = int(a % size_t(cs.width)), ar = int(a / size_t(cs.width));
      const int bc = int(b % size_t(cs.width)), br = int(b / size_t(cs.width));
      if (!planning::astarGrid(cs, ac, ar, bc, br).found) continue;
      qs.push_back({{ac + 0.5, ar + 0.5}, {bc + 0.5, br + 0.5}});
    }
  }
  mrpt::nav::PlannerSimple2D mp;
  mp.robotRadius = float(radius);
  mp.minStepInReturnedPath = 0.0f;
  mp.occupancyThreshold = 0.5f;
  double tAmr = 0, tMrpt = 0;
  int okAmr = 0, okMrpt = 0;
  std::vector<double> ratios;
  for (const auto& [s, g] : qs) {
    auto t0 = Clock::now();
    const auto gp = planning::astarGrid(cs, int(s.x), int(s.y), int(g.x), int(g.y));
    tAmr += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    okAmr += gp.found;
    const planning::Point ws = cs.toWorld(s), wg = cs.toWorld(g);
    std::deque<mrpt::math::TPoint2D> path;
    bool notFound = true;
    t0 = Clock::now();
    mp.computePath(mg, mrpt::poses::CPose2D(ws.x, ws.y, 0), mrpt::poses::CPose2D(wg.x, wg.y, 0), path, notFound);
    tMrpt += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!notFound) {
      ++okMrpt;
      double L = 0;
      for (size_t i = 1; i < path.size(); ++i) L += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
      if (gp.found && gp.cost > 0) ratios.push_back(L / (gp.cost * cs.resolution));
    }
  }
  std::sort(ratios.begin(), ratios.end());
  std::printf("map %s, %zu queries, robot radius %.3f m\n", argv[1], qs.size(), radius);
  std::printf("  amr astar : solved %d, total %.1f ms, mean %.3f ms/query\n", okAmr, tAmr, tAmr / double(qs.size()));
  std::printf("  mrpt PlannerSimple2D: solved %d, total %.1f ms, mean %.3f ms/query\n", okMrpt, tMrpt,
              tMrpt / double(qs.size()));
  std::printf("  time ratio mrpt/amr = %.2f; median length ratio mrpt/amr = %.4f\n", tMrpt / tAmr,
              ratios.empty() ? 0.0 : ratios[ratios.size() / 2]);
  return 0;
}
