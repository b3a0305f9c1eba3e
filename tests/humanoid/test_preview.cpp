// Preview control (Kajita 2003): golden gains, and walks whose ZMP stays in the support polygon, tracks the
// reference and satisfies the LIP equation in the log.
#include <gtest/gtest.h>

#include <cmath>

#include "amr/core/error.hpp"
#include "amr/humanoid/footstep_planner.hpp"
#include "amr/humanoid/gait.hpp"
#include "amr/humanoid/gait_output.hpp"
#include "amr_test_util.hpp"
#include "gait_test_util.hpp"

using namespace amr;
using namespace amr::humanoid;

namespace {
void expectRel(double got, double want, double rel = 1e-3) { EXPECT_NEAR(got, want, std::abs(want) * rel) << want; }
}  // namespace

TEST(PreviewGains, GoldenValuesOfKajitasSettings) {
  const PreviewGains g = previewGains(0.005, 0.814, 9.81, 1, 1e-6, 1.6);
  expectRel(g.Gi, 618.70);
  expectRel(g.Gx(0), 72719.44);
  expectRel(g.Gx(1), 21549.60);
  expectRel(g.Gx(2), 177.013);
  ASSERT_EQ(g.Gd.size(), 320u);
  const double first[5] = {618.70, 777.51, 952.26, 1082.28, 1155.28};
  for (int j = 0; j < 5; ++j) expectRel(g.Gd[j], first[j]);
  // The preview gains fade: the last one is a tiny fraction of the peak.
  EXPECT_LT(g.Gd.back(), 0.01 * g.Gd[5]);
}

TEST(PreviewGains, RejectsBadSettings) {
  EXPECT_THROW(previewGains(0.005, 0, 9.81, 1, 1e-6, 1.6), BadInput);
  EXPECT_THROW(previewGains(0, 0.8, 9.81, 1, 1e-6, 1.6), BadInput);
}

namespace {

struct Walk {
  FootstepPlan plan;
  GaitResult res;
  nlohmann::json m;
};

Walk walk(const FootstepPlan& plan, GaitOptions opt = {}) {
  Walk w{plan, runGait(plan, opt), {}};
  w.m = gaitMetrics(plan, w.res);
  return w;
}

void expectGoodWalk(const Walk& w, const std::string& name) {
  EXPECT_FALSE(w.res.diverged) << name;
  EXPECT_GE(w.m["min_zmp_margin_m"].get<double>(), 0.0) << name;
  EXPECT_LE(w.m["zmp_tracking_max_m"].get<double>(), 0.01) << name;
  // The LIP in the log written to steps.csv, differentiated.
  const auto dir = test::tempDir("preview_" + name);
  writeStepsCsv(w.plan, w.res, dir / "steps.csv");
  auto cols = test::readCsvColumns((dir / "steps.csv").string());
  const double w2 = w.plan.params().omega() * w.plan.params().omega();
  EXPECT_LT(test::lipResidual(cols["t"], cols["com_x"], cols["zmp_x"], w2), 1e-8) << name;
  EXPECT_LT(test::lipResidual(cols["t"], cols["com_y"], cols["zmp_y"], w2), 1e-8) << name;
  // Every sample: the logged ZMP is inside the polygon of the feet on the ground.
  for (size_t k = 0; k < cols["t"].size(); k += 7)
    ASSERT_GE(w.plan.margin(cols["t"][k], cols["zmp_x"][k], cols["zmp_y"][k]), 0) << name << " t=" << cols["t"][k];
}

}  // namespace

TEST(PreviewControl, StraightTwoMetres) {
  const Walk w = walk(planToGoal({0, 0, 0}, {2, 0, 0}, GaitParams{}));
  expectGoodWalk(w, "straight");
  EXPECT_EQ(w.plan.stepCount(), 11u);  // 10 steps of 0.2 m and one to close the feet
  const auto& last = w.res.samples.back();
  EXPECT_NEAR(last.c.x(), 2.0, 2e-3);
  EXPECT_NEAR(last.c.y(), 0.0, 2e-3);
}

TEST(PreviewControl, TurningToAGoalPose) {
  const Walk w = walk(planToGoal({0, 0, 0}, {1.5, 1.0, kPi / 2}, GaitParams{}));
  expectGoodWalk(w, "turning");
  const Pose2 end = w.plan.body(w.plan.duration());
  EXPECT_NEAR(end.x, 1.5, 1e-6);
  EXPECT_NEAR(end.y, 1.0, 1e-6);
  EXPECT_NEAR(end.yaw, kPi / 2, 1e-6);
}

TEST(PreviewControl, TooShortPreviewLeavesThePolygon) {
  GaitOptions opt;
  opt.horizon = 0.2;
  const Walk w = walk(planToGoal({0, 0, 0}, {2, 0, 0}, GaitParams{}), opt);
  EXPECT_TRUE(w.res.diverged || w.m["min_zmp_margin_m"].get<double>() < 0 ||
              w.m["zmp_tracking_max_m"].get<double>() > 0.05);
}
