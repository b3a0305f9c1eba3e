// Every planner on the Moving AI arena (all 130 problems) and on ROS occupancy maps with a 0.2 m robot:
// found when solvable, every segment collision-free in C-space, lengths consistent with the A* optimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <random>

#include "amr/maps/map_io.hpp"
#include "amr/planning/astar.hpp"
#include "amr/planning/movingai.hpp"
#include "test_util.hpp"

using namespace amr;
using namespace amr::planning;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

class ArenaAll : public ::testing::TestWithParam<std::string> {};

TEST_P(ArenaAll, SolvesEveryProblemCollisionFree) {
  const auto scen = test::dataset("movingai-grid-benchmarks/arena.map.scen");
  const auto mapFile = test::dataset("movingai-grid-benchmarks/arena.map");
  if (!std::filesystem::exists(scen) || !std::filesystem::exists(mapFile))
    GTEST_SKIP() << "dataset movingai-grid-benchmarks not found at " << scen.parent_path();
  const CSpace cs = buildCSpace(maps::loadMap(mapFile), 0, false);
  auto planner = makePlanner(GetParam());
  planner->setup(cs);
  std::vector<double> ratios;
  for (const auto& p : readScen(scen)) {
    const Query q{movingAiCellCentre(p.sx, p.sy, p.mapHeight), movingAiCellCentre(p.gx, p.gy, p.mapHeight)};
    const Plan plan = planner->solve(q);
    ASSERT_TRUE(plan.found) << GetParam() << " problem " << p.id << ": " << plan.reason;
    ASSERT_EQ(firstCollision(cs, plan.waypoints), -1) << GetParam() << " problem " << p.id;
    EXPECT_NEAR(dist(plan.waypoints.front(), q.start), 0, 1e-12);
    EXPECT_NEAR(dist(plan.waypoints.back(), q.goal), 0, 1e-12);
    const double L = pathLength(plan.waypoints);
    // Any-angle paths beat the 8-connected optimum by about the octile/Euclid factor (~0.924); the shortest paths
    // through a decomposition's channels (funnel) need not pass through cell centres and beat it by a little
    // more (trapezoid 0.915 on problem 74; tb3_sandbox below 0.898). Collisions are checked above.
    EXPECT_GE(L, p.optimal * 0.85 - 1e-9) << GetParam() << " problem " << p.id;
    ratios.push_back(L / p.optimal);
  }
  const double med = median(ratios);
  std::cout << GetParam() << ": median length ratio to the optimum " << med << "\n";
  EXPECT_LT(med, 2.0);
}

INSTANTIATE_TEST_SUITE_P(Planning, ArenaAll,
                         ::testing::Values("astar", "retraction", "retraction-exact", "trapezoid", "quadtree"),
                         [](const auto& info) {
                           std::string s = info.param;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

struct RosCase {
  std::string map;
  std::string method;
};

class RosMaps : public ::testing::TestWithParam<RosCase> {};

TEST_P(RosMaps, SeededQueriesRadius02) {
  const auto yaml = test::dataset("ros-occupancy-maps/" + GetParam().map);
  if (!std::filesystem::exists(yaml)) GTEST_SKIP() << "dataset ros-occupancy-maps not found at " << yaml;
  const CSpace cs = buildCSpace(maps::loadMap(yaml), 0.2, false);
  auto planner = makePlanner(GetParam().method);
  planner->setup(cs);
  std::vector<size_t> freeCells;
  for (size_t i = 0; i < cs.freeMask.size(); ++i)
    if (cs.freeMask[i]) freeCells.push_back(i);
  ASSERT_FALSE(freeCells.empty());
  std::mt19937 rng(42);
  std::uniform_int_distribution<size_t> pick(0, freeCells.size() - 1);
  int solvable = 0, unsolvable = 0;
  std::vector<double> ratios;
  for (int k = 0; k < 12; ++k) {
    const size_t a = freeCells[pick(rng)], b = freeCells[pick(rng)];
    const int ac = int(a % size_t(cs.width)), ar = int(a / size_t(cs.width));
    const int bc = int(b % size_t(cs.width)), br = int(b / size_t(cs.width));
    const GridPath ref = astarGrid(cs, ac, ar, bc, br);
    const Plan plan = planner->solve({{ac + 0.5, ar + 0.5}, {bc + 0.5, br + 0.5}});
    if (!ref.found) {
      ++unsolvable;
      EXPECT_FALSE(plan.found) << GetParam().method << " found a path where A* proves there is none";
      continue;
    }
    ++solvable;
    ASSERT_TRUE(plan.found) << GetParam().method << " query " << k << ": " << plan.reason;
    ASSERT_EQ(firstCollision(cs, plan.waypoints), -1) << GetParam().method << " query " << k;
    const double L = pathLength(plan.waypoints);
    EXPECT_GE(L, ref.cost * 0.85 - 1e-9);  // as in ArenaAll: channel paths beat the 8-connected optimum a little
    if (ref.cost > 0) ratios.push_back(L / ref.cost);
  }
  std::cout << GetParam().map << " " << GetParam().method << ": " << solvable << " solvable, " << unsolvable
            << " unsolvable, median ratio " << median(ratios) << "\n";
  EXPECT_GT(solvable, 0);
}

std::vector<RosCase> rosCases() {
  std::vector<RosCase> v;
  for (const char* m : {"tb3_sandbox.yaml", "depot.yaml", "warehouse.yaml"})
    for (const char* p : {"retraction", "retraction-exact", "trapezoid", "quadtree"}) v.push_back({m, p});
  return v;
}

INSTANTIATE_TEST_SUITE_P(Planning, RosMaps, ::testing::ValuesIn(rosCases()), [](const auto& info) {
  std::string s = info.param.map.substr(0, info.param.map.find('.')) + "_" + info.param.method;
  std::replace(s.begin(), s.end(), '-', '_');
  return s;
});

// The bundled maps' queries (maps/queries.csv), 0.1 m robot: every method finds a collision-free path.
// (The U trap once broke trapezoid: two portals on one side of a cell were joined along its border.)
TEST(Planning, BundledMapQueriesEveryMethod) {
  const std::filesystem::path dir = std::filesystem::path(AMR_SOURCE_DIR) / "maps";
  std::ifstream in(dir / "queries.csv");
  std::string line;
  std::getline(in, line);  // header
  int queries = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string name, v;
    std::getline(ss, name, ',');
    double q[4];
    for (double& x : q) {
      std::getline(ss, v, ',');
      x = std::stod(v);
    }
    const CSpace cs = buildCSpace(maps::loadMap(dir / (name + ".yaml")), 0.1, false);
    const Query query{cs.toGrid({q[0], q[1]}), cs.toGrid({q[2], q[3]})};
    const double optimum = astarGrid(cs, int(query.start.x), int(query.start.y), int(query.goal.x),
                                     int(query.goal.y)).cost;
    for (const char* method : {"astar", "retraction", "retraction-exact", "trapezoid", "quadtree"}) {
      auto planner = makePlanner(method);
      planner->setup(cs);
      const Plan plan = planner->solve(query);
      ASSERT_TRUE(plan.found) << name << " " << method << ": " << plan.reason;
      EXPECT_EQ(firstCollision(cs, plan.waypoints), -1) << name << " " << method;
      EXPECT_GE(pathLength(plan.waypoints), optimum * 0.92) << name << " " << method;
    }
    ++queries;
  }
  EXPECT_EQ(queries, 5);
}

}  // namespace

TEST(Planning, EveryMethodReportsNoPathAcrossComponents) {
  const auto grid = test::gridFromText({
      "..........#.........",
      "..........#.........",
      "..........#.........",
      "..........#.........",
  });
  const CSpace cs = buildCSpace(grid, 0, false);
  for (const auto& m : plannerNames()) {
    auto p = makePlanner(m);
    p->setup(cs);
    const Plan plan = p->solve({{1.5, 1.5}, {18.5, 2.5}});
    EXPECT_FALSE(plan.found) << m;
    EXPECT_FALSE(plan.reason.empty()) << m;
    const Plan ok = p->solve({{1.5, 1.5}, {8.5, 3.5}});
    if (m == "apf" || m == "vortex") continue;  // incomplete: may stop in a local minimum (tests/test_potential)
    EXPECT_TRUE(ok.found) << m << ": " << ok.reason;
    EXPECT_EQ(firstCollision(cs, ok.waypoints), -1) << m;
  }
}

TEST(Planning, UnknownCellsAreObstaclesUnlessFree) {
  const auto grid = test::gridFromText({
      ".....?.....",
      ".....?.....",
      ".....?.....",
  });
  const CSpace occ = buildCSpace(grid, 0, false), fre = buildCSpace(grid, 0, true);
  EXPECT_FALSE(occ.isFree(5, 1));
  EXPECT_TRUE(fre.isFree(5, 1));
  EXPECT_FALSE(astarGrid(occ, 0, 1, 10, 1).found);
  const GridPath p = astarGrid(fre, 0, 1, 10, 1);
  ASSERT_TRUE(p.found);
  EXPECT_DOUBLE_EQ(p.cost, 10.0);
  // Robot radius: with r = 1 cell the cells next to the unknown column are blocked too.
  const CSpace big = buildCSpace(grid, 1.0, false);
  EXPECT_FALSE(big.isFree(4, 1));
  EXPECT_FALSE(big.isFree(6, 1));
  EXPECT_TRUE(big.isFree(3, 1));
}
