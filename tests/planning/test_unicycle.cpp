// rrt-unicycle: the returned controls, re-integrated from the start pose with the unicycle model, drive
// through the returned waypoints, stay collision-free and end inside the goal pose tolerance; omega_bar = 0
// is refused.
#include <gtest/gtest.h>

#include "amr/core/error.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/planning/rrt_unicycle.hpp"

using namespace amr;
using namespace amr::planning;
namespace fs = std::filesystem;

namespace {

TEST(RrtUnicycle, ReintegratedControlsReachTheGoalTolerance) {
  const CSpace cs = buildCSpace(maps::loadMap(fs::path(AMR_SOURCE_DIR) / "maps/office.yaml"), 0.2, false);
  UnicycleOptions o;
  o.headingTolerance = 0.5;
  auto p = makeUnicycleRrtPlanner(o);
  p->setup(cs);
  const std::vector<std::array<double, 6>> queries = {
      {1.5, 3.0, 0.0, 18.0, 10.5, 1.57}, {2.0, 9.0, -1.57, 17.0, 2.0, 0.0}, {10.0, 6.0, 3.14, 4.0, 2.0, -1.57}};
  int k = 0;
  for (const auto& qq : queries) {
    const Query q{cs.toGrid({qq[0], qq[1]}), cs.toGrid({qq[3], qq[4]}), qq[2], qq[5]};
    SolveOptions so;
    so.seed = uint64_t(++k);
    const Plan plan = p->solve(q, so);
    ASSERT_TRUE(plan.found) << plan.reason;
    ASSERT_FALSE(plan.controls.empty());
    ASSERT_EQ(plan.waypoints.size(), 8 * plan.controls.size() + 1);
    // Re-integrate: Euler with 1000 sub-steps per primitive (independent of the closed form).
    double x = q.start.x, y = q.start.y, th = q.startHeading;
    for (size_t i = 0; i < plan.controls.size(); ++i) {
      const Control& u = plan.controls[i];
      EXPECT_NEAR(u.v, o.speed / cs.resolution, 1e-12);
      EXPECT_NEAR(u.duration, o.duration, 1e-12);
      EXPECT_TRUE(u.omega == 0 || std::abs(std::abs(u.omega) - o.turnRate) < 1e-12) << "not a primitive";
      const int n = 1000;
      const double dt = u.duration / n;
      for (int s = 0; s < n; ++s) {
        // midpoint rule: exact to O(dt^2)
        const double tm = th + 0.5 * u.omega * dt;
        x += u.v * dt * std::cos(tm);
        y += u.v * dt * std::sin(tm);
        th += u.omega * dt;
        ASSERT_TRUE(cs.pointFree({x, y})) << "the driven arc leaves C_free";
      }
      EXPECT_NEAR(x, plan.waypoints[8 * (i + 1)].x, 1e-4);  // cells (5 um): the integrator error over the path
      EXPECT_NEAR(y, plan.waypoints[8 * (i + 1)].y, 1e-4);
    }
    EXPECT_EQ(firstCollision(cs, plan.waypoints), -1);
    EXPECT_LE(dist({x, y}, q.goal) * cs.resolution, o.goalTolerance + 1e-6);
    EXPECT_LE(std::abs(std::remainder(th - q.goalHeading, 2 * M_PI)), o.headingTolerance + 1e-6);
  }
}

TEST(RrtUnicycle, PrimitivesThatCannotTurnAreBadInput) {
  UnicycleOptions o;
  o.turnRate = 0;
  EXPECT_THROW(makeUnicycleRrtPlanner(o), BadInput);
}

}  // namespace
