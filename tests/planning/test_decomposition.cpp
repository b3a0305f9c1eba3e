// Cell decompositions: trapezoids tile C_free exactly (areas add up, every free cell centre in exactly one
// cell, no occupied one in any), on programmatic grids, the arena map, a ROS map and polygon files;
// the quadtree covers C_free with --min-cell 1 and trades accuracy for fewer cells as it grows.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "amr/core/error.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/planning/funnel.hpp"
#include "amr/planning/quadtree.hpp"
#include "amr/planning/trapezoidal_decomposition.hpp"
#include "test_util.hpp"

using namespace amr;
using namespace amr::planning;

namespace {

void expectTiling(const CSpace& cs) {
  const TrapezoidalDecomposition dec = decomposeTrapezoids(traceFreeBoundary(cs));
  size_t freeCells = 0;
  for (auto v : cs.freeMask) freeCells += v;
  double area = 0;
  for (const auto& t : dec.cells) {
    EXPECT_GE(t.area(), -1e-9);
    area += t.area();
  }
  EXPECT_NEAR(area, double(freeCells), 1e-6);
  // Point location of every cell centre (bucketed by column for speed).
  std::vector<std::vector<int>> byCol(size_t(cs.width));
  for (size_t i = 0; i < dec.cells.size(); ++i) {
    const auto& t = dec.cells[i];
    for (int c = std::max(0, int(std::floor(t.x0))); c < std::min(cs.width, int(std::ceil(t.x1))); ++c) byCol[size_t(c)].push_back(int(i));
  }
  size_t bad = 0;
  for (int r = 0; r < cs.height; ++r)
    for (int c = 0; c < cs.width; ++c) {
      int inside = 0;
      for (int i : byCol[size_t(c)]) inside += dec.cells[size_t(i)].contains({c + 0.5, r + 0.5}, 0.0);
      const int want = cs.isFree(c, r) ? 1 : 0;
      if (inside != want) ++bad;
    }
  EXPECT_EQ(bad, 0u) << "cell centres covered a wrong number of times";
  // Adjacencies are positive-length vertical boundaries shared by the two cells.
  for (const auto& a : dec.adjacency) {
    EXPECT_GT(a.y1 - a.y0, 0);
    EXPECT_DOUBLE_EQ(dec.cells[size_t(a.a)].x1, a.x);
    EXPECT_DOUBLE_EQ(dec.cells[size_t(a.b)].x0, a.x);
  }
}

}  // namespace

TEST(Trapezoid, TilesProgrammaticGrids) {
  // Rooms, a pinch (diagonal contact), an island, unknown cells and obstacles on the border.
  expectTiling(buildCSpace(test::gridFromText({
                               "##########",
                               "#....#...#",
                               "#.##.#.#.#",
                               "#.##...#..",
                               "#....#.?..",
                               "###.##....",
                               "..#.#..##.",
                               "...#...#..",
                           }),
                           0, false));
  // Random grids (seeded) at several densities.
  std::mt19937 rng(7);
  for (double density : {0.1, 0.3, 0.5}) {
    maps::OccupancyGrid g(37, 23, 1.0, {}, maps::OccupancyGrid::kFree);
    std::bernoulli_distribution occ(density);
    for (auto& v : g.cells()) v = occ(rng) ? maps::OccupancyGrid::kOccupied : maps::OccupancyGrid::kFree;
    expectTiling(buildCSpace(g, 0, false));
  }
}

TEST(Trapezoid, TilesArenaAndRosMap) {
  const auto arena = test::dataset("movingai-grid-benchmarks/arena.map");
  const auto depot = test::dataset("ros-occupancy-maps/depot.yaml");
  if (!std::filesystem::exists(arena) || !std::filesystem::exists(depot))
    GTEST_SKIP() << "datasets not found at " << arena.parent_path() << " / " << depot.parent_path();
  expectTiling(buildCSpace(maps::loadMap(arena), 0, false));
  expectTiling(buildCSpace(maps::loadMap(depot), 0.2, false));
}

TEST(Trapezoid, ExactPolygonsAreasAddUp) {
  const auto file = std::filesystem::temp_directory_path() / "amr_plan_test_world.poly";
  {
    std::ofstream o(file);
    o << "# two obstacles\nbounds 0 0 10 6\n"
      << "polygon 2,1 4,1.5 3,4\n"
      << "polygon 6,1 9,1 9,5 7.5,3 6,5   # a non-convex one\n";
  }
  const PolygonWorld w = readPolygonFile(file);
  ASSERT_EQ(w.obstacles.size(), 2u);
  const TrapezoidalDecomposition dec = decomposeTrapezoids(w.freeLoops());
  double area = 0;
  for (const auto& t : dec.cells) area += t.area();
  // Shoelace: triangle (2,1),(4,1.5),(3,4) = 2.75 ; pentagon = 3*4 - 1.5*2/2*... computed exactly:
  auto shoelace = [](const Polyline& p) {
    double a = 0;
    for (size_t i = 0; i < p.size(); ++i) a += p[i].x * p[(i + 1) % p.size()].y - p[(i + 1) % p.size()].x * p[i].y;
    return std::abs(a) / 2;
  };
  EXPECT_NEAR(area, 60.0 - shoelace(w.obstacles[0]) - shoelace(w.obstacles[1]), 1e-9);
  // No overlap: random points are in exactly one trapezoid when free, none when inside an obstacle.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0, 10), uy(0, 6);
  for (int k = 0; k < 2000; ++k) {
    const Point p{ux(rng), uy(rng)};
    int n = 0;
    for (const auto& t : dec.cells) n += t.contains(p, -1e-9);
    EXPECT_EQ(n, w.pointFree(p) ? 1 : 0) << p.x << "," << p.y;
  }
  std::filesystem::remove(file);
}

TEST(Trapezoid, PolygonFileErrors) {
  const auto file = std::filesystem::temp_directory_path() / "amr_plan_test_bad.poly";
  auto expectBad = [&](const std::string& text, const std::string& needle) {
    {
      std::ofstream o(file);
      o << text;
    }
    try {
      readPolygonFile(file);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const BadInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  };
  expectBad("bounds 0 0 10 10\npolygon 1,1 5,5 5,1 1,5\n", "self-intersecting");  // a bow tie
  expectBad("bounds 0 0 10 10\npolygon 1,1 5,1\n", "at least 3");
  expectBad("polygon 1,1 5,1 3,3\n", "bounds");
  expectBad("bounds 0 0 10 10\npolygon 1,1 5,1 3,30\n", "outside the bounds");
  expectBad("bounds 0 0 10 10\npolygon 1,1 5,1 3,3\npolygon 2,1.5 6,2 4,4\n", "overlaps");
  expectBad("bounds 0 0 10 10\npolygon 1,1 5;1 3,3\n", "bad vertex");
  EXPECT_TRUE(selfIntersects({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));
  EXPECT_FALSE(selfIntersects({{0, 0}, {2, 0}, {2, 2}, {0, 2}}));
  std::filesystem::remove(file);
}

TEST(Quadtree, CoversFreeSpaceAndTradesAccuracy) {
  // A wall with a one-cell door: min-cell 1 finds the door, a coarse min-cell does not.
  std::vector<std::string> rows(16, std::string(16, '.'));
  for (int y = 0; y < 16; ++y) rows[size_t(y)][8] = '#';
  rows[5][8] = '.';
  const CSpace cs = buildCSpace(test::gridFromText(rows), 0, false);
  size_t freeCells = 0;
  for (auto v : cs.freeMask) freeCells += v;
  const Quadtree fine = buildQuadtree(cs, 1);
  EXPECT_DOUBLE_EQ(fine.freeArea, double(freeCells));
  EXPECT_EQ(fine.mixedLeaves, 0u);
  const Quadtree coarse = buildQuadtree(cs, 4);
  EXPECT_LT(coarse.freeArea, double(freeCells));
  EXPECT_LT(coarse.leaves.size(), fine.leaves.size());
  EXPECT_GT(coarse.mixedLeaves, 0u);
  const Query q{{2.5, 8.5}, {13.5, 8.5}};
  auto p1 = makeQuadtreePlanner(1.0);
  p1->setup(cs);
  const Plan a = p1->solve(q);
  ASSERT_TRUE(a.found) << a.reason;
  EXPECT_EQ(firstCollision(cs, a.waypoints), -1);
  auto p4 = makeQuadtreePlanner(4.0);
  p4->setup(cs);
  EXPECT_FALSE(p4->solve(q).found);
  // Leaves do not overlap and free leaves contain only free cells.
  std::vector<int> cover(cs.freeMask.size(), 0);
  for (const auto& l : fine.leaves)
    for (int r = l.y; r < std::min(l.y + l.size, cs.height); ++r)
      for (int c = l.x; c < std::min(l.x + l.size, cs.width); ++c) {
        ++cover[cs.idx(c, r)];
        if (l.kind == QuadLeaf::Free) {
          EXPECT_TRUE(cs.isFree(c, r));
        }
      }
  for (int v : cover) EXPECT_EQ(v, 1);
}

// The funnel algorithm against hand-computed shortest paths (travel along +x: "left" is +y).
TEST(Funnel, ShortestPathThroughPortals) {
  auto length = [](const Polyline& p) {
    double s = 0;
    for (size_t k = 1; k < p.size(); ++k) s += dist(p[k - 1], p[k]);
    return s;
  };
  // A portal that spans the straight line: no turn.
  Polyline p = funnelPath({0, 0}, {10, 0}, {{5, 1}}, {{5, -1}});
  EXPECT_EQ(p.size(), 2u);
  EXPECT_NEAR(length(p), 10, 1e-12);
  // A portal above the line: the path turns at its lower (right) end.
  p = funnelPath({0, 0}, {10, 0}, {{5, 4}}, {{5, 2}});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[1].x, 5, 1e-12);
  EXPECT_NEAR(p[1].y, 2, 1e-12);
  EXPECT_NEAR(length(p), 2 * std::hypot(5, 2), 1e-12);
  // A zig-zag: up through (3, 1), down through (6, -1), then the goal; a portal in between that the segment
  // (3, 1) -> (6, -1) crosses inside adds no vertex.
  p = funnelPath({0, 0}, {10, 0}, {{3, 3}, {4.5, 2}, {6, -1}}, {{3, 1}, {4.5, -2}, {6, -3}});
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(p[1].y, 1, 1e-12);
  EXPECT_NEAR(p[2].y, -1, 1e-12);
  EXPECT_NEAR(length(p), std::hypot(3, 1) + std::hypot(3, 2) + std::hypot(4, 1), 1e-12);
  // A U-turn: out along +x through a portal, back along -x through one above it (its left end is now the
  // lower one): the path turns around the wall's end (8, 1) between them.
  p = funnelPath({0, 0}, {0, 2}, {{8, 1}, {8, 1}}, {{8, -1}, {8, 3}});
  // Left/right as seen travelling: out through x = 8 (left = top (8, 1)), back through it (left = bottom).
  ASSERT_GE(p.size(), 3u);
  EXPECT_NEAR(length(p), 2 * std::hypot(8, 1), 1e-12);
}
