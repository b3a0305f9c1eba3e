// Potential fields: the force is minus the gradient of the potential (each attractive form), plain apf is
// caught in the U trap's local minimum (its position inside the U), apf-bestfirst / navfn / vortex reach the
// goal collision-free, and the navigation function has no local minimum but the goal.
#include <gtest/gtest.h>

#include "amr/core/random.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/planning/astar.hpp"
#include "amr/planning/potential_field.hpp"
#include "test_util.hpp"

using namespace amr;
using namespace amr::planning;
namespace fs = std::filesystem;

namespace {

CSpace mapCs(const char* name, double radius = 0) {
  return buildCSpace(maps::loadMap(fs::path(AMR_SOURCE_DIR) / "maps" / name), radius, false);
}

TEST(PotentialField, ForceIsMinusTheGradientOfThePotential) {
  const CSpace cs = mapCs("u_trap.yaml");
  const Point goal = cs.toGrid({10.5, 5.0});
  const ObstacleComponents obs(cs, PotentialOptions{}.eta0);
  Random rng(3);
  for (int a = 0; a < 3; ++a) {
    PotentialOptions o;
    o.attractive = Attractive(a);
    int checked = 0;
    for (int k = 0; k < 400 && checked < 60; ++k) {
      const Point p{rng.uniform(0, cs.width), rng.uniform(0, cs.height)};
      const double e = cs.clearanceSmooth(p) * cs.resolution;
      if (!cs.pointFree(p) || e < 0.2) continue;
      // Central differences of the potential (per metre); skip points near the EDT's ridges (gradient kinks).
      const double h = 0.05;  // cells
      const double ux = (potentialValue(cs, obs, o, {p.x + h, p.y}, goal) - potentialValue(cs, obs, o, {p.x - h, p.y}, goal)) /
                        (2 * h * cs.resolution);
      const double uy = (potentialValue(cs, obs, o, {p.x, p.y + h}, goal) - potentialValue(cs, obs, o, {p.x, p.y - h}, goal)) /
                        (2 * h * cs.resolution);
      const Point f = potentialForce(cs, obs, o, p, goal);
      const double scale = std::max(1.0, std::hypot(f.x, f.y));
      const Point gr = cs.clearanceGradient(p);
      if (std::abs(std::hypot(gr.x, gr.y) - 1) > 0.05) continue;  // near a ridge of the distance transform
      EXPECT_NEAR(f.x, -ux, 0.05 * scale) << "attractive " << a << " at " << p.x << "," << p.y;
      EXPECT_NEAR(f.y, -uy, 0.05 * scale) << "attractive " << a << " at " << p.x << "," << p.y;
      ++checked;
    }
    EXPECT_GE(checked, 30);
  }
  // Combined: continuous at rho (k_b = rho k_a), paraboloid inside, cone beyond.
  PotentialOptions o;
  o.kRep = 0;
  const double r = o.rho / cs.resolution;
  const Point in = potentialForce(cs, obs, o, {goal.x - r + 1e-6, goal.y}, goal);
  const Point out = potentialForce(cs, obs, o, {goal.x - r - 1e-6, goal.y}, goal);
  EXPECT_NEAR(in.x, out.x, 1e-6);
  EXPECT_NEAR(potentialForce(cs, obs, o, {goal.x - 3 * r, goal.y}, goal).x, o.rho * o.kAtt, 1e-9);      // cone: |F| = k_b
  EXPECT_NEAR(potentialForce(cs, obs, o, {goal.x - 0.5 * r, goal.y}, goal).x, 0.5 * o.rho * o.kAtt, 1e-9);  // k_a rho
}

// Two square obstacles with a 0.6 m gap: both repel a point in the gap (the sum over obstacle components), with
// the analytic clearances of the cell centres; with a 0.35 m robot their C-obstacles merge into one component.
TEST(PotentialField, RepulsionSumsTheObstacleComponentsWithinEta0) {
  std::vector<std::string> rows(30, std::string(40, '.'));
  for (int y = 12; y <= 15; ++y)
    for (int x = 12; x <= 16; ++x) rows[size_t(y)][size_t(x)] = rows[size_t(y)][size_t(x + 11)] = '#';
  const maps::OccupancyGrid grid = test::gridFromText(rows, 0.1);  // blocks: columns 12-16 and 23-27, rows 14-17
  const CSpace cs = buildCSpace(grid, 0, false);
  PotentialOptions o;
  o.eta0 = 0.8;
  o.kRep = 0.05;
  o.goalFade = 0;  // Khatib's field: evaluated at the goal itself below
  const ObstacleComponents obs(cs, o.eta0);
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_EQ(obs.labelAt(12, 14), obs.labelAt(16, 17));
  EXPECT_NE(obs.labelAt(12, 14), obs.labelAt(23, 14));
  EXPECT_EQ(obs.labelAt(20, 15), -1);
  // U_r and F_r of one obstacle at clearance e (m) along +x (force sign s).
  auto u1 = [&](double e) { return o.kRep / o.gamma * std::pow(1 / e - 1 / o.eta0, o.gamma); };
  auto f1 = [&](double e) { return o.kRep * std::pow(1 / e - 1 / o.eta0, o.gamma - 1) / (e * e); };
  o.kAtt = 0;  // repulsion only
  for (const double x : {20.0, 19.0, 18.3, 21.6}) {
    const Point p{x, 16.0};
    const double ea = (x - 16.5) * 0.1, eb = (23.5 - x) * 0.1;  // to the facing cell centres of each block
    EXPECT_NEAR(potentialValue(cs, obs, o, p, p), u1(ea) + u1(eb), 1e-9) << x;
    const Point f = potentialForce(cs, obs, o, p, p);
    EXPECT_NEAR(f.x, f1(ea) - f1(eb), 1e-6) << x;
    EXPECT_NEAR(f.y, 0, 1e-9) << x;
    // The nearest obstacle alone would miss the other's share.
    EXPECT_GT(potentialValue(cs, obs, o, p, p), u1(std::min(ea, eb)) + 1e-6) << x;
  }
  EXPECT_NEAR(potentialForce(cs, obs, o, {20, 16}, {20, 16}).x, 0, 1e-9);  // the midpoint: the two cancel
  // A robot of 0.35 m: the C-obstacles (grown by 3.5 cells) close the 6-cell gap and form one component.
  const CSpace big = buildCSpace(grid, 0.35, false);
  EXPECT_EQ(ObstacleComponents(big, o.eta0).size(), 1u);
}

// A goal 0.35 m from a wall with a 0.3 m robot (clearance 0.05 m there): Khatib's repulsion holds the robot
// 0.37 m off the goal, beyond the 0.3 m tolerance; with the repulsion fading near the goal (Ge & Cui) the goal is
// the global minimum and plain gradient descent reaches it.
TEST(PotentialField, AGoalNearAWallIsReachedWhenTheRepulsionFadesThere) {
  std::vector<std::string> rows(40, std::string(60, '.'));
  for (auto& r : rows) r[50] = r[51] = '#';  // a wall at x = 5.0 .. 5.2 m
  const maps::OccupancyGrid grid = test::gridFromText(rows, 0.1);
  const CSpace cs = buildCSpace(grid, 0.3, false);
  const Query q{cs.toGrid({1.5, 2.0}), cs.toGrid({4.65, 2.0})};
  PotentialOptions o;
  o.goalFade = 0;
  auto khatib = makePotentialFieldPlanner(FieldMethod::Gradient, o);
  khatib->setup(cs);
  const Plan stuck = khatib->solve(q);
  ASSERT_FALSE(stuck.found);
  EXPECT_TRUE(stuck.stats["local_minimum"].get<bool>());
  const double x = stuck.stats["local_minimum_at"][0];
  EXPECT_NEAR(4.65 - x, 0.37, 0.05);
  auto faded = makePlanner("apf");
  faded->setup(cs);
  const Plan p = faded->solve(q);
  ASSERT_TRUE(p.found) << p.reason;
  EXPECT_EQ(firstCollision(cs, p.waypoints), -1);
}

TEST(PotentialField, PlainApfIsCaughtInTheUTrapTheOthersReachTheGoal) {
  const CSpace cs = mapCs("u_trap.yaml");
  const Query q{cs.toGrid({5.5, 5.0}), cs.toGrid({10.5, 5.0})};
  {
    auto apf = makePlanner("apf");
    apf->setup(cs);
    const Plan p = apf->solve(q);
    ASSERT_FALSE(p.found);
    EXPECT_TRUE(p.stats["local_minimum"].get<bool>());
    const double x = p.stats["local_minimum_at"][0], y = p.stats["local_minimum_at"][1];
    // Inside the U (arms y 2.5-3.0 and 7.0-7.5, base x 7.0-7.45), in front of the base.
    EXPECT_GT(x, 5.5);
    EXPECT_LT(x, 7.0);
    EXPECT_NEAR(y, 5.0, 1.0);
    EXPECT_NE(p.reason.find("local minimum"), std::string::npos);
  }
  for (const char* m : {"apf-bestfirst", "navfn", "vortex"}) {
    auto pl = makePlanner(m);
    pl->setup(cs);
    const Plan p = pl->solve(q);
    ASSERT_TRUE(p.found) << m << ": " << p.reason;
    EXPECT_EQ(firstCollision(cs, p.waypoints), -1) << m;
    EXPECT_NEAR(dist(p.waypoints.back(), q.goal), 0, 1e-12) << m;
    EXPECT_NEAR(dist(p.waypoints.front(), q.start), 0, 1e-12) << m;
  }
}

TEST(PotentialField, NavigationFunctionHasNoLocalMinimumButTheGoal) {
  for (const char* name : {"u_trap.yaml", "maze.yaml", "office.yaml"}) {
    const CSpace cs = mapCs(name, 0.1);
    const Point goal = cs.toGrid({cs.width * cs.resolution * 0.8, cs.height * cs.resolution * 0.5});
    int g = int(cs.idx(int(goal.x), int(goal.y)));
    while (!cs.freeMask[size_t(g)]) ++g;  // a free goal cell
    const std::vector<double> nf = navigationFunction(cs, g);
    size_t reachable = 0;
    for (int v = 0; v < int(nf.size()); ++v) {
      if (!std::isfinite(nf[size_t(v)]) || v == g) continue;
      ++reachable;
      bool lower = false;
      forEachGridMove(cs, v, [&](int w, double, int) { lower = lower || nf[size_t(w)] < nf[size_t(v)]; });
      ASSERT_TRUE(lower) << name << ": local minimum at cell " << v % cs.width << "," << v / cs.width;
    }
    EXPECT_GT(reachable, 1000u) << name;
  }
}

}  // namespace
