// A* against the Moving AI optimal lengths (arena.map.scen, 130 problems) and hand-computed optima.
#include <gtest/gtest.h>

#include <cmath>

#include "amr/maps/map_io.hpp"
#include "amr/planning/astar.hpp"
#include "amr/planning/movingai.hpp"
#include "test_util.hpp"

using namespace amr;
using namespace amr::planning;

TEST(AStar, ReproducesEveryArenaOptimum) {
  const auto scen = test::dataset("movingai-grid-benchmarks/arena.map.scen");
  const auto mapFile = test::dataset("movingai-grid-benchmarks/arena.map");
  if (!std::filesystem::exists(scen) || !std::filesystem::exists(mapFile))
    GTEST_SKIP() << "dataset movingai-grid-benchmarks not found at " << scen.parent_path();
  const auto grid = maps::loadMap(mapFile);
  const CSpace cs = buildCSpace(grid, 0, false);
  const auto problems = readScen(scen);
  ASSERT_EQ(problems.size(), 130u);
  auto planner = makePlanner("astar");
  planner->setup(cs);
  int checked = 0;
  for (const auto& p : problems) {
    ASSERT_EQ(p.mapHeight, grid.height());
    const Plan plan = planner->solve({movingAiCellCentre(p.sx, p.sy, p.mapHeight), movingAiCellCentre(p.gx, p.gy, p.mapHeight)});
    ASSERT_TRUE(plan.found) << "problem " << p.id;
    EXPECT_NEAR(pathLength(plan.waypoints), p.optimal, 1e-4) << "problem " << p.id;
    EXPECT_EQ(firstCollision(cs, plan.waypoints), -1) << "problem " << p.id;
    ++checked;
  }
  EXPECT_EQ(checked, 130);
}

TEST(AStar, MovingAiMappingFlipsRows) {
  // Moving AI (x, y_top) on a map of height 49: row 0 = top -> grid row 48.
  const Point c = movingAiCellCentre(19, 26, 49);
  EXPECT_DOUBLE_EQ(c.x, 19.5);
  EXPECT_DOUBLE_EQ(c.y, 49 - 1 - 26 + 0.5);
}

TEST(AStar, NoCornerCuttingAndOctileCost) {
  // A diagonal gap between two blocks is not passable; the path must go around.
  const auto g = test::gridFromText({
      ".....",
      ".#...",
      "..#..",
      ".....",
  });
  const CSpace cs = buildCSpace(g, 0, false);
  // From (1,1) [row 1 from bottom = text row 2, col 1] to (2,2): diagonal blocked by both orthogonals.
  GridPath p = astarGrid(cs, 1, 1, 2, 2);
  ASSERT_TRUE(p.found);
  // Cells (2,1) and (1,2) are occupied, so the diagonal (1,1)->(2,2) is forbidden; compare with a brute-force
  // Bellman-Ford relaxation under the same rules.
  const int W = cs.width, H = cs.height;
  std::vector<double> d(size_t(W * H), INFINITY);
  d[cs.idx(1, 1)] = 0;
  for (int it = 0; it < W * H; ++it)
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c) {
        if (!cs.isFree(c, r)) continue;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            if (!dc && !dr) continue;
            const int c2 = c + dc, r2 = r + dr;
            if (!cs.isFree(c2, r2)) continue;
            if (dc && dr && (!cs.isFree(c + dc, r) || !cs.isFree(c, r + dr))) continue;
            d[cs.idx(c2, r2)] = std::min(d[cs.idx(c2, r2)], d[cs.idx(c, r)] + ((dc && dr) ? std::sqrt(2.0) : 1.0));
          }
      }
  EXPECT_NEAR(p.cost, d[cs.idx(2, 2)], 1e-12);
  EXPECT_GT(p.cost, std::sqrt(2.0) + 1e-9);  // the direct diagonal is forbidden
  // Open grid: straight and diagonal optima.
  const CSpace open = buildCSpace(test::gridFromText({"......", "......", "......", "......"}), 0, false);
  EXPECT_NEAR(astarGrid(open, 0, 0, 5, 3).cost, 2 + 3 * std::sqrt(2.0), 1e-12);
}

TEST(AStar, UnreachableGoal) {
  const auto g = test::gridFromText({"..#..", "..#..", "..#.."});
  const CSpace cs = buildCSpace(g, 0, false);
  EXPECT_FALSE(astarGrid(cs, 0, 0, 4, 0).found);
  auto planner = makePlanner("astar");
  planner->setup(cs);
  const Plan p = planner->solve({{0.5, 0.5}, {4.5, 0.5}});
  EXPECT_FALSE(p.found);
  EXPECT_FALSE(p.reason.empty());
}
