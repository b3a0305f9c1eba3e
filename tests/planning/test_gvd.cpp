// Raster GVD (EDT + homotopic thinning) and exact GVD (Boost.Polygon segment Voronoi) checked against
// each other and against known medial axes; retraction paths follow the clearance ridge.
#include <gtest/gtest.h>

#include <cmath>

#include "amr/maps/map_io.hpp"
#include "amr/planning/retraction.hpp"
#include "test_util.hpp"

using namespace amr;
using namespace amr::planning;

namespace {

double distToPolyline(const Point& p, const Polyline& l) {
  double best = INFINITY;
  for (size_t i = 0; i + 1 < l.size(); ++i) {
    const double dx = l[i + 1].x - l[i].x, dy = l[i + 1].y - l[i].y, L2 = dx * dx + dy * dy;
    double t = L2 > 0 ? ((p.x - l[i].x) * dx + (p.y - l[i].y) * dy) / L2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    best = std::min(best, std::hypot(p.x - l[i].x - t * dx, p.y - l[i].y - t * dy));
  }
  if (l.size() == 1) best = dist(p, l[0]);
  return best;
}
double distToGraph(const Point& p, const GvdGraph& g) {
  double best = INFINITY;
  for (const auto& a : g.arcs) best = std::min(best, distToPolyline(p, a.points));
  return best;
}

/// Free 4-connected components of the C-space.
int freeComponents(const CSpace& cs) {
  std::vector<int> lab(cs.freeMask.size(), -1);
  int n = 0;
  for (int r = 0; r < cs.height; ++r)
    for (int c = 0; c < cs.width; ++c) {
      if (!cs.isFree(c, r) || lab[cs.idx(c, r)] >= 0) continue;
      std::vector<std::pair<int, int>> st{{c, r}};
      lab[cs.idx(c, r)] = n;
      while (!st.empty()) {
        auto [x, y] = st.back();
        st.pop_back();
        const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4; ++k)
          if (cs.isFree(x + dx[k], y + dy[k]) && lab[cs.idx(x + dx[k], y + dy[k])] < 0) {
            lab[cs.idx(x + dx[k], y + dy[k])] = n;
            st.push_back({x + dx[k], y + dy[k]});
          }
      }
      ++n;
    }
  return n;
}

}  // namespace

TEST(RasterGvd, CorridorMedialAxisIsTheCentreLine) {
  // A 41 x 9 free corridor (walls outside): its medial axis is the line y = 4.5 (between its ends).
  const CSpace cs = buildCSpace(maps::OccupancyGrid(41, 9, 1.0, {}, maps::OccupancyGrid::kFree), 0, false);
  const RasterGvd g = buildRasterGvd(cs);
  for (int c = 6; c < 35; ++c) {
    EXPECT_TRUE(g.skeleton[cs.idx(c, 4)]) << "column " << c;
    for (int r = 0; r < 9; ++r)
      if (r != 4) {
        EXPECT_FALSE(g.skeleton[cs.idx(c, r)]) << c << "," << r;
      }
  }
  EXPECT_EQ(g.graph.components(), 1);
  // Exact GVD: the centre line is an arc at clearance 4.5 (cell edges at y = 0 and 9).
  const GvdGraph ex = buildExactGvd(cs, 0.5);
  for (double x = 6; x < 35; x += 0.5) EXPECT_NEAR(distToGraph({x, 4.5}, ex), 0.0, 1e-9) << x;
}

TEST(RasterGvd, TopologyOfFreeSpaceIsKept) {
  // Islands (holes) and separate rooms: one GVD component per free component, one loop per island.
  const auto grid = test::gridFromText({
      "##############################",
      "#............#...............#",
      "#...####.....#.....###.......#",
      "#...####.....#.....###.......#",
      "#............#...............#",
      "#............#......#........#",
      "#.....##.....#...............#",
      "##############################",
  });
  const CSpace cs = buildCSpace(grid, 0, false);
  const RasterGvd g = buildRasterGvd(cs);
  EXPECT_EQ(g.graph.components(), freeComponents(cs));
  // Euler: a connected graph with h independent cycles has arcs - nodes + 1 = h per component.
  const int cycles = int(g.graph.arcs.size()) - int(g.graph.nodes.size()) + g.graph.components();
  EXPECT_EQ(cycles, 3);  // 1 island in the left room, 2 in the right room
}

TEST(RasterGvd, MatchesExactGvd) {
  // Rooms with pillars: every raster GVD cell lies within 1.5 cells of the exact GVD, and exact GVD points
  // of clearance >= 2 lie within 1.5 cells of the raster GVD (away from the clipped spurs near corners).
  const auto grid = test::gridFromText({
      "########################################",
      "#......................................#",
      "#......................................#",
      "#.....####...............####..........#",
      "#.....####...............####..........#",
      "#......................................#",
      "#......................................#",
      "#...............######.................#",
      "#...............######.................#",
      "#......................................#",
      "#......................................#",
      "#.........###..............###.........#",
      "#.........###..............###.........#",
      "#......................................#",
      "#......................................#",
      "########################################",
  });
  const CSpace cs = buildCSpace(grid, 0, false);
  const RasterGvd rg = buildRasterGvd(cs);
  const GvdGraph ex = buildExactGvd(cs, 0.5);
  EXPECT_EQ(rg.graph.components(), 1);
  EXPECT_EQ(ex.components(), 1);
  double worstRaster = 0, worstExact = 0;
  for (const auto& a : rg.graph.arcs)
    for (const auto& p : a.points) worstRaster = std::max(worstRaster, distToGraph(p, ex));
  for (const auto& a : ex.arcs)
    for (size_t i = 0; i < a.points.size(); ++i)
      if (a.clearance[i] >= 2.5) worstExact = std::max(worstExact, distToGraph(a.points[i], rg.graph));
  std::cout << "raster->exact max distance " << worstRaster << " cells, exact->raster " << worstExact << " cells\n";
  EXPECT_LE(worstRaster, 1.5);
  EXPECT_LE(worstExact, 1.5);
  // Same number of independent cycles (5 pillars).
  EXPECT_EQ(int(rg.graph.arcs.size()) - int(rg.graph.nodes.size()) + 1, 5);
  EXPECT_EQ(int(ex.arcs.size()) - int(ex.nodes.size()) + 1, 5);
}

TEST(RasterGvd, ArenaExactAndRasterAgree) {
  const auto mapFile = test::dataset("movingai-grid-benchmarks/arena.map");
  if (!std::filesystem::exists(mapFile)) GTEST_SKIP() << "dataset not found at " << mapFile;
  const CSpace cs = buildCSpace(maps::loadMap(mapFile), 0, false);
  const RasterGvd rg = buildRasterGvd(cs);
  const GvdGraph ex = buildExactGvd(cs, 0.5);
  EXPECT_EQ(rg.graph.components(), freeComponents(cs));
  double worst = 0;
  size_t n = 0, within = 0;
  for (const auto& a : rg.graph.arcs)
    for (const auto& p : a.points) {
      const double d = distToGraph(p, ex);
      worst = std::max(worst, d);
      ++n;
      within += d <= 1.5;
    }
  std::cout << "arena: " << within << "/" << n << " raster GVD cells within 1.5 cells of the exact GVD (max " << worst
            << ")\n";
  EXPECT_GE(double(within), 0.95 * double(n));
}

TEST(Retraction, PathClimbsToTheRidge) {
  const CSpace cs = buildCSpace(maps::OccupancyGrid(41, 9, 1.0, {}, maps::OccupancyGrid::kFree), 0, false);
  for (const char* m : {"retraction", "retraction-exact"}) {
    auto p = makePlanner(m);
    p->setup(cs);
    const Plan plan = p->solve({{5.5, 1.5}, {35.5, 7.5}});
    ASSERT_TRUE(plan.found) << m;
    EXPECT_EQ(firstCollision(cs, plan.waypoints), -1);
    // Most of the path runs on the centre line.
    double onAxis = 0;
    for (size_t i = 1; i < plan.waypoints.size(); ++i)
      if (std::abs(plan.waypoints[i].y - 4.5) < 0.51 && std::abs(plan.waypoints[i - 1].y - 4.5) < 0.51)
        onAxis += dist(plan.waypoints[i], plan.waypoints[i - 1]);
    EXPECT_GT(onAxis, 20.0) << m;
  }
}

