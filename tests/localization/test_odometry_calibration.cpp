// Online odometry scales (amr/localization/odometry_calibration.hpp): learnt from landmark updates, they
// shorten the dead reckoning of a stretch without landmarks; with unbiased odometry they stay near 1.
#include <gtest/gtest.h>

#include <random>

#include "amr/localization/ekf_localization.hpp"
#include "amr/localization/odometry_calibration.hpp"
#include "synthetic.hpp"

using namespace amr;
using namespace amr::localization;

namespace {
struct TourResult {
  double blindRmse;      // position error over the steps without landmarks
  Eigen::Vector2d k;     // the learnt scales at the end
};

// A robot whose true motion is (trueKs * translation, trueKt * rotation) of what its odometry reports tours 20
// landmarks; after step 500 it sees none for 150 steps.
TourResult tour(double trueKs, double trueKt, bool calibrate, unsigned seed) {
  const LandmarkMap map = synth::gridLandmarks();
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  const double sR = 0.05, sB = deg2rad(1.0), sOdo = 0.005, sOdoYaw = deg2rad(0.3);
  EkfConfig cfg;
  cfg.motion = {0.01, 0.0005, 0.001, 0.01, sOdo * sOdo, sOdoYaw * sOdoYaw};
  cfg.odometryCalibration.enabled = calibrate;
  EkfLocalizer ekf(cfg, nullptr, &map);
  Pose2 truth{1, 1, 0.3};
  ekf.reset(truth, Eigen::Matrix3d::Identity() * 1e-3);
  const Pose2 sensor{0.1, 0, 0};
  double sumSq = 0;
  int blind = 0;
  for (int k = 0; k < 650; ++k) {
    Pose2 reported{0.08, 0, 0.04 * std::sin(k * 0.02)};
    reported.yaw = synth::turnInsideLandmarkArea(truth, reported.yaw);
    // The true arc: trueKs times as long, turning trueKt times as much (its chord turns by half the turn).
    const double th = trueKt * reported.yaw, len = trueKs * reported.x;
    truth = truth.compose(Pose2{len * std::cos(th / 2), len * std::sin(th / 2), th});
    // The odometry reports the commanded arc, with a little encoder noise.
    ekf.predictOdometry({reported.x * std::cos(reported.yaw / 2) + sOdo * N(rng),
                         reported.x * std::sin(reported.yaw / 2) + sOdo * N(rng), reported.yaw + sOdoYaw * N(rng)});
    if (k < 500) {
      ekf.updateLandmarks(synth::observeLandmarks(truth, sensor, map, sR, sB, rng), sensor, sR, sB);
    } else {
      const double e = std::hypot(ekf.pose().x - truth.x, ekf.pose().y - truth.y);
      sumSq += e * e;
      ++blind;
    }
  }
  return {std::sqrt(sumSq / blind), ekf.odometryCalibration().scales()};
}
}  // namespace

TEST(OdometryCalibration, LearnsTheScalesAndShortensTheBlindStretch) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const TourResult cal = tour(0.92, 0.88, true, seed), plain = tour(0.92, 0.88, false, seed);
    EXPECT_NEAR(cal.k(0), 0.92, 0.02) << "seed " << seed;
    EXPECT_NEAR(cal.k(1), 0.88, 0.03) << "seed " << seed;
    // 150 steps (12 m) of dead reckoning: 8 % too long and 12 % too much turn without the scales (seeds 1-3:
    // 0.05 / 0.32 / 0.22 m against 1.12 / 0.75 / 0.88 m; what is left is the heading error when the landmarks end).
    EXPECT_LT(cal.blindRmse, 0.5 * plain.blindRmse) << "seed " << seed << ": " << cal.blindRmse << " vs " << plain.blindRmse;
  }
}

TEST(OdometryCalibration, StaysNearOneOnUnbiasedOdometry) {
  for (unsigned seed : {4u, 5u}) {
    const TourResult cal = tour(1, 1, true, seed), plain = tour(1, 1, false, seed);
    EXPECT_NEAR(cal.k(0), 1, 0.02) << "seed " << seed;
    EXPECT_NEAR(cal.k(1), 1, 0.03) << "seed " << seed;
    EXPECT_LT(cal.blindRmse, plain.blindRmse + 0.05) << "seed " << seed;
  }
}

TEST(OdometryCalibration, AResetForgetsTheCorrelationButKeepsTheScales) {
  OdometryCalibration c;
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * 1e-4;
  c.predict({0, 0, 0}, {1, 0, 0}, P);
  // The translation scale's prior (sigma 0.03) enters the pose covariance along the motion: 0.03^2 * 1^2.
  EXPECT_NEAR(P(0, 0), 1e-4 + 0.0009, 1e-12);
  EXPECT_NEAR(P(1, 1), 1e-4, 1e-12);
  // A pose measurement that says the robot went 0.9 m moves k_s toward 0.9.
  const Eigen::Matrix3d Pbar = P;
  Eigen::Matrix3d Ppost = Pbar;
  Ppost(0, 0) = 1e-4;
  c.update(Pbar, Eigen::Vector3d(-0.1 * 0.0009 / (0.0009 + 1e-4), 0, 0), Ppost);
  EXPECT_LT(c.scales()(0), 0.95);
  EXPECT_NEAR(c.scales()(1), 1, 1e-12);
  const Eigen::Vector2d k = c.scales();
  c.forgetCorrelation();
  c.update(Ppost, Eigen::Vector3d(0.5, 0.5, 0.1), Ppost * 0.5);  // no cross-covariance: the scales stay
  EXPECT_EQ(c.scales(), k);
}
