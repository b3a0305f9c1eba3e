// IS-MPC (Scianca et al. 2020): bounded CoM over a 20-step walk and after a push, ZMP inside the support
// polygon, LIP in the log; the plain MPC (no stability constraint) diverges.
#include <gtest/gtest.h>

#include "amr/humanoid/footstep_planner.hpp"
#include "amr/humanoid/gait.hpp"
#include "amr/humanoid/gait_output.hpp"
#include "amr_test_util.hpp"
#include "gait_test_util.hpp"

using namespace amr;
using namespace amr::humanoid;

namespace {
GaitParams params() {
  GaitParams p;
  p.comHeight = 0.78;
  return p;
}
GaitOptions ismpc(double horizon = 1.0) {
  GaitOptions o;
  o.method = "ismpc";
  o.dt = 0.01;
  o.horizon = horizon;
  return o;
}
}  // namespace

TEST(IsMpc, TwentyStepsBoundedInsideThePolygon) {
  const FootstepPlan plan = planToGoal({0, 0, 0}, {3.8, 0, 0}, params());
  ASSERT_EQ(plan.stepCount(), 20u);
  const GaitResult r = runGait(plan, ismpc());
  const auto m = gaitMetrics(plan, r);
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(r.infeasibleSteps, 0);
  EXPECT_GE(m["min_zmp_margin_m"].get<double>(), 0.0);
  EXPECT_LT(m["max_com_xu_dist_m"].get<double>(), 0.15);
  EXPECT_NEAR(r.samples.back().c.x(), 3.8, 0.01);
  EXPECT_NEAR(r.samples.back().c.y(), 0.0, 0.01);
  const auto dir = test::tempDir("ismpc_lip");
  writeStepsCsv(plan, r, dir / "steps.csv");
  auto cols = test::readCsvColumns((dir / "steps.csv").string());
  const double w2 = plan.params().omega() * plan.params().omega();
  // Piecewise-linear ZMP: the matched second difference is exact up to O(dt^4) terms (~1e-5 m here).
  EXPECT_LT(test::lipResidual(cols["t"], cols["com_x"], cols["zmp_x"], w2), 1e-4);
  EXPECT_LT(test::lipResidual(cols["t"], cols["com_y"], cols["zmp_y"], w2), 1e-4);
}

TEST(IsMpc, RecoversFromAPush) {
  const FootstepPlan plan = planToGoal({0, 0, 0}, {3.8, 0, 0}, params());
  GaitOptions o = ismpc();
  o.push = Push{5.0, 0.1, 0.1};
  const GaitResult r = runGait(plan, o);
  const auto m = gaitMetrics(plan, r);
  EXPECT_FALSE(r.diverged);
  EXPECT_GE(m["min_zmp_margin_m"].get<double>(), 0.0);
  EXPECT_LT(m["max_com_xu_dist_m"].get<double>(), 0.15);
  EXPECT_NEAR(r.samples.back().c.x(), 3.8, 0.02);
  EXPECT_NEAR(r.samples.back().c.y(), 0.0, 0.02);
}

TEST(IsMpc, WithoutTheStabilityConstraintTheCoMDiverges) {
  const FootstepPlan plan = planToGoal({0, 0, 0}, {3.8, 0, 0}, params());
  GaitOptions o = ismpc();
  o.stability = false;
  const GaitResult r = runGait(plan, o);
  EXPECT_TRUE(r.diverged);
}

TEST(IsMpc, TurningWalkInsideThePolygon) {
  const FootstepPlan plan = planToGoal({0, 0, 0}, {1.5, 1.0, kPi / 2}, params());
  const GaitResult r = runGait(plan, ismpc());
  EXPECT_FALSE(r.diverged);
  EXPECT_GE(gaitMetrics(plan, r)["min_zmp_margin_m"].get<double>(), 0.0);
}
