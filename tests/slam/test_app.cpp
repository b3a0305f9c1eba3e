// amr-slam end to end: MRPT's kf-slam demo (against kf-slam's own figure), the bundled unknown-id dataset, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "amr/io/rawlog_reader.hpp"
#include "amr/io/rawlog_writer.hpp"
#include "amr_test_util.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {
nlohmann::json metrics(const fs::path& dir) {
  std::ifstream in(dir / "run.json");
  return nlohmann::json::parse(in)["metrics"];
}
const std::string kMrpt = "/usr/share/mrpt/datasets/";
}  // namespace

TEST(SlamApp, KfSlamDemoLandmarksAtLeastAsGoodAsMrpt) {
  if (!fs::exists(kMrpt + "kf-slam_demo.rawlog")) GTEST_SKIP() << "MRPT dataset not found at " << kMrpt;
  const auto d = test::tempDir("slam_kfdemo");
  const auto r = test::runApp("amr-slam", "--rawlog " + kMrpt + "kf-slam_demo.rawlog -o " + d.string() + " --gt " + kMrpt +
                                              "kf-slam_demo_ground_truth_robot_path.txt --gt-landmarks " + kMrpt +
                                              "kf-slam_demo_ground_truth.txt");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto m = metrics(d);
  EXPECT_EQ(m["landmarks"], 70);
  // MRPT 2.5.8 kf-slam with EKF-SLAM_test_2d.ini on this file prints "Mean Error: 0.003680 meters".
  EXPECT_LE(m["landmark_rmse_m"].get<double>(), 0.00368);
  EXPECT_LT(m["ate_rmse_unaligned_m"].get<double>(), 0.01);
  EXPECT_EQ(m["association_precision"], 1.0);
  for (const char* f : {"trajectory.tum", "landmarks.csv", "steps.csv", "slam.png"}) EXPECT_TRUE(fs::exists(d / f)) << f;
  EXPECT_EQ(test::slurp(d / "landmarks.csv").substr(0, 28), "id,x,y,var_xx,var_xy,var_yy\n");
}

TEST(SlamApp, KfSlamDemoWithNearestNeighbourAssociation) {
  // The log has ids; nn ignores them and numbers its own landmarks, so the map is scored without ids.
  if (!fs::exists(kMrpt + "kf-slam_demo.rawlog")) GTEST_SKIP() << "MRPT dataset not found at " << kMrpt;
  const auto d = test::tempDir("slam_kfdemo_nn");
  const auto r = test::runApp("amr-slam", "--rawlog " + kMrpt + "kf-slam_demo.rawlog -o " + d.string() +
                                              " --association nn --gt-landmarks " + kMrpt + "kf-slam_demo_ground_truth.txt");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto m = metrics(d);
  EXPECT_EQ(m["landmarks_matched"], 70);
  EXPECT_LT(m["landmark_rmse_m"].get<double>(), 0.005);
  EXPECT_GT(m["association_precision"].get<double>(), 0.99);
}

TEST(SlamApp, ThreeDRawlogIsRefused) {
  if (!fs::exists(kMrpt + "kf-slam_6D_demo.rawlog")) GTEST_SKIP() << "MRPT dataset not found at " << kMrpt;
  const auto r = test::runApp("amr-slam", "--rawlog " + kMrpt + "kf-slam_6D_demo.rawlog -o " +
                                              test::tempDir("slam_6d").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("moves in 3-D"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--force-planar"), std::string::npos) << r.output;  // the way out is named
  const auto forced = test::runApp("amr-slam", "--rawlog " + kMrpt + "kf-slam_6D_demo.rawlog --force-planar -o " +
                                                   test::tempDir("slam_6d_forced").string());
  EXPECT_EQ(forced.code, 0) << forced.output;
  EXPECT_NE(forced.output.find("elevation"), std::string::npos) << forced.output;  // its readings are projected
}

TEST(SlamApp, UnknownIdsPrecisionRecall) {
  const std::string ds = std::string(AMR_SOURCE_DIR) + "/datasets/landmarks_unknown_ids";
  for (const char* a : {"nn", "jcbb"}) {
    const auto d = test::tempDir(std::string("slam_unknown_") + a);
    const auto r = test::runApp("amr-slam", "--rawlog " + ds + ".rawlog -o " + d.string() + " --association " + a +
                                                " --gt " + ds + ".gt.tum --gt-landmarks " + ds + ".landmarks.csv");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto m = metrics(d);
    EXPECT_GE(m["association_precision"].get<double>(), 0.99) << a;
    EXPECT_GE(m["association_recall"].get<double>(), 0.99) << a;
    EXPECT_EQ(m["duplicate_landmarks"], 0) << a;
    EXPECT_LT(m["landmark_rmse_m"].get<double>(), 0.1) << a;
    EXPECT_LT(m["ate_rmse_m"].get<double>(), 0.1) << a;
  }
  // Known association on a log without ids is bad input.
  const auto d = test::tempDir("slam_unknown_known");
  EXPECT_EQ(test::runApp("amr-slam", "--rawlog " + ds + ".rawlog -o " + d.string()).code, 2);
}

// Odometry that reports 1.6x every turn (as MRCLAM Dataset 9's): amr-slam warns with the mean NIS/dof and names
// --odo-calibration, which learns k_theta = 1 / 1.6. Measured (seed 3, 800 steps): NIS/dof 2.76, landmark RMSE
// 0.059 m aligned, ATE 0.057 m; calibrated k_theta 0.619, NIS/dof 0.84, 0.014 / 0.027 m (the log without the
// error: 0.014 / 0.029 m).
TEST(SlamApp, OverStatedTurnsAreFlaggedAndCalibrated) {
  const auto d = test::tempDir("slam_odo_scale");
  const std::string log = (d / "turns.rawlog").string(), p = (d / "turns").string();
  const auto sim = test::runApp("amr-simulate", "landmarks --random 40 --area 0,20,0,14 --steps 800 --seed 3 "
                                                "--odo-scale 1,1.6 -o " + log);
  ASSERT_EQ(sim.code, 0) << sim.output;
  const std::string gt = " --gt " + p + ".gt.tum --gt-landmarks " + p + ".landmarks.csv";
  const auto plain =
      test::runApp("amr-slam", "--rawlog " + log + " -o " + (d / "plain").string() + gt + " --no-odo-calibration");
  ASSERT_EQ(plain.code, 0) << plain.output;
  EXPECT_NE(plain.output.find("--odo-calibration learns it"), std::string::npos) << plain.output;
  const auto m0 = metrics(d / "plain");
  EXPECT_GT(m0["nis_per_dof"].get<double>(), 2);
  EXPECT_FALSE(m0["odometry_calibration_used"].get<bool>());
  const auto cal = test::runApp("amr-slam", "--rawlog " + log + " -o " + (d / "cal").string() + gt + " --odo-calibration");
  ASSERT_EQ(cal.code, 0) << cal.output;
  EXPECT_EQ(cal.output.find("NIS/dof"), std::string::npos) << cal.output;
  const auto m1 = metrics(d / "cal");
  EXPECT_NEAR(m1["odometry_scales"][1].get<double>(), 1 / 1.6, 0.02);
  EXPECT_LT(m1["nis_per_dof"].get<double>(), 1.2);
  EXPECT_LT(m1["landmark_rmse_aligned_m"].get<double>(), 0.5 * m0["landmark_rmse_aligned_m"].get<double>());
  EXPECT_LT(m1["ate_rmse_m"].get<double>(), 0.6 * m0["ate_rmse_m"].get<double>());
  // The defaults see the NIS/dof above 2, run again with the scales and keep that run: the same map as above.
  const auto aut = test::runApp("amr-slam", "--rawlog " + log + " -o " + (d / "auto").string() + gt);
  ASSERT_EQ(aut.code, 0) << aut.output;
  EXPECT_NE(aut.output.find("ran again with the odometry scales"), std::string::npos) << aut.output;
  const auto m2 = metrics(d / "auto");
  EXPECT_TRUE(m2["odometry_calibration_used"].get<bool>());
  EXPECT_NEAR(m2["odometry_calibration_auto"]["nis_per_dof_without"].get<double>(), m0["nis_per_dof"].get<double>(), 1e-12);
  EXPECT_EQ(m2["landmark_rmse_aligned_m"], m1["landmark_rmse_aligned_m"]);
  EXPECT_EQ(m2["ate_rmse_m"], m1["ate_rmse_m"]);
  // Without the odometry's error the first run is kept and nothing is run again.
  const auto fine = test::runApp("amr-simulate", "landmarks --random 40 --area 0,20,0,14 --steps 300 --seed 3 -o " +
                                                     (d / "fine.rawlog").string());
  ASSERT_EQ(fine.code, 0) << fine.output;
  const auto f = test::runApp("amr-slam", "--rawlog " + (d / "fine.rawlog").string() + " -o " + (d / "fine").string());
  ASSERT_EQ(f.code, 0) << f.output;
  EXPECT_EQ(f.output.find("NIS/dof"), std::string::npos) << f.output;
  EXPECT_FALSE(metrics(d / "fine")["odometry_calibration_used"].get<bool>());
}

TEST(SlamApp, BadInputIsCountedOrRefused) {
  const auto d = test::tempDir("slam_bad");
  // NaN range, an id jumping to 1e9, and no odometry at all.
  {
    io::RawlogWriter w(d / "bad.rawlog");
    for (int k = 0; k < 20; ++k) {
      io::RawlogStep s;
      s.t = 100 + k;
      io::RangeBearingScan sc;
      sc.t = s.t;
      sc.rangeStd = 0.05;
      sc.bearingStd = 0.02;
      sc.items = {{1, 3.0, 0.5}, {2, 4.0, -0.5}, {3, std::nan(""), 0.1}};
      if (k == 10) sc.items.push_back({1000000000, 2.0, 0.0});
      s.landmarks.push_back(sc);
      w.write(s);
    }
    w.commit();
  }
  const auto r = test::runApp("amr-slam", "--rawlog " + (d / "bad.rawlog").string() + " -o " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto m = metrics(d / "out");
  EXPECT_EQ(m["rejected_observations"], 20);
  EXPECT_EQ(m["landmarks"], 3);  // 1, 2 and 1e9
  EXPECT_EQ(m["unhealthy_steps"], 0);
  for (double v : m["final_pose"]) EXPECT_TRUE(std::isfinite(v));
  // Missing file, no range-bearing observations, a bad option: exit 2 with one line naming the problem.
  EXPECT_EQ(test::runApp("amr-slam", "--rawlog " + (d / "missing.rawlog").string() + " -o " + (d / "o2").string()).code, 2);
  const auto laser = test::runApp("amr-slam", "--rawlog " + std::string(AMR_SOURCE_DIR) +
                                                  "/datasets/office_laser_obs.rawlog -o " + (d / "o3").string());
  EXPECT_EQ(laser.code, 2);
  EXPECT_NE(laser.output.find("no range-bearing observations"), std::string::npos) << laser.output;
  EXPECT_EQ(test::runApp("amr-slam", "--rawlog " + (d / "bad.rawlog").string() + " -o " + (d / "o4").string() +
                                         " --association foo").code, 2);
  const auto bias = test::runApp("amr-slam", "--rawlog " + (d / "bad.rawlog").string() + " -o " + (d / "o5").string() +
                                                 " --range-bias-std -0.01");
  EXPECT_EQ(bias.code, 2);
  EXPECT_NE(bias.output.find("--range-bias-std"), std::string::npos) << bias.output;
}

namespace {
/// Imports robot `robot` of the MRCLAM dataset `ds` into `d` ("" or "unknown" ids) and runs amr-slam on it with the ground
/// truth and `options`, into d / out; returns run.json's metrics (empty on failure, with the failure recorded).
nlohmann::json runMrclam(const fs::path& ds, const fs::path& d, int robot, const std::string& ids,
                         const std::string& out, const std::string& options = "") {
  const std::string p = (d / ((ids.empty() ? "r" : "u") + std::to_string(robot))).string();
  if (!fs::exists(p + ".rawlog")) {
    const auto imp = test::runApp("amr-import", "mrclam " + ds.string() + " --robot " + std::to_string(robot) +
                                                    (ids.empty() ? "" : " --ids " + ids) + " -o " + p + ".rawlog");
    EXPECT_EQ(imp.code, 0) << imp.output;
  }
  const auto r = test::runApp("amr-slam", "--rawlog " + p + ".rawlog -o " + (d / out).string() + " --gt " + p +
                                              ".gt.tum --gt-landmarks " + p + ".landmarks.csv " + options);
  EXPECT_EQ(r.code, 0) << r.output;
  return r.code == 0 ? metrics(d / out) : nlohmann::json::object();
}
}  // namespace

TEST(SlamApp, MrclamRobotKeepsTrackAndKfSlamCanReadTheRawlog) {
  const fs::path ds = test::sharedDatasets() / "mrclam-utias" / "MRCLAM_Dataset6";
  if (!fs::exists(ds)) GTEST_SKIP() << "dataset MRCLAM_Dataset6 not found at " << ds;
  const auto d = test::tempDir("slam_mrclam");
  const auto m = runMrclam(ds, d, 2, "", "out");
  ASSERT_FALSE(m.empty());
  // MRPT's kf-slam needs a CObservationBearingRange in every sensory frame, empty or not.
  const auto steps = io::readRawlog(d / "r2.rawlog");
  for (const auto& s : steps) ASSERT_EQ(s.landmarks.size(), 1u);
  // kf-slam on the same rawlog: ATE 0.264 m (SE(2)-aligned, docs/slam.md).
  EXPECT_LT(m["ate_rmse_m"].get<double>(), 0.264);
  EXPECT_LT(m["landmark_rmse_aligned_m"].get<double>(), 0.15);
  // Most of that error is the map's scale (robot 2's ranges read ~1.7 % short; docs/slam.md): similarity-aligned
  // 0.104 m, scale 1.017.
  EXPECT_NEAR(m["landmark_map_scale"].get<double>(), 1.017, 0.005);
  EXPECT_LT(m["landmark_rmse_similarity_m"].get<double>(), 0.11);
  EXPECT_EQ(m["association_recall"], 1.0);
  // Robot 3 has bearing outliers: kf-slam 1.363 m ATE, landmark RMSE 1.178 m aligned; the Huber weights bound them
  // (1.29 m without): 0.263 m, landmarks 0.180 m aligned.
  const auto m3 = runMrclam(ds, d, 3, "", "out3");
  ASSERT_FALSE(m3.empty());
  EXPECT_LT(m3["ate_rmse_m"].get<double>(), 0.3);
  EXPECT_LT(m3["landmark_rmse_aligned_m"].get<double>(), 0.2);
  EXPECT_NEAR(m3["landmark_map_scale"].get<double>(), 1.044, 0.01);  // similarity-aligned 0.070 m
  EXPECT_LT(m3["landmark_rmse_similarity_m"].get<double>(), 0.09);
}

// MRCLAM Dataset 7 is held out: no default was chosen on it (absent from the shared folder here; run when present).
// kf-slam on the same rawlogs (bench/slam/mrclam_known_ids.sh, mrclam_unknown_ids.sh with MRCLAM_DIR): robot 3
// known ids ATE 0.716 m, landmark RMSE 0.187 m aligned (amr-slam 0.239 / 0.119 m: bearing outliers, the Huber
// weights bound them); robot 4 with unknown ids, assocJCBB, ATE 0.702 m (amr-slam jcbb 0.393 m).
TEST(SlamApp, MrclamDataset7BelowKfSlam) {
  const fs::path ds = test::sharedDatasets() / "mrclam-utias" / "MRCLAM_Dataset7";
  if (!fs::exists(ds)) GTEST_SKIP() << "dataset MRCLAM_Dataset7 not found at " << ds;
  const auto d = test::tempDir("slam_mrclam7");
  const auto known = runMrclam(ds, d, 3, "", "known3");
  ASSERT_FALSE(known.empty());
  EXPECT_LT(known["ate_rmse_m"].get<double>(), 0.716);
  EXPECT_LT(known["landmark_rmse_aligned_m"].get<double>(), 0.187);
  EXPECT_EQ(known["association_recall"], 1.0);
  const auto jcbb = runMrclam(ds, d, 4, "unknown", "jcbb4", "--association jcbb");
  ASSERT_FALSE(jcbb.empty());
  EXPECT_LT(jcbb["ate_rmse_m"].get<double>(), 0.702);
  EXPECT_EQ(jcbb["unhealthy_steps"], 0);
}

TEST(SlamApp, MrclamUnknownIdsBelowKfSlam) {
  const fs::path ds = test::sharedDatasets() / "mrclam-utias" / "MRCLAM_Dataset6";
  if (!fs::exists(ds)) GTEST_SKIP() << "dataset MRCLAM_Dataset6 not found at " << ds;
  const auto d = test::tempDir("slam_mrclam_unknown");
  // kf-slam on the same rawlog (bench/slam/mrclam_unknown_ids.sh): ATE 1.504 m with assocNN (149 landmarks),
  // 1.807 m with assocJCBB (116 landmarks), SE(2)-aligned; map OSPA (c = 1 m, aligned by the path) 0.961 / 0.957 m.
  struct Peer {
    std::string association;
    double ate, ospa;
  };
  for (const auto& [a, kfAte, kfOspa] : {Peer{"nn", 1.504, 0.961}, Peer{"jcbb", 1.807, 0.957}}) {
    const auto m = runMrclam(ds, d, 2, "unknown", a, "--association " + a);
    ASSERT_FALSE(m.empty()) << a;
    EXPECT_LT(m["ate_rmse_m"].get<double>(), kfAte) << a;
    EXPECT_EQ(m["landmark_ospa_alignment"], "path") << a;
    EXPECT_LT(m["landmark_ospa_m"].get<double>(), kfOspa) << a;
    EXPECT_LT(m["landmarks"].get<int>(), 60) << a;
    EXPECT_EQ(m["unhealthy_steps"], 0) << a;
  }
}
