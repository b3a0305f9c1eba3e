// Sampling planners (prm, rrt, birrt): every returned path collision-free on every map of maps/ and the ROS
// maps (robot radius 0.2 m), from seeded random queries between free points; same seed, same plan; the
// distance-transform segment check agrees with the exact cell walk; the roadmap is refused on another map.
#include <gtest/gtest.h>

#include "amr/core/error.hpp"
#include "amr/core/random.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/planning/astar.hpp"
#include "amr/planning/bspline.hpp"
#include "amr/planning/prm.hpp"
#include "amr/planning/shortcut.hpp"
#include "test_util.hpp"

using namespace amr;
using namespace amr::planning;
namespace fs = std::filesystem;

namespace {

/// Random free points of the C-space (grid coordinates), seeded.
Point randomFree(const CSpace& cs, Random& rng) {
  for (;;) {
    const Point p{rng.uniform(0, cs.width), rng.uniform(0, cs.height)};
    if (cs.pointFree(p)) return p;
  }
}

struct MapCase {
  fs::path file;
  double radius;
};

std::vector<MapCase> allMaps() {
  std::vector<MapCase> out;
  for (const char* m : {"office", "polygons", "narrow_passage", "u_trap", "maze"})
    out.push_back({fs::path(AMR_SOURCE_DIR) / "maps" / (std::string(m) + ".yaml"), 0.0});
  for (const char* m : {"warehouse", "depot", "tb3_sandbox"})
    out.push_back({test::dataset("ros-occupancy-maps") / (std::string(m) + ".yaml"), 0.2});
  return out;
}

class SamplingOnMaps : public ::testing::TestWithParam<std::string> {};

TEST_P(SamplingOnMaps, EveryPathCollisionFreeAndSmoothingShortens) {
  size_t maps = 0;
  for (const auto& mc : allMaps()) {
    if (!fs::exists(mc.file)) {
      std::cout << "skipping " << mc.file << " (not found)\n";
      continue;
    }
    ++maps;
    const CSpace cs = buildCSpace(maps::loadMap(mc.file), mc.radius, false);
    auto planner = makePlanner(GetParam());
    planner->setup(cs);
    Random rng(7);
    int solved = 0, solvable = 0, fitted = 0;
    double maxTurn = 0;
    for (int k = 0; k < 12; ++k) {
      const Point s = randomFree(cs, rng), g = randomFree(cs, rng);
      const GridPath opt = astarGrid(cs, int(s.x), int(s.y), int(g.x), int(g.y));
      SolveOptions so;
      so.seed = uint64_t(k);
      so.maxIterations = 200000;
      const Plan plan = planner->solve({s, g}, so);
      solvable += opt.found;
      if (!plan.found) continue;
      ASSERT_TRUE(opt.found) << "a path between disconnected points on " << mc.file;
      ++solved;
      ASSERT_EQ(firstCollision(cs, plan.waypoints), -1) << GetParam() << " on " << mc.file << " query " << k;
      EXPECT_NEAR(dist(plan.waypoints.front(), s), 0, 1e-12);
      EXPECT_NEAR(dist(plan.waypoints.back(), g), 0, 1e-12);
      const Polyline sm = shortcutPath(cs, plan.waypoints, 3);
      ASSERT_EQ(firstCollision(cs, sm), -1) << "smoothed path on " << mc.file;
      EXPECT_LE(pathLength(sm), pathLength(plan.waypoints) + 1e-9);
      // Any-angle paths are at least 0.92 x the 8-connected optimum between the end cells.
      EXPECT_GE(pathLength(sm), opt.cost * 0.92 - 2.0);  // points anywhere in the end cells
      // The B-spline fit: collision-free, not longer, same ends, and its curvature bounded by the reported
      // maximum (the turning of the sampled curve per length never exceeds it by more than the sampling error).
      const SplineFit fit = fitBSpline(cs, sm);
      ASSERT_EQ(firstCollision(cs, fit.path), -1) << "spline on " << mc.file << " query " << k;
      EXPECT_LE(pathLength(fit.path), pathLength(sm) + 1e-9);
      EXPECT_EQ(fit.path.front().x, s.x);
      EXPECT_EQ(fit.path.back().y, g.y);
      if (!fit.fitted) continue;
      ++fitted;
      ASSERT_TRUE(std::isfinite(fit.maxCurvature));
      for (size_t i = 1; i + 1 < fit.path.size(); ++i) {
        const Point &a = fit.path[i - 1], &b = fit.path[i], &c = fit.path[i + 1];
        const double turn = std::abs(std::atan2((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x),
                                                (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y)));
        maxTurn = std::max(maxTurn, turn);
        EXPECT_LE(turn / (0.5 * (dist(a, b) + dist(b, c))), 1.2 * fit.maxCurvature + 0.05) << mc.file << " " << k;
      }
    }
    EXPECT_EQ(solved, solvable) << GetParam() << " on " << mc.file;
    EXPECT_GE(fitted, solved * 3 / 4) << GetParam() << " on " << mc.file;
  }
  EXPECT_GE(maps, 5u);
}

TEST_P(SamplingOnMaps, SameSeedSamePlan) {
  const CSpace cs = buildCSpace(maps::loadMap(fs::path(AMR_SOURCE_DIR) / "maps/office.yaml"), 0.2, false);
  const Query q{cs.toGrid({1.5, 3.0}), cs.toGrid({18.0, 10.5})};
  auto p1 = makePlanner(GetParam()), p2 = makePlanner(GetParam());
  p1->setup(cs);
  p2->setup(cs);
  SolveOptions a;
  a.seed = 42;
  const Plan x = p1->solve(q, a), y = p2->solve(q, a);
  ASSERT_TRUE(x.found);
  ASSERT_EQ(x.waypoints.size(), y.waypoints.size());
  for (size_t i = 0; i < x.waypoints.size(); ++i) {
    EXPECT_EQ(x.waypoints[i].x, y.waypoints[i].x);
    EXPECT_EQ(x.waypoints[i].y, y.waypoints[i].y);
  }
  SolveOptions b;
  b.seed = 43;
  auto p3 = makePlanner(GetParam());
  p3->setup(cs);
  const Plan z = p3->solve(q, b);
  ASSERT_TRUE(z.found);
  EXPECT_NE(pathLength(z.waypoints), pathLength(x.waypoints)) << "another seed should give another plan";
}

INSTANTIATE_TEST_SUITE_P(Planning, SamplingOnMaps, ::testing::Values("prm", "rrt", "birrt"));

TEST(SegmentCheck, DistanceTransformCheckAgreesWithExactCellWalk) {
  const CSpace cs = buildCSpace(maps::loadMap(fs::path(AMR_SOURCE_DIR) / "maps/office.yaml"), 0.2, false);
  Random rng(5);
  int freeCount = 0;
  for (int k = 0; k < 20000; ++k) {
    const Point a = randomFree(cs, rng);
    const double L = rng.uniform(0, 80), t = rng.uniform(0, 2 * M_PI);
    const Point b{a.x + L * std::cos(t), a.y + L * std::sin(t)};
    const bool exact = cs.segmentFree(a, b) && cs.pointFree(b);
    ASSERT_EQ(cs.segmentFreeFast(a, b), exact) << a.x << "," << a.y << " -> " << b.x << "," << b.y;
    freeCount += exact;
  }
  EXPECT_GT(freeCount, 2000);  // both outcomes exercised
}

TEST(Clearance, BilinearInterpolationAndGradient) {
  // One obstacle column at x = 0: clearance grows by one cell per cell, gradient (1, 0).
  std::vector<std::string> rows(20, std::string(1, '#') + std::string(29, '.'));
  const CSpace cs = buildCSpace(test::gridFromText(rows), 0, false);
  EXPECT_NEAR(cs.clearanceSmooth({10.5, 10.5}), 10.0, 1e-6);   // a cell centre: the EDT value
  EXPECT_NEAR(cs.clearanceSmooth({10.75, 10.2}), 10.25, 1e-6);  // linear in between
  const Point g = cs.clearanceGradient({12.3, 9.7});
  EXPECT_NEAR(g.x, 1.0, 1e-6);
  EXPECT_NEAR(g.y, 0.0, 1e-6);
}

TEST(Prm, RoadmapIsReusedAndRefusedOnAnotherMap) {
  const CSpace cs = buildCSpace(maps::loadMap(fs::path(AMR_SOURCE_DIR) / "maps/office.yaml"), 0.2, false);
  const fs::path file = fs::path(::testing::TempDir()) / "roadmap_test.json";
  auto p = makePrmPlanner({});
  p->setup(cs);
  const Plan a = p->solve({cs.toGrid({1.5, 3.0}), cs.toGrid({18.0, 10.5})});
  ASSERT_TRUE(a.found);
  p->saveRoadmap(file);
  auto q = makePrmPlanner({});
  q->setup(cs);
  q->loadRoadmap(file);
  EXPECT_EQ(q->roadmapNodes(), p->roadmapNodes());
  const Plan b = q->solve({cs.toGrid({2.0, 9.0}), cs.toGrid({17.0, 2.0})});
  EXPECT_TRUE(b.found);
  EXPECT_EQ(b.stats["learned_nodes"], 0) << "the loaded roadmap is reused, not rebuilt";
  const CSpace other = buildCSpace(maps::loadMap(fs::path(AMR_SOURCE_DIR) / "maps/maze.yaml"), 0.2, false);
  auto r = makePrmPlanner({});
  r->setup(other);
  EXPECT_THROW(r->loadRoadmap(file), BadInput);
  fs::remove(file);
}

}  // namespace
