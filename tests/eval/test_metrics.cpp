#include <gtest/gtest.h>

#include "amr_test_util.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <numeric>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "amr/core/error.hpp"
#include "amr/core/tum.hpp"
#include "amr/eval/landmark_metrics.hpp"
#include "amr/eval/ospa.hpp"
#include "amr/eval/trajectory_metrics.hpp"
#include "amr/io/simulator.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {
const fs::path kData = fs::path(AMR_SOURCE_DIR) / "tests/eval/data";
fs::path tmpDir() { return amr::test::scratchDir("eval"); }
int runApp(const std::string& args, std::string* err = nullptr) {
  const auto e = tmpDir() / "stderr.txt";
  const int rc = std::system((std::string(AMR_BIN_DIR) + "/amr-eval " + args + " > /dev/null 2> " + e.string()).c_str());
  if (err) {
    std::ifstream in(e);
    *err = {std::istreambuf_iterator<char>(in), {}};
  }
  return WEXITSTATUS(rc);
}
}  // namespace

// Against the independent pure-Python implementation in make_traj_case.py.
TEST(TrajectoryMetrics, MatchesIndependentImplementation) {
  std::ifstream in(kData / "traj_expected.json");
  ASSERT_TRUE(in) << "missing " << kData;
  const auto ref = nlohmann::json::parse(in);
  const auto E = readTum(kData / "traj_est.tum"), G = readTum(kData / "traj_gt.tum");
  for (const char* mode : {"se2", "none"}) {
    eval::TrajectoryOptions o;
    o.align = eval::parseAlignment(mode);
    o.rpeDelta = 1;
    o.rpeInFrames = true;
    const auto m = eval::evaluateTrajectory(E, G, o);
    const auto& r = ref[mode];
    EXPECT_EQ(m.matched, r["matched"].get<size_t>());
    EXPECT_NEAR(m.ateRmse, r["ate_rmse"].get<double>(), 1e-6) << mode;
    EXPECT_NEAR(m.ateMean, r["ate_mean"].get<double>(), 1e-6) << mode;
    EXPECT_NEAR(m.ateMedian, r["ate_median"].get<double>(), 1e-6) << mode;
    EXPECT_NEAR(m.ateMax, r["ate_max"].get<double>(), 1e-6) << mode;
    EXPECT_NEAR(m.rpeTransRmse, r["rpe_trans_rmse"].get<double>(), 1e-6) << mode;
    EXPECT_NEAR(m.rpeRotRmseDeg, r["rpe_rot_rmse_deg"].get<double>(), 1e-6) << mode;
  }
  // The recovered offset is the one the generator applied (3, -2, 0.7), up to the noise.
  const auto m = eval::evaluateTrajectory(E, G);
  EXPECT_NEAR(m.alignment.x, 3.0, 0.02);
  EXPECT_NEAR(m.alignment.y, -2.0, 0.02);
  EXPECT_NEAR(m.alignment.yaw, 0.7, 0.005);
}

TEST(TrajectoryMetrics, ClosedFormRigidOffset) {
  std::vector<StampedPose2> gt, est;
  const Pose2 T{1.5, -0.5, 0.4};
  for (int k = 0; k < 100; ++k) {
    const Pose2 p{0.1 * k, std::sin(0.1 * k), 0.05 * k};
    gt.push_back({double(k), p});
    est.push_back({double(k) + 0.001, T.inverse().compose(p)});
  }
  auto m = eval::evaluateTrajectory(est, gt);
  EXPECT_LT(m.ateRmse, 1e-9);
  EXPECT_LT(m.rpeTransRmse, 1e-9);
  // No alignment: every error is |p - T^-1 p|, known in closed form.
  eval::TrajectoryOptions o;
  o.align = eval::Alignment::None;
  m = eval::evaluateTrajectory(est, gt, o);
  double s = 0;
  for (int k = 0; k < 100; ++k) {
    const Pose2 a = est[size_t(k)].pose, b = gt[size_t(k)].pose;
    s += (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
  }
  EXPECT_NEAR(m.ateRmse, std::sqrt(s / 100), 1e-12);
  EXPECT_LT(m.rpeTransRmse, 1e-9);  // RPE is invariant to a rigid offset
  // Association tolerance.
  o.maxDt = 0.0001;
  EXPECT_THROW(eval::evaluateTrajectory(est, gt, o), BadInput);
}

TEST(LandmarkMetrics, KnownAndUnknownIds) {
  io::Rng rng(2);
  const double area[4] = {0, 30, 0, 20};
  const auto gt = io::randomLandmarks(40, area, rng);
  const Pose2 T{0.5, 1.0, 0.1};
  std::vector<io::Landmark> est;
  for (size_t i = 0; i + 3 < gt.size(); ++i) {  // 3 missing
    double x, y;
    T.inverse().transformPoint(gt[i].x, gt[i].y, x, y);
    est.push_back({gt[i].id, x + 0.05 * rng.normal(), y + 0.05 * rng.normal()});
  }
  est.push_back({100, 50, 50});  // spurious
  eval::LandmarkOptions o;
  auto m = eval::evaluateLandmarks(est, gt, o);
  EXPECT_EQ(m.matched, 37u);
  EXPECT_EQ(m.missing, 3u);
  EXPECT_EQ(m.spurious, 1u);
  EXPECT_NEAR(m.rmse, 0.05 * std::sqrt(2.0), 0.02);
  EXPECT_NEAR(m.alignment.yaw, 0.1, 0.01);
  // Unknown ids (shuffled): the same pairs are found by nearest neighbour after alignment.
  auto shuffled = est;
  for (auto& l : shuffled) l.id = -1;
  std::swap(shuffled[0], shuffled[20]);
  o.useIds = false;
  o.gate = 2.0;
  const auto u = eval::evaluateLandmarks(shuffled, gt, o);
  EXPECT_EQ(u.matched, 37u);
  EXPECT_EQ(u.spurious, 1u);
  EXPECT_NEAR(u.rmse, m.rmse, 1e-9);
}

TEST(LandmarkMetrics, SimilarityAlignmentSeparatesScaleFromShape) {
  io::Rng rng(4);
  const double area[4] = {-10, 10, -5, 5};
  const auto gt = io::randomLandmarks(15, area, rng);
  const Pose2 T{2.0, -1.0, 0.7};
  const double k = 1.03;  // a map 3 % too large (ranges read 3 % long): its shape is exact
  std::vector<io::Landmark> est;
  for (const auto& l : gt) {
    double x, y;
    T.inverse().transformPoint(l.x, l.y, x, y);
    est.push_back({l.id, k * x, k * y});
  }
  eval::LandmarkOptions o;
  const auto rigid = eval::evaluateLandmarks(est, gt, o);
  o.withScale = true;
  const auto sim = eval::evaluateLandmarks(est, gt, o);
  EXPECT_GT(rigid.rmse, 0.05);
  EXPECT_LT(sim.rmse, 1e-9);
  EXPECT_NEAR(sim.scale, 1 / k, 1e-12);
  EXPECT_NEAR(sim.alignment.yaw, 0.7, 1e-12);
  EXPECT_NEAR(rigid.scale, 1.0, 0.0);
}

TEST(EvalApp, TrajMetricsJsonAndBadInput) {
  const auto d = tmpDir();
  const auto out = d / "traj";
  ASSERT_EQ(runApp("traj --est " + (kData / "traj_est.tum").string() + " --gt " + (kData / "traj_gt.tum").string() +
                   " --delta 1 --delta-unit frames -o " + out.string()),
            0);
  std::ifstream in(out / "metrics.json");
  const auto j = nlohmann::json::parse(in);
  for (const char* k : {"ate_rmse", "ate_mean", "ate_median", "ate_max", "rpe_trans_rmse", "rpe_rot_rmse_deg", "matched"})
    EXPECT_TRUE(j.contains(k)) << k;
  std::ifstream rin(kData / "traj_expected.json");
  EXPECT_NEAR(j["ate_rmse"].get<double>(), nlohmann::json::parse(rin)["se2"]["ate_rmse"].get<double>(), 1e-6);
  EXPECT_TRUE(fs::exists(out / "trajectory.png"));
  EXPECT_TRUE(fs::exists(out / "run.json"));
  // A TUM row with 7 fields: exit 2, file and line named.
  const auto bad = d / "bad.tum";
  std::ofstream(bad) << "# header\n1 0 0 0 0 0 1\n";
  std::string err;
  EXPECT_EQ(runApp("traj --est " + bad.string() + " --gt " + (kData / "traj_gt.tum").string() + " -o " +
                       (d / "bad").string(),
                   &err),
            2);
  EXPECT_NE(err.find("bad.tum:2"), std::string::npos) << err;
  // Landmarks subcommand.
  io::Rng rng(4);
  const double area[4] = {0, 10, 0, 10};
  const auto lms = io::randomLandmarks(10, area, rng);
  io::writeLandmarksCsv(d / "g.csv", lms);
  io::writeLandmarksCsv(d / "e.csv", lms);
  ASSERT_EQ(runApp("landmarks --est " + (d / "e.csv").string() + " --gt " + (d / "g.csv").string() + " -o " +
                   (d / "lm").string()),
            0);
  std::ifstream lin(d / "lm" / "metrics.json");
  const auto lj = nlohmann::json::parse(lin);
  EXPECT_NEAR(lj["rmse"].get<double>(), 0, 1e-9);
  EXPECT_EQ(lj["matched"].get<int>(), 10);
  // A map 2 % too small: --align sim2 finds the scale (1.02) and no shape error; unknown alignments exit 2.
  auto small = lms;
  for (auto& l : small) l.x /= 1.02, l.y /= 1.02;
  io::writeLandmarksCsv(d / "s.csv", small);
  ASSERT_EQ(runApp("landmarks --align sim2 --est " + (d / "s.csv").string() + " --gt " + (d / "g.csv").string() +
                   " -o " + (d / "lms").string()),
            0);
  const auto sj = nlohmann::json::parse(std::ifstream(d / "lms" / "metrics.json"));
  EXPECT_NEAR(sj["rmse"].get<double>(), 0, 1e-9);
  EXPECT_NEAR(sj["scale"].get<double>(), 1.02, 1e-12);
  EXPECT_EQ(runApp("landmarks --align affine --est " + (d / "s.csv").string() + " --gt " + (d / "g.csv").string() +
                       " -o " + (d / "lmx").string(), &err),
            2);
  EXPECT_NE(err.find("sim2"), std::string::npos) << err;
}

TEST(EvalApp, LandmarksAlignedByThePathWithOspa) {
  // A map in a frame shifted by T (as amr-slam writes it: id,x,y and three variances, one duplicate), its path in
  // the same frame: --traj/--gt-traj bring it onto the survey with the path's alignment.
  const auto d = tmpDir() / "lm_path";
  fs::create_directories(d);
  const Pose2 T{2.0, -1.0, 0.4};
  io::Rng rng(8);
  const double area[4] = {0, 10, 0, 10};
  const auto truth = io::randomLandmarks(6, area, rng);
  io::writeLandmarksCsv(d / "g.csv", truth);
  {
    std::ofstream e(d / "e.csv");
    e.precision(17);
    e << "id,x,y,var_xx,var_xy,var_yy\n";
    for (size_t k = 0; k <= truth.size(); ++k) {
      double x, y;
      T.inverse().transformPoint(truth[k % truth.size()].x, truth[k % truth.size()].y, x, y);
      e << k << ',' << x << ',' << y << ",0.01,0,0.01\n";
    }
  }
  std::vector<StampedPose2> gtPath, estPath;
  for (int k = 0; k < 20; ++k) {
    const Pose2 p{0.3 * k, std::sin(0.3 * k), 0.1 * k};
    gtPath.push_back({double(k), p});
    estPath.push_back({double(k), T.inverse().compose(p)});
  }
  writeTum(d / "gt.tum", gtPath);
  writeTum(d / "est.tum", estPath);
  const std::string args = "landmarks --ids unknown --est " + (d / "e.csv").string() + " --gt " + (d / "g.csv").string();
  ASSERT_EQ(runApp(args + " --traj " + (d / "est.tum").string() + " --gt-traj " + (d / "gt.tum").string() + " -o " +
                   (d / "out").string()),
            0);
  const auto j = nlohmann::json::parse(std::ifstream(d / "out" / "metrics.json"));
  EXPECT_NEAR(j["rmse"].get<double>(), 0, 1e-9);
  EXPECT_EQ(j["matched"].get<int>(), 6);
  EXPECT_NEAR(j["ospa"].get<double>(), std::sqrt(1.0 / 7), 1e-9);  // the duplicate costs the 1 m cut-off
  EXPECT_NEAR(j["ospa_localisation"].get<double>(), 0, 1e-9);
  EXPECT_EQ(j["within_cutoff"].get<int>(), 6);
  std::string err;
  EXPECT_EQ(runApp(args + " --traj " + (d / "est.tum").string(), &err), 2);
  EXPECT_NE(err.find("--gt-traj"), std::string::npos) << err;
  EXPECT_EQ(runApp(args + " --cutoff 0", &err), 2);
  EXPECT_NE(err.find("cut-off"), std::string::npos) << err;
}

TEST(EvalApp, NeesFromLoggedCovariances) {
  const auto d = tmpDir();
  io::Rng rng(21);
  Eigen::Matrix3d P;
  P << 0.01, 0.002, 0, 0.002, 0.02, 0.001, 0, 0.001, 0.004;
  const Eigen::Matrix3d L = P.llt().matrixL();
  std::vector<StampedPose2> gt, est;
  std::ofstream cov(d / "cov.csv");
  cov << "t,step_ms,cov_xx,cov_xy,cov_xyaw,cov_yy,cov_yyaw,cov_yawyaw\n";
  for (int k = 0; k < 500; ++k) {
    const double t = 10 + 0.1 * k;
    const Pose2 g{0.05 * k, std::sin(0.01 * k), 0.002 * k};
    const Eigen::Vector3d e = L * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    gt.push_back({t, g});
    est.push_back({t, {g.x + e.x(), g.y + e.y(), g.yaw + e.z()}});
    cov << t << ",1," << P(0, 0) << ',' << P(0, 1) << ',' << P(0, 2) << ',' << P(1, 1) << ',' << P(1, 2) << ','
        << P(2, 2) << '\n';
  }
  cov.close();
  writeTum(d / "gt.tum", gt);
  writeTum(d / "est.tum", est);
  ASSERT_EQ(runApp("nees --est " + (d / "est.tum").string() + " --cov " + (d / "cov.csv").string() + " --gt " +
                   (d / "gt.tum").string() + " -o " + (d / "nees").string()),
            0);
  std::ifstream in(d / "nees" / "metrics.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["samples"].get<int>(), 500);
  EXPECT_TRUE(j["mean_inside_band"].get<bool>()) << j.dump();
  EXPECT_NEAR(j["fraction_inside_interval"].get<double>(), 0.95, 0.03);
  // A missing column is bad input naming it.
  std::ofstream(d / "bad.csv") << "t,cov_xx\n1,2\n";
  std::string err;
  EXPECT_EQ(runApp("nees --est " + (d / "est.tum").string() + " --cov " + (d / "bad.csv").string() + " --gt " +
                       (d / "gt.tum").string() + " -o " + (d / "nees2").string(),
                   &err),
            2);
  EXPECT_NE(err.find("cov_xy"), std::string::npos) << err;
}

// amr-eval nees reads amr-localize's steps.csv as it is written: the same mean NEES as the run's own.
TEST(EvalApp, NeesOfAnAmrLocalizeRun) {
  const fs::path src = AMR_SOURCE_DIR, bin = AMR_BIN_DIR, d = tmpDir() / "loc";
  const std::string cmd = (bin / "amr-localize").string() + " --rawlog " + (src / "datasets/office_laser_obs.rawlog").string() +
                          " --map " + (src / "maps/office.yaml").string() + " --gt " +
                          (src / "datasets/office_laser_obs.gt.tum").string() + " -o " + d.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream runJson(d / "run.json");
  const double own = nlohmann::json::parse(runJson)["metrics"]["nees_mean"].get<double>();
  ASSERT_EQ(runApp("nees --est " + (d / "trajectory.tum").string() + " --cov " + (d / "steps.csv").string() + " --gt " +
                   (src / "datasets/office_laser_obs.gt.tum").string() + " -o " + (d / "nees").string()),
            0);
  std::ifstream in(d / "nees" / "metrics.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["samples"].get<int>(), 200);
  EXPECT_NEAR(j["nees_mean"].get<double>(), own, 1e-6 * own);
}

namespace {
// Brute force over all injections of the smaller side into the larger: the reference for the Hungarian method.
double bruteForceAssignmentCost(const Eigen::MatrixXd& c) {
  const bool t = c.rows() > c.cols();
  const Eigen::MatrixXd a = t ? Eigen::MatrixXd(c.transpose()) : c;
  std::vector<int> cols(a.cols());
  std::iota(cols.begin(), cols.end(), 0);
  double best = 1e300;
  do {
    double s = 0;
    for (int i = 0; i < a.rows(); ++i) s += a(i, cols[i]);
    best = std::min(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}
}  // namespace

TEST(Ospa, HungarianAssignmentIsOptimal) {
  io::Rng rng(11);
  for (auto [r, c] : {std::pair{6, 6}, {4, 7}, {7, 3}, {1, 5}, {5, 1}}) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd cost(r, c);
      for (int i = 0; i < r; ++i)
        for (int j = 0; j < c; ++j) cost(i, j) = std::floor(10 * rng.uniform(0, 1));  // ties on purpose
      const auto col = eval::minCostAssignment(cost);
      ASSERT_EQ(int(col.size()), r);
      std::vector<int> seen(c, 0);
      double s = 0;
      int assigned = 0;
      for (int i = 0; i < r; ++i) {
        if (col[i] < 0) continue;
        ASSERT_LT(col[i], c);
        EXPECT_EQ(seen[col[i]]++, 0) << "column used twice";
        s += cost(i, col[i]), ++assigned;
      }
      EXPECT_EQ(assigned, std::min(r, c));
      EXPECT_NEAR(s, bruteForceAssignmentCost(cost), 1e-9) << r << "x" << c << " trial " << trial;
    }
  }
}

TEST(Ospa, GoldenValues) {
  using V = Eigen::Vector2d;
  const std::vector<V> truth{{0, 0}, {5, 0}, {0, 5}, {5, 5}};
  EXPECT_NEAR(eval::ospa(truth, truth, 1.0).ospa, 0.0, 1e-12);
  // Errors 0.3 and 0.4 on two of four: sqrt((0.09 + 0.16) / 4).
  auto moved = truth;
  moved[0].x() += 0.3, moved[3].y() -= 0.4;
  auto m = eval::ospa(moved, truth, 1.0);
  EXPECT_NEAR(m.ospa, std::sqrt(0.25 / 4), 1e-12);
  EXPECT_EQ(m.within, 4u);
  EXPECT_NEAR(m.withinRmse, std::sqrt(0.25 / 4), 1e-12);
  // A duplicate 0.2 m from a landmark: five estimates, the extra one costs c^2: sqrt(1 / 5).
  auto dup = truth;
  dup.push_back({5.2, 5});
  m = eval::ospa(dup, truth, 1.0);
  EXPECT_NEAR(m.ospa, std::sqrt(1.0 / 5), 1e-12);
  EXPECT_NEAR(m.cardinality, std::sqrt(1.0 / 5), 1e-12);
  EXPECT_NEAR(m.localisation, 0.0, 1e-12);
  // One landmark 3 m off with c = 1: counted as 1 m (sqrt(1 / 4)), not as 3 m; missing all: c.
  auto far = truth;
  far[1].y() += 3;
  EXPECT_NEAR(eval::ospa(far, truth, 1.0).ospa, 0.5, 1e-12);
  EXPECT_NEAR(eval::ospa({}, truth, 2.0).ospa, 2.0, 1e-12);
  EXPECT_NEAR(eval::ospa({}, {}, 1.0).ospa, 0.0, 0.0);
  EXPECT_THROW(eval::ospa(truth, truth, 0.0), BadInput);
}

TEST(Ospa, GroupsGiveTheSameValueAsOneAssignment) {
  // Clustered landmarks with duplicates and misses: the per-group solution equals one assignment over all pairs.
  io::Rng rng(5);
  std::vector<Eigen::Vector2d> est, truth;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d centre(10.0 * k, 0);
    for (int i = 0; i < 2; ++i) truth.push_back(centre + Eigen::Vector2d(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6)));
    for (int i = 0; i < 1 + k % 3; ++i) est.push_back(centre + Eigen::Vector2d(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6)));
  }
  const double c = 1.0;
  Eigen::MatrixXd cost(est.size(), truth.size());
  for (size_t i = 0; i < est.size(); ++i)
    for (size_t j = 0; j < truth.size(); ++j) cost(i, j) = std::pow(std::min((est[i] - truth[j]).norm(), c), 2);
  const auto col = eval::minCostAssignment(cost);
  double s = 0;
  for (size_t i = 0; i < col.size(); ++i) s += col[i] >= 0 ? cost(i, col[i]) : 0.0;
  const size_t n = std::max(est.size(), truth.size());
  const double direct = std::sqrt((s + c * c * double(n - std::min(est.size(), truth.size()))) / double(n));
  EXPECT_NEAR(eval::ospa(est, truth, c).ospa, direct, 1e-12);
  EXPECT_NEAR(eval::ospa(truth, est, c).ospa, direct, 1e-12);  // symmetric
}

TEST(LandmarkMetrics, AGivenTransformReplacesTheFit) {
  const std::vector<io::Landmark> gt{{0, 0, 0}, {1, 4, 0}, {2, 0, 3}};
  const Pose2 T{1.0, -2.0, 0.3};
  std::vector<io::Landmark> est;
  for (const auto& l : gt) {
    double x, y;
    T.inverse().transformPoint(l.x, l.y, x, y);
    est.push_back({-1, x, y});
  }
  est.push_back(est[1]);  // a duplicate
  eval::LandmarkOptions o;
  o.useIds = false;
  o.transform = T;
  const auto m = eval::evaluateLandmarks(est, gt, o);
  EXPECT_EQ(m.matched, 3u);
  EXPECT_NEAR(m.rmse, 0.0, 1e-12);
  EXPECT_NEAR(m.ospa.ospa, std::sqrt(1.0 / 4), 1e-12);  // the duplicate costs c = 1 m
  o.transform = Pose2{};
  EXPECT_GT(eval::evaluateLandmarks(est, gt, o).ospa.ospa, 0.5);  // unaligned
}
