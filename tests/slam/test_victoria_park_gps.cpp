// Victoria Park (known ids) end to end against the GPS: amr-import with the MATLAB originals (step times from
// the dead reckoning, the GPS as a positions-only reference), amr-slam, and the dead-reckoning baseline by amr-eval.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "amr/core/tum.hpp"
#include "amr_test_util.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {
nlohmann::json jsonOf(const fs::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}
}  // namespace

TEST(VictoriaParkGps, SlamPathAgainstGpsAndDeadReckoning) {
  const fs::path vp = test::sharedDatasets() / "victoria-park";
  for (const char* f : {"victoria_park_isam.txt", "aa3_dr.mat", "aa3_gpsx.mat"})
    if (!fs::exists(vp / f)) GTEST_SKIP() << "Victoria Park file not found at " << (vp / f);
  const auto d = test::tempDir("vp_gps");
  const std::string rawlog = (d / "vp.rawlog").string();
  auto r = test::runApp("amr-import", "victoria-park " + (vp / "victoria_park_isam.txt").string() + " --dr " +
                                          (vp / "aa3_dr.mat").string() + " --gps " + (vp / "aa3_gpsx.mat").string() +
                                          " -o " + rawlog);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto im = jsonOf(d / "vp.run/run.json")["metrics"];
  EXPECT_EQ(im["gps_fixes"], 4466);
  // The timing by distance travelled: both odometries drove 4026.6 / 4026.9 m, and the dead reckoning's heading
  // at the step times agrees with the graph's (median 0.04 deg, worst 2.2 deg in a sharp turn).
  EXPECT_NEAR(im["timing_distance_graph_m"].get<double>(), im["timing_distance_dead_reckoning_m"].get<double>(), 1.0);
  EXPECT_LT(im["timing_heading_residual_median_deg"].get<double>(), 0.1);
  EXPECT_LT(im["timing_heading_residual_max_deg"].get<double>(), 3.0);
  const auto gps = readTum(d / "vp.gps.tum");
  ASSERT_EQ(gps.size(), 4466u);
  EXPECT_NEAR(gps.front().t, 20.967, 1e-9);
  EXPECT_NEAR(gps.front().pose.x, -67.64927094, 1e-6);  // Lo_m (east)
  EXPECT_NEAR(gps.front().pose.y, -41.71421779, 1e-6);  // La_m (north)

  r = test::runApp("amr-slam", "--rawlog " + rawlog + " -o " + (d / "slam").string() + " --gt " +
                                   (d / "vp.gps.tum").string() + " --gt-positions-only --gt-max-dt 0.1");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto sm = jsonOf(d / "slam/run.json")["metrics"];
  EXPECT_EQ(sm["steps"], 6969);
  EXPECT_EQ(sm["landmarks"], 151);
  EXPECT_EQ(sm["unhealthy_steps"], 0);
  EXPECT_GT(sm["gt_matched_steps"].get<int>(), 3800);  // steps with a GPS fix within 0.1 s
  // Measured 6.55 m RMSE, median 5.13 m (the GPS itself jumps by up to 140 m).
  EXPECT_LT(sm["ate_rmse_m"].get<double>(), 7.5);
  EXPECT_LT(sm["ate_median_m"].get<double>(), 6.0);
  EXPECT_FALSE(sm.contains("nees_mean"));  // the GPS has no heading
  EXPECT_TRUE(fs::exists(d / "slam/slam.png"));

  // The same measure by amr-eval, and the dead-reckoning baseline (the graph's odometry alone): 92 m.
  double ate[2];
  int i = 0;
  for (const fs::path& est : {d / "slam/trajectory.tum", d / "vp.odo.tum"}) {
    const auto out = d / ("eval" + std::to_string(i));
    r = test::runApp("amr-eval", "traj --est " + est.string() + " --gt " + (d / "vp.gps.tum").string() +
                                     " --max-dt 0.1 -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    ate[i++] = jsonOf(out / "metrics.json")["ate_rmse"].get<double>();
  }
  EXPECT_NEAR(ate[0], sm["ate_rmse_m"].get<double>(), 0.5);  // amr-eval pairs each GPS fix once: 3771 pairs
  EXPECT_GT(ate[1], 80.0);
  EXPECT_LT(ate[0], ate[1] / 10);
}
