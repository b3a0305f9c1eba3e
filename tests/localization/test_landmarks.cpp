#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <random>

#include "amr/core/error.hpp"
#include "amr_test_util.hpp"
#include "amr/localization/ekf_localization.hpp"
#include "synthetic.hpp"

using namespace amr;
using namespace amr::localization;

namespace {
double runLandmarks(Association assoc, unsigned seed, int* wrong = nullptr) {
  const LandmarkMap map = synth::gridLandmarks();
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  const double sR = 0.05, sB = deg2rad(1.0), sOdo = 0.01, sOdoYaw = deg2rad(0.5);
  EkfConfig cfg;
  cfg.motion = {0, 0, 0, 0, sOdo * sOdo, sOdoYaw * sOdoYaw};
  cfg.landmarks.association = assoc;
  EkfLocalizer ekf(cfg, nullptr, &map);
  Pose2 truth{1, 1, 0.3};
  ekf.reset(truth, Eigen::Matrix3d::Identity() * 1e-3);
  const Pose2 sensor{0.1, 0, 0};
  double sumSq = 0;
  int n = 0;
  if (wrong) *wrong = 0;
  for (int k = 0; k < 600; ++k) {
    // A figure-eight-ish tour.
    Pose2 inc{0.08, 0, 0.04 * std::sin(k * 0.01)};
    inc.yaw = synth::turnInsideLandmarkArea(truth, inc.yaw);
    truth = truth.compose(inc);
    ekf.predictOdometry({inc.x + sOdo * N(rng), inc.y + sOdo * N(rng), inc.yaw + sOdoYaw * N(rng)});
    std::vector<int> truthIdx;
    const std::vector<RangeBearingObs> obs =
        synth::observeLandmarks(truth, sensor, map, sR, sB, rng, assoc == Association::Known, &truthIdx);
    std::vector<int> a;
    ekf.updateLandmarks(obs, sensor, sR, sB, &a);
    if (wrong)
      for (size_t j = 0; j < a.size(); ++j) *wrong += a[j] >= 0 && a[j] != truthIdx[j];
    const double e = std::hypot(ekf.pose().x - truth.x, ekf.pose().y - truth.y);
    sumSq += e * e;
    ++n;
  }
  return std::sqrt(sumSq / n);
}
}  // namespace

TEST(LandmarkModel, JacobianMatchesNumeric) {
  const Pose2 x{1, 2, 0.7}, sensor{0.3, -0.1, 0.2};
  Eigen::Matrix<double, 2, 3> H;
  predictRangeBearing(x, sensor, 5, -1, &H);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Pose2 a = x, b = x;
    (i == 0 ? a.x : i == 1 ? a.y : a.yaw) += h;
    (i == 0 ? b.x : i == 1 ? b.y : b.yaw) -= h;
    const Eigen::Vector2d za = predictRangeBearing(a, sensor, 5, -1), zb = predictRangeBearing(b, sensor, 5, -1);
    EXPECT_NEAR((za(0) - zb(0)) / (2 * h), H(0, i), 1e-6);
    EXPECT_NEAR(wrapAngle(za(1) - zb(1)) / (2 * h), H(1, i), 1e-6);
  }
  // Bearing innovation wraps across +-pi.
  const Eigen::Vector2d nu = rangeBearingInnovation({-1, 1.0, kPi - 0.01}, Eigen::Vector2d(1.0, -kPi + 0.01));
  EXPECT_NEAR(nu(1), -0.02, 1e-12);
}

TEST(LandmarkEkf, KnownNearestNeighbourAndJcbbTrack) {
  int wrongNn = 0, wrongJ = 0;
  const double known = runLandmarks(Association::Known, 3);
  const double nn = runLandmarks(Association::NearestNeighbour, 3, &wrongNn);
  const double jc = runLandmarks(Association::Jcbb, 3, &wrongJ);
  std::cout << "ATE RMSE known " << known << " nn " << nn << " (" << wrongNn << " wrong) jcbb " << jc << " ("
            << wrongJ << " wrong)\n";
  EXPECT_LT(known, 0.05);
  EXPECT_LT(nn, 0.05);
  EXPECT_LT(jc, 0.05);
  EXPECT_EQ(wrongJ, 0);
}

TEST(LandmarkEkf, EachMeasurementsOwnCovarianceWeighsIt) {
  // The robot believes it is at (0, 0, 0) (sigma 0.3 m); landmark 1 at (5, 0) reads 0.5 m nearer than predicted.
  LandmarkMap m;
  m.landmarks = {{1, 5, 0}};
  const auto xAfter = [&](std::optional<Eigen::Matrix2d> cov, UpdateStats* st = nullptr) {
    EkfLocalizer ekf(EkfConfig{}, nullptr, &m);
    ekf.reset({0, 0, 0}, Eigen::Vector3d(0.09, 0.09, 0.01).asDiagonal());
    const UpdateStats u = ekf.updateLandmarks({{1, 4.5, 0.0, cov}}, {}, 0.05, 0.01);
    if (st) *st = u;
    return ekf.pose().x;
  };
  // Declared sigma 0.05 m plus the default 10 % of the range; an own covariance is taken as it is.
  const double declared = xAfter(std::nullopt);
  const double tight = xAfter(Eigen::Vector2d(1e-6, 1e-4).asDiagonal().toDenseMatrix());
  const double loose = xAfter(Eigen::Vector2d(9.0, 1e-4).asDiagonal().toDenseMatrix());  // sigma 3 m
  EXPECT_NEAR(declared, 0.5 * 0.09 / (0.09 + 0.0025 + 0.45 * 0.45), 1e-3);
  EXPECT_NEAR(tight, 0.5, 1e-3);
  EXPECT_NEAR(loose, 0.5 * 0.09 / (0.09 + 9.0), 1e-3);
  // A covariance that is not positive definite is a counted rejection, not an update.
  UpdateStats st;
  EXPECT_EQ(xAfter(Eigen::Vector2d(-1.0, 1e-4).asDiagonal().toDenseMatrix(), &st), 0.0);
  EXPECT_EQ(st.rejected, 1);
  EXPECT_FALSE(st.applied);
}

TEST(DataAssociation, JcbbResolvesAmbiguityNnDoesNot) {
  // Two landmarks 0.5 m apart; the pose is uncertain in yaw, the robot observes both: NN, greedy on the
  // individual distances, may swap them, JCBB keeps the joint geometry.
  LandmarkMap m;
  m.landmarks = {{1, 5, 0.25}, {2, 5, -0.25}, {3, 3, 3}};
  AssociationProblem p;
  p.x = Pose2{0, 0, 0.08};  // true yaw 0; the filter believes 0.08
  p.P = Eigen::Vector3d(0.01, 0.01, std::pow(deg2rad(6), 2)).asDiagonal();
  p.R = Eigen::Vector2d(0.02 * 0.02, std::pow(deg2rad(0.5), 2)).asDiagonal();
  p.map = &m;
  const Pose2 truth{0, 0, 0};
  for (int l : {0, 1, 2}) {
    const Eigen::Vector2d z = predictRangeBearing(truth, {}, m.landmarks[size_t(l)].x, m.landmarks[size_t(l)].y);
    p.obs.push_back({-1, z(0), z(1)});
  }
  const std::vector<int> j = associateJcbb(p);
  EXPECT_EQ(j, (std::vector<int>{0, 1, 2}));
  int dof = 0;
  const double nis = jointNis(p, j, &dof);
  EXPECT_EQ(dof, 6);
  EXPECT_LT(nis, 16.8);  // chi2_6(0.99)
  // A clutter observation with no landmark nearby stays unassociated.
  p.obs.push_back({-1, 2.0, -1.5});
  EXPECT_EQ(associateJcbb(p).back(), -1);
  EXPECT_EQ(associateNearestNeighbour(p).back(), -1);
}

TEST(LandmarkMapFile, ReadsCsvAndRejectsGarbage) {
  const auto dir = amr::test::tempDir("loc_lm");
  {
    std::ofstream f(dir / "ok.csv");
    f << "id,x,y\n# comment\n1,2.5,3\n7, -1, 0.5\n";
  }
  const LandmarkMap m = readLandmarks(dir / "ok.csv");
  ASSERT_EQ(m.landmarks.size(), 2u);
  EXPECT_EQ(m.landmarks[1].id, 7);
  EXPECT_DOUBLE_EQ(m.landmarks[1].x, -1);
  EXPECT_EQ(m.indexOf(7), 1);
  {
    std::ofstream f(dir / "bad.csv");
    f << "1,2,3\n2,abc,3\n";
  }
  try {
    readLandmarks(dir / "bad.csv");
    FAIL();
  } catch (const BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readLandmarks(dir / "missing.csv"), BadInput);
  std::filesystem::remove_all(dir);
}
