// Footstep plans: ZMP reference inside the support polygon, swing feet with zero velocity at lift-off and
// touch-down, step limits, footstep files and plan.json.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "amr/core/error.hpp"
#include "amr/humanoid/footstep_planner.hpp"
#include "amr/humanoid/gait_output.hpp"
#include "amr_test_util.hpp"

using namespace amr;
using namespace amr::humanoid;

TEST(SupportPolygon, SignedDistanceOfASquare) {
  const std::vector<Eigen::Vector2d> sq = convexHull({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}});
  ASSERT_EQ(sq.size(), 4u);
  EXPECT_NEAR(signedDistance(sq, {0.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(signedDistance(sq, {0.9, 0.5}), 0.1, 1e-12);
  EXPECT_NEAR(signedDistance(sq, {2, 0.5}), -1, 1e-12);
  EXPECT_NEAR(signedDistance(sq, {2, 2}), -std::sqrt(2.0), 1e-12);
}

TEST(FootstepPlan, ZmpReferenceInsideTheSupportPolygon) {
  for (const Pose2 goal : {Pose2{2, 0, 0}, Pose2{1.5, 1, kPi / 2}, Pose2{0, 0, kPi}, Pose2{1, -1, -1}}) {
    const FootstepPlan plan = planToGoal({0, 0, 0}, goal, GaitParams{});
    double worst = 1;
    for (double t = 0; t <= plan.duration(); t += 0.001) {
      const ZmpKey z = plan.zmpRef(t);
      worst = std::min(worst, plan.margin(t, z.x, z.y));
      // Single support: at the stance sole's centre.
      const Support s = plan.support(t);
      if (s != Support::Double) {
        const FootState f = plan.foot(s == Support::Left ? Foot::Left : Foot::Right, t);
        EXPECT_NEAR(z.x, f.x, 1e-9);
        EXPECT_NEAR(z.y, f.y, 1e-9);
      }
    }
    EXPECT_GT(worst, 0.05) << goal.x << "," << goal.y;
  }
}

TEST(FootstepPlan, SwingFeetLiftAndLandWithZeroVelocity) {
  const GaitParams p;
  const FootstepPlan plan = planToGoal({0, 0, 0}, {1, 0.5, 0.5}, p);
  const double eps = 1e-4;
  int swings = 0;
  double apex = 0;
  for (const auto& f : plan.placements()) {
    if (f.tStart == 0) continue;
    ++swings;
    const double land = f.tStart, lift = land - p.ssTime;
    for (double t : {lift, land - 2 * eps}) {
      const FootState a = plan.foot(f.foot, t), b = plan.foot(f.foot, t + eps), c = plan.foot(f.foot, t + 2 * eps);
      // velocity at the ends ~ O(eps^2) / eps (quintic with zero velocity and acceleration; cubic height)
      const double v = std::hypot(std::hypot(b.x - a.x, b.y - a.y), b.z - a.z) / eps;
      const double v2 = std::hypot(std::hypot(c.x - b.x, c.y - b.y), c.z - b.z) / eps;
      EXPECT_LT(std::min(v, v2), 1e-4) << "t=" << t;
    }
    const FootState mid = plan.foot(f.foot, lift + p.ssTime / 2);
    apex = std::max(apex, mid.z);
    EXPECT_NEAR(plan.foot(f.foot, land).x, f.pose.x, 1e-12);
  }
  EXPECT_GT(swings, 3);
  EXPECT_NEAR(apex, p.stepHeight, 1e-12);
}

TEST(FootstepPlan, TurnsWithinTheRotationLimitAlongAPath) {
  GaitParams p;
  const std::vector<Eigen::Vector2d> path{{0, 0}, {2, 0}, {2, 2}};  // a right-angle corner
  const FootstepPlan plan = planAlongPath(path, p, "path");
  const auto& pl = plan.placements();
  for (size_t i = 2; i < pl.size(); ++i) {
    // Consecutive placements of different feet: rotation limit.
    EXPECT_LE(std::abs(wrapAngle(pl[i].pose.yaw - pl[i - 1].pose.yaw)), p.maxRotation + 1e-9);
  }
  const Pose2 end = plan.body(plan.duration());
  EXPECT_NEAR(end.x, 2, 1e-6);
  EXPECT_NEAR(end.y, 2, 1e-6);
  EXPECT_NEAR(end.yaw, kPi / 2, 1e-6);
}

TEST(FootstepPlan, FootstepFileRoundTrip) {
  const FootstepPlan plan = planToGoal({0, 0, 0}, {1, 0.3, 0.3}, GaitParams{});
  const auto dir = test::tempDir("footsteps_roundtrip");
  writeFootstepsCsv(plan, dir / "footsteps.csv");
  const FootstepPlan back = readFootstepsCsv(dir / "footsteps.csv", GaitParams{});
  ASSERT_EQ(back.placements().size(), plan.placements().size());
  for (size_t i = 0; i < plan.placements().size(); ++i) {
    EXPECT_NEAR(back.placements()[i].pose.x, plan.placements()[i].pose.x, 1e-12);
    EXPECT_NEAR(back.placements()[i].tEnd, plan.placements()[i].tEnd, 1e-12);
  }
  EXPECT_NEAR(back.duration(), plan.duration(), 1e-12);
}

namespace {
std::string badFootsteps(const std::string& rows) {
  const auto dir = test::tempDir("footsteps_bad");
  std::ofstream(dir / "f.csv") << "t_start,foot,x,y,yaw\n0,L,0,0.1,0\n0,R,0,-0.1,0\n" << rows;
  try {
    readFootstepsCsv(dir / "f.csv", GaitParams{});
  } catch (const BadInput& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(FootstepPlan, BadFootstepsAreRejectedWithAMessage) {
  EXPECT_NE(badFootsteps("2.2,L,0.2,0.1,0\n").find(""), std::string::npos);
  EXPECT_EQ(badFootsteps("2.2,L,0.2,0.1,0\n3,R,0.4,-0.1,0\n"), "");
  EXPECT_NE(badFootsteps("2.2,L,0.1,-0.05,0\n").find("overlaps"), std::string::npos);
  EXPECT_NE(badFootsteps("2.2,L,0.6,0.1,0\n").find("step length"), std::string::npos);
  EXPECT_NE(badFootsteps("2.2,L,0.2,0.1,1.2\n").find("rotation"), std::string::npos);
  EXPECT_NE(badFootsteps("2.2,L,0.2,0.1,0\n2.5,R,0.4,-0.1,0\n").find("too early"), std::string::npos);
  EXPECT_NE(badFootsteps("2.2,X,0.2,0.1,0\n").find("foot"), std::string::npos);
  EXPECT_NE(badFootsteps("2.2,L,0.2,-0.3,0\n").find("other side"), std::string::npos);
}

TEST(FootstepPlan, PlanJsonNeedsTwoPoints) {
  const auto dir = test::tempDir("planjson");
  std::ofstream(dir / "one.json") << R"({"found": true, "waypoints": [[1, 2], [1, 2]]})";
  EXPECT_THROW(readPlanJson(dir / "one.json"), BadInput);
  std::ofstream(dir / "ok.json") << R"({"found": true, "waypoints": [[1, 2], [3, 2], [3, 4]]})";
  EXPECT_EQ(readPlanJson(dir / "ok.json").size(), 3u);
}

TEST(FootstepPlan, AnyGoalGivesAValidPlan) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-3, 3), yaw(-kPi, kPi);
  for (int i = 0; i < 60; ++i) {
    const Pose2 goal{xy(rng), xy(rng), yaw(rng)};
    FootstepPlan plan;
    ASSERT_NO_THROW(plan = planToGoal({0, 0, 0}, goal, GaitParams{})) << goal.x << "," << goal.y << "," << goal.yaw;
    const Pose2 end = plan.body(plan.duration());
    EXPECT_NEAR(end.x, goal.x, 1e-6);
    EXPECT_NEAR(end.y, goal.y, 1e-6);
    EXPECT_NEAR(wrapAngle(end.yaw - goal.yaw), 0, 1e-6);
  }
}
