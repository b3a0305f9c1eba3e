#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "amr/core/consistency.hpp"
#include "amr/localization/adaptive_motion_noise.hpp"
#include "amr/localization/ekf_localization.hpp"
#include "amr/localization/likelihood_field.hpp"
#include "amr/localization/localization_run.hpp"
#include "synthetic.hpp"

using namespace amr;
using namespace amr::localization;
using amr::maps::OccupancyGrid;

namespace {
struct RunResult {
  double ateRmse = 0, avgNees = 0, maxErr = 0;
  size_t steps = 0;
  long rejectedInvalid = 0, rejectedGated = 0;
  bool finite = true;
};

// The motion of a closed tour through the room from (2, 2, 0): toward each waypoint at 0.1 m per step (0.02 m while
// turning hard), at most 0.2 rad of turn per step.
std::vector<Pose2> roomTourIncrements() {
  const std::vector<std::pair<double, double>> wps = {{2, 2}, {10, 1.5}, {18, 1.5}, {18, 12}, {11, 6}, {5, 12}, {1.5, 7}, {2, 2}};
  std::vector<Pose2> incs;
  Pose2 truth{2, 2, 0};
  size_t wp = 1;
  for (int k = 0; k < 3000 && wp < wps.size(); ++k) {
    const double dx = wps[wp].first - truth.x, dy = wps[wp].second - truth.y;
    if (std::hypot(dx, dy) < 0.2) {
      ++wp;
      continue;
    }
    const double turn = std::clamp(wrapAngle(std::atan2(dy, dx) - truth.yaw), -0.2, 0.2);
    const Pose2 inc = unicyclePredict(Pose2{}, {std::abs(turn) > 0.15 ? 0.02 : 0.1, turn}, Integration::Exact);
    truth = truth.compose(inc);
    incs.push_back(inc);
  }
  return incs;
}

// A closed tour through the room; odometry with Gaussian noise; scans with noise, 10% NaN/negative beams,
// and a "person" (a 0.4 m disc not in the map) walking in front of the robot.
RunResult runRoom(Integration integ, const Pose2& initOffset, double initSx, double initSyawDeg, unsigned seed,
                  bool clutter) {
  const OccupancyGrid map = synth::roomMap();
  RayCaster rc(map);
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  const double sOdoXY = 0.005, sOdoYaw = deg2rad(0.3), sRange = 0.02;
  EkfConfig cfg;
  cfg.integration = integ;
  cfg.motion.a1 = cfg.motion.a2 = cfg.motion.a3 = cfg.motion.a4 = 0;
  cfg.motion.floorXY = sOdoXY * sOdoXY;
  cfg.motion.floorYaw = sOdoYaw * sOdoYaw;
  cfg.scan.rangeStd = 0.05;  // inflated over 0.02: beams are not independent (rasterised map)
  cfg.scan.maxBeams = 90;
  EkfLocalizer ekf(cfg, &rc);
  Pose2 truth{2, 2, 0};
  Eigen::Matrix3d P0 = Eigen::Vector3d(initSx * initSx, initSx * initSx, std::pow(deg2rad(initSyawDeg), 2)).asDiagonal();
  ekf.reset(truth.compose(initOffset), P0);
  RunResult out;
  double sumSq = 0, sumNees = 0;
  const std::vector<Pose2> incs = roomTourIncrements();
  for (size_t k = 0; k < incs.size(); ++k) {
    const Pose2& inc = incs[k];
    truth = truth.compose(inc);
    const Pose2 odo{inc.x + sOdoXY * N(rng), inc.y + sOdoXY * N(rng), inc.yaw + sOdoYaw * N(rng)};
    ekf.predictOdometry(odo);
    Scan s = synth::simulateScan(rc, truth, 361, kPi, 12, sRange, rng);
    if (clutter) {
      const double px = truth.x + 1.2 * std::cos(truth.yaw), py = truth.y + 1.2 * std::sin(truth.yaw);
      for (size_t b = 0; b < s.ranges.size(); ++b) {
        const double a = truth.yaw + s.angleStart + b * s.angleIncrement;
        // Ray-disc intersection with the person.
        const double ox = truth.x - px, oy = truth.y - py;
        const double bb = ox * std::cos(a) + oy * std::sin(a), cc = ox * ox + oy * oy - 0.04;
        const double disc = bb * bb - cc;
        if (disc > 0 && -bb - std::sqrt(disc) > 0) s.ranges[b] = std::min<float>(s.ranges[b], float(-bb - std::sqrt(disc)));
        const double u = U(rng);
        if (u < 0.05) s.ranges[b] = std::nanf("");
        else if (u < 0.1) s.ranges[b] = -1.0f;
      }
    }
    const UpdateStats st = ekf.updateScan(s);
    out.rejectedInvalid += st.byStatus[size_t(BeamStatus::Invalid)];
    out.rejectedGated += st.byStatus[size_t(BeamStatus::Gated)];
    const Pose2& e = ekf.pose();
    if (!std::isfinite(e.x) || !std::isfinite(e.y) || !std::isfinite(e.yaw)) out.finite = false;
    const double err = std::hypot(e.x - truth.x, e.y - truth.y);
    if (k >= 20) {  // after convergence from the perturbed start
      sumSq += err * err;
      sumNees += poseNees(e, truth, ekf.covariance());
      ++out.steps;
      out.maxErr = std::max(out.maxErr, err);
    }
  }
  out.ateRmse = std::sqrt(sumSq / double(out.steps));
  out.avgNees = sumNees / double(out.steps);
  return out;
}
}  // namespace

TEST(EkfLocalization, TracksRoomTourAllIntegrations) {
  for (Integration in : {Integration::Euler, Integration::RK2, Integration::Exact}) {
    const RunResult r = runRoom(in, Pose2{}, 0.05, 2, 42, false);
    ASSERT_TRUE(r.finite);
    EXPECT_GT(r.steps, 500u);
    EXPECT_LT(r.ateRmse, 0.03) << integrationName(in);
    EXPECT_LT(r.maxErr, 0.15) << integrationName(in);
    const auto band = averageNeesBand(3, r.steps, 0.05);
    std::cout << integrationName(in) << ": ATE RMSE " << r.ateRmse << " m, avg NEES " << r.avgNees << " (95% band "
              << band.first << ".." << band.second << ")\n";
    // Conservative (R inflated), never overconfident by more than the chi-square band allows.
    EXPECT_LT(r.avgNees, band.second) << integrationName(in);
  }
}

TEST(EkfLocalization, ConvergesFromLargeInitialErrorWithClutter) {
  // 0.3 m / 10 degrees off, a person in front of the robot, 10% NaN / negative beams.
  const RunResult r = runRoom(Integration::Exact, Pose2{0.25, -0.18, deg2rad(10)}, 0.3, 10, 7, true);
  ASSERT_TRUE(r.finite);
  EXPECT_LT(r.ateRmse, 0.05);
  EXPECT_GT(r.rejectedInvalid, 1000);  // NaN / negative beams are counted, not used
  EXPECT_GT(r.rejectedGated, 100);     // the person is gated out
}

TEST(EkfLocalization, InformationFormEqualsBatchEkf) {
  // One IEKF iteration in information form equals the textbook batch EKF update K = P H^T (H P H^T + R)^-1.
  const OccupancyGrid map = synth::roomMap();
  RayCaster rc(map);
  std::mt19937 rng(5);
  const Pose2 truth{6, 6, 0.4};
  Scan s = synth::simulateScan(rc, truth, 181, kPi, 12, 0.02, rng);
  EkfConfig cfg;
  cfg.scan.iterations = 1;
  cfg.scan.gateProb = 0.999999;
  cfg.scan.roughness = false;  // R = rangeStd^2 for every beam, as in the textbook update below
  EkfLocalizer ekf(cfg, &rc);
  const Pose2 x0{6.05, 5.97, 0.41};
  Eigen::Matrix3d P0 = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();
  ekf.reset(x0, P0);
  const UpdateStats st = ekf.updateScan(s);
  ASSERT_TRUE(st.applied);
  // Batch EKF over the same beams.
  std::vector<Eigen::RowVector3d> Hs;
  std::vector<double> nus;
  for (int k : selectBeams(s, cfg.scan)) {
    if (measuredStatus(s, k, cfg.scan) != BeamStatus::Used) continue;
    const BeamPrediction p = predictBeam(rc, x0, s, k, cfg.scan);
    if (p.status != BeamStatus::Used) continue;
    Hs.push_back(p.H);
    nus.push_back(s.ranges[size_t(k)] - p.predicted);
  }
  ASSERT_EQ(int(Hs.size()), st.used);
  Eigen::MatrixXd H(Hs.size(), 3);
  Eigen::VectorXd nu(Hs.size());
  for (size_t i = 0; i < Hs.size(); ++i) {
    H.row(Eigen::Index(i)) = Hs[i];
    nu(Eigen::Index(i)) = nus[i];
  }
  const double R = beamVariance(1, cfg.scan);
  const Eigen::MatrixXd S = H * P0 * H.transpose() + R * Eigen::MatrixXd::Identity(H.rows(), H.rows());
  const Eigen::MatrixXd K = P0 * H.transpose() * S.inverse();
  const Eigen::Vector3d dx = K * nu;
  const Eigen::Matrix3d P1 = (Eigen::Matrix3d::Identity() - K * H) * P0;
  EXPECT_NEAR(ekf.pose().x, x0.x + dx(0), 1e-9);
  EXPECT_NEAR(ekf.pose().y, x0.y + dx(1), 1e-9);
  EXPECT_NEAR(ekf.pose().yaw, x0.yaw + dx(2), 1e-9);
  EXPECT_LT((ekf.covariance() - P1).norm(), 1e-9);
  EXPECT_NEAR(st.nis, nu.dot(S.ldlt().solve(nu)), 1e-6 * st.nis);
  EXPECT_EQ(st.dof, st.used);
}

TEST(EkfLocalization, BadInputsNeverGiveNaN) {
  const OccupancyGrid map = synth::roomMap();
  RayCaster rc(map);
  std::mt19937 rng(9);
  EkfConfig cfg;
  EkfLocalizer ekf(cfg, &rc);
  Scan s = synth::simulateScan(rc, Pose2{6, 6, 0}, 181, kPi, 12, 0.02, rng);
  // Robot outside the map: every beam is rejected, the pose stays as predicted.
  ekf.reset(Pose2{-50, -50, 0}, Eigen::Matrix3d::Identity() * 0.01);
  UpdateStats st = ekf.updateScan(s);
  EXPECT_FALSE(st.applied);
  EXPECT_EQ(st.used, 0);
  EXPECT_EQ(st.byStatus[size_t(BeamStatus::PredictedOutside)] + st.byStatus[size_t(BeamStatus::NoReturn)] +
                st.byStatus[size_t(BeamStatus::DepthEdge)],
            181);
  EXPECT_DOUBLE_EQ(ekf.pose().x, -50);
  // Inside an obstacle (the box at 4..5 x 3..5).
  ekf.reset(Pose2{4.5, 4, 0}, Eigen::Matrix3d::Identity() * 1e-4);
  st = ekf.updateScan(s);
  EXPECT_FALSE(st.applied);
  EXPECT_TRUE(std::isfinite(ekf.pose().x));
  // All beams NaN or negative.
  Scan bad = s;
  for (size_t i = 0; i < bad.ranges.size(); ++i) bad.ranges[i] = i % 2 ? std::nanf("") : -3.0f;
  ekf.reset(Pose2{6, 6, 0}, Eigen::Matrix3d::Identity() * 0.01);
  st = ekf.updateScan(bad);
  EXPECT_FALSE(st.applied);
  EXPECT_EQ(st.byStatus[size_t(BeamStatus::Invalid)], 181);
  // NaN odometry is ignored.
  ekf.predictOdometry(Pose2{std::nan(""), 0, 0});
  EXPECT_DOUBLE_EQ(ekf.pose().x, 6);
}

TEST(EkfLocalization, PriorInsideAWallIsPulledOut) {
  // The prior lies 0.3 m inside the box at 4..5 x 3..5 (no beam can be predicted from there); the robot is in
  // front of it. The multi-start must not keep the prior for lack of evidence: a pose inside an obstacle costs
  // the gate per measured beam, so a start in free space wins and the update converges to the truth.
  const OccupancyGrid map = synth::roomMap();
  RayCaster rc(map);
  std::mt19937 rng(5);
  EkfConfig cfg;
  cfg.scan.yawSearch = 2;
  cfg.scan.positionSearch = true;
  cfg.scan.rangeStd = 0.02;
  const Pose2 truth{3.7, 4.0, 0.1};
  const Scan s = synth::simulateScan(rc, truth, 181, kPi, 12, 0.02, rng);
  EkfLocalizer ekf(cfg, &rc);
  ekf.reset(Pose2{4.3, 4.0, 0.1}, Eigen::Vector3d(0.09, 0.09, 0.001).asDiagonal());
  ASSERT_EQ(rc.stateAt(4.3, 4.0), 1);
  UpdateStats st;
  for (int k = 0; k < 3; ++k) st = ekf.updateScan(s);
  EXPECT_TRUE(st.applied);
  EXPECT_NEAR(ekf.pose().x, truth.x, 0.02);
  EXPECT_NEAR(ekf.pose().y, truth.y, 0.02);
  EXPECT_NEAR(ekf.pose().yaw, truth.yaw, 0.01);
}

TEST(LikelihoodFieldUpdate, EndpointsBehindAThickWallAreLeftOut) {
  // A 0.5 m thick wall at x = 6 .. 6.5 in front of the robot at (4, 3). From a prior 0.45 m ahead of the truth the
  // endpoints lie past the wall's middle: the field, which scores endpoints without their rays, draws them to the
  // far face (x = 4.475, a perfect fit); the behind-surface check rejects every one of them and keeps the prior.
  OccupancyGrid map(200, 120, 0.05, Pose2{0, 0, 0}, OccupancyGrid::kFree);
  synth::fillRect(map, 6.0, 0, 6.5, 6, OccupancyGrid::kOccupied);
  RayCaster rc(map);
  const LikelihoodField field(map, 1.0);
  std::mt19937 rng(3);
  const Scan s = synth::simulateScan(rc, Pose2{4, 3, 0}, 61, kPi / 2, 10, 0.005, rng);
  EkfConfig cfg = defaultEkfConfig();
  cfg.scan.yawSearch = 0;
  cfg.scan.learnFieldBias = false;
  for (const bool reject : {false, true}) {
    cfg.scan.rejectBehindSurface = reject;
    EkfLocalizer ekf(cfg, &rc);
    ekf.setLikelihoodField(&field);
    ekf.reset(Pose2{4.45, 3, 0}, Eigen::Vector3d(0.04, 0.04, 1e-4).asDiagonal());
    const UpdateStats st = ekf.updateScan(s);
    const int behind = st.byStatus[size_t(BeamStatus::BehindSurface)];
    if (reject) {
      EXPECT_EQ(behind, 61);
      EXPECT_FALSE(st.applied);
      EXPECT_EQ(ekf.pose().x, 4.45);
    } else {
      EXPECT_EQ(behind, 0);
      EXPECT_TRUE(st.applied);
      EXPECT_NEAR(ekf.pose().x, 4.475, 0.015);  // the far face
    }
  }
  // From the truth nothing is rejected: the endpoints lie on the near face, the field falls along the rays.
  cfg.scan.rejectBehindSurface = true;
  EkfLocalizer ekf(cfg, &rc);
  ekf.setLikelihoodField(&field);
  ekf.reset(Pose2{4.02, 3, 0}, Eigen::Vector3d(0.04, 0.04, 1e-4).asDiagonal());
  const UpdateStats st = ekf.updateScan(s);
  EXPECT_EQ(st.byStatus[size_t(BeamStatus::BehindSurface)], 0);
  EXPECT_NEAR(ekf.pose().x, 4.0, 0.03);
}

// The range bias (ScanModelConfig::learnRangeBias, on in the defaults) on a tour of the room, 181 beams over the
// front half plane: ranges 3 cm too long are found as such, and tracked better than by the surfaces' offset alone
// (which fits one incidence only and, with the scan looking forward, pulls the pose back); exact ranges give no bias.
TEST(LikelihoodFieldUpdate, LearnsARangeBiasApartFromThePose) {
  const OccupancyGrid map = synth::roomMap();
  const RayCaster rc(map);
  const LikelihoodField field(map);
  const std::vector<Pose2> incs = roomTourIncrements();
  const auto tour = [&](double bias, bool learn, double& learnt) {
    EkfConfig cfg = defaultEkfConfig();
    cfg.scan.learnRangeBias = learn;
    EkfLocalizer ekf(cfg, &rc);
    ekf.setLikelihoodField(&field);
    std::mt19937 rng(8);
    std::normal_distribution<double> N(0, 1);
    Pose2 truth{2, 2, 0};
    ekf.reset(truth, Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal());
    double sumSq = 0;
    int n = 0;
    for (size_t k = 0; k < incs.size(); ++k) {
      const Pose2& inc = incs[k];
      truth = truth.compose(inc);
      ekf.predictOdometry({inc.x + 0.005 * N(rng), inc.y + 0.005 * N(rng), inc.yaw + 0.005 * N(rng)});
      Scan s = synth::simulateScan(rc, truth, 181, kPi, 12, 0.01, rng);
      for (auto& r : s.ranges)
        if (r < 12) r += float(bias);
      ekf.updateScan(s);
      const double e = std::hypot(ekf.pose().x - truth.x, ekf.pose().y - truth.y);
      if (k >= 50) sumSq += e * e, ++n;
    }
    learnt = ekf.rangeBias();
    return std::sqrt(sumSq / n);
  };
  double learnt = 0, unused = 0;
  const double exact = tour(0.0, true, learnt);
  std::cout << "exact ranges: ATE " << exact << " m, range bias " << learnt << " m\n";
  EXPECT_LT(std::abs(learnt), 0.005);
  const double withBias = tour(0.03, true, learnt), without = tour(0.03, false, unused);
  std::cout << "ranges 3 cm long: ATE " << withBias << " m, range bias " << learnt << " m; without it " << without
            << " m\n";
  EXPECT_NEAR(learnt, 0.03, 0.008);
  EXPECT_LT(withBias, without);
}

TEST(LikelihoodFieldUpdate, TheScansInformationFollowsItsOwnNoise) {
  // One update in the room from a broad prior, 50 noise draws at each of two range sigmas. With the scan's
  // information from its residuals (and no map error), the posterior covariance scales with the noise's variance
  // and matches the estimates' scatter; from the field's fixed sigma it is the same whatever the noise.
  const OccupancyGrid map = synth::roomMap();
  RayCaster rc(map);
  const LikelihoodField field(map, 1.0);
  const Pose2 truth{8, 6, 0.3};
  for (const ScanInformationModel model : {ScanInformationModel::Residuals, ScanInformationModel::FieldStd}) {
    EkfConfig cfg = defaultEkfConfig();
    cfg.scan.yawSearch = 0;
    cfg.scan.scanInformation = model;
    cfg.scan.mapErrorStd = 0;
    double meanTrace[2] = {0, 0}, scatterTrace[2] = {0, 0};
    for (int level = 0; level < 2; ++level) {
      const double sigma = level == 0 ? 0.005 : 0.03;
      std::mt19937 rng(7);
      std::vector<Eigen::Vector2d> est;
      // Our caster's hits lie on the cells' faces, half a cell from the field's zero level: 40 updates learn that
      // offset first (ScanModelConfig::learnFieldBias).
      EkfLocalizer ekf(cfg, &rc);
      ekf.setLikelihoodField(&field);
      for (int k = 0; k < 40; ++k) {
        ekf.reset(truth, Eigen::Vector3d(0.09, 0.09, 0.01).asDiagonal());
        ekf.updateScan(synth::simulateScan(rc, truth, 181, kPi, 10, sigma, rng));
      }
      for (int draw = 0; draw < 50; ++draw) {
        const Scan s = synth::simulateScan(rc, truth, 181, kPi, 10, sigma, rng);
        ekf.reset(truth, Eigen::Vector3d(0.09, 0.09, 0.01).asDiagonal());
        ASSERT_TRUE(ekf.updateScan(s).applied);
        meanTrace[level] += (ekf.covariance()(0, 0) + ekf.covariance()(1, 1)) / 50;
        est.emplace_back(ekf.pose().x, ekf.pose().y);
      }
      Eigen::Vector2d mu = Eigen::Vector2d::Zero();
      for (const auto& e : est) mu += e / 50.0;
      for (const auto& e : est) scatterTrace[level] += (e - mu).squaredNorm() / 49;
    }
    const double ratio = meanTrace[1] / meanTrace[0];
    if (model == ScanInformationModel::Residuals) {
      EXPECT_GT(ratio, 10) << "(0.03 / 0.005)^2 = 36, less the map's own residuals at the low noise";
      std::cout << "covariance ratio " << ratio << ", covariance / scatter " << meanTrace[1] / scatterTrace[1] << "\n";
      EXPECT_LT(ratio, 40);
      EXPECT_GT(meanTrace[1] / scatterTrace[1], 0.5);
      EXPECT_LT(meanTrace[1] / scatterTrace[1], 2.0);
    } else {
      EXPECT_NEAR(ratio, 1.0, 0.15);
      EXPECT_GT(meanTrace[1] / scatterTrace[1], 5.0) << "0.1 m per beam overstates 0.03 m";
    }
  }
}

TEST(ScanModel, BeamsOnASilhouetteAreRejectedAsDepthEdges) {
  // A scan of the room from (6, 6) facing the box at 4..5 x 3..5 (behind it the wall at x = 0): the beams next to
  // the box's silhouette see a jump of metres to their neighbours and are rejected; beams on the box face are not.
  const OccupancyGrid map = synth::roomMap();
  RayCaster rc(map);
  std::mt19937 rng(3);
  const Scan s = synth::simulateScan(rc, Pose2{6, 4, kPi}, 361, kPi, 12, 0.01, rng);
  ScanModelConfig c;
  int edges = 0, onBox = 0;
  for (int k = 0; k < int(s.ranges.size()); ++k) {
    const BeamStatus b = measuredStatus(s, k, c);
    edges += b == BeamStatus::DepthEdge;
    // Beams that hit the box face x = 5 (range 1 / cos) well inside its extent |dy| < 0.8.
    const double a = s.angleStart + k * s.angleIncrement;  // relative to heading pi
    if (std::abs(std::tan(a)) < 0.8) {
      ++onBox;
      EXPECT_EQ(b, BeamStatus::Used) << "beam " << k;
    }
  }
  EXPECT_GE(edges, 2);   // both silhouettes of the box
  EXPECT_LE(edges, 12);  // and not much else (the room is otherwise smooth at this range)
  EXPECT_GT(onBox, 100);
  c.rejectDepthEdges = false;
  for (int k = 0; k < int(s.ranges.size()); ++k) EXPECT_NE(measuredStatus(s, k, c), BeamStatus::DepthEdge);
}

TEST(ScanModel, RoughnessIsZeroOnAStraightWallAndExactOnAJump) {
  // roughnessVariance: ~0 on the average over beams that see a straight wall (the second difference is then
  // noise only, which the formula removes), and the analytic value on a made-up spike.
  const OccupancyGrid map = synth::roomMap();
  RayCaster rc(map);
  std::mt19937 rng(8);
  ScanModelConfig c;
  c.rangeStd = 0.01;
  // Facing the wall x = 20 from (17, 11) with a 60 deg field: only that wall.
  const Scan wall = synth::simulateScan(rc, Pose2{17, 11, 0}, 121, kPi / 3, 12, 0.01, rng);
  double sum = 0;
  int n = 0;
  for (int k = 1; k + 1 < int(wall.ranges.size()); ++k, ++n) sum += roughnessVariance(wall, k, c);
  EXPECT_LT(sum / n, 0.5 * 0.01 * 0.01);  // less than half the sensor variance on average
  // The analytic value: beams k-1, k, k+1 at ranges 1, 3, 1 -> d = -4, (16 - 6 sigma^2) / 6.
  Scan s3 = wall;
  s3.ranges = {1.0f, 3.0f, 1.0f};
  EXPECT_NEAR(roughnessVariance(s3, 1, c), (16 - 6e-4) / 6, 1e-6);
  EXPECT_EQ(roughnessVariance(s3, 0, c), 0.0);  // scan ends
  s3.ranges[0] = std::nanf("");
  EXPECT_EQ(roughnessVariance(s3, 1, c), 0.0);  // a neighbour without a range
}

TEST(EkfLocalization, DivergenceWatchFires) {
  // A scan from a different place than the filter believes, with tiny covariance: NIS stays far above
  // its bound; after divergenceSteps updates the watch fires.
  const OccupancyGrid map = synth::roomMap();
  RayCaster rc(map);
  std::mt19937 rng(1);
  EkfConfig cfg;
  cfg.divergenceSteps = 5;
  cfg.scan.gateProb = 1 - 1e-12;  // let the wrong beams in
  EkfLocalizer ekf(cfg, &rc);
  const Scan s = synth::simulateScan(rc, Pose2{10, 7, 0}, 181, kPi, 12, 0.02, rng);
  EkfLocalizer e2(cfg, &rc);
  e2.reset(Pose2{10.15, 6.9, 0.03}, Eigen::Matrix3d::Identity() * 1e-9);
  int fired = -1;
  for (int k = 0; k < 6; ++k) {
    e2.predict(UnicycleControl{0, 0});
    const UpdateStats st = e2.updateScan(s);
    EXPECT_TRUE(st.applied);
    EXPECT_TRUE(st.nisAboveBound) << k << " nis " << st.nis << " dof " << st.dof << " x " << e2.pose().x;
    if (e2.diverging() && fired < 0) fired = k;
  }
  EXPECT_EQ(fired, 4);
}


// Likelihood field surfaces: an unknown region wider than 2 x 2 cells bounds free space like a wall (a ray-cast
// simulator stops at it), a one-cell unknown speck between the beams of a map from scans does not.
TEST(LikelihoodFieldSurfaces, LargeUnknownRegionsAreSurfacesSpecksAreNot) {
  // 4 m x 2 m of free 0.05 m cells; an unknown block over x >= 3 m; a one-cell unknown speck at (1.025, 1.025).
  OccupancyGrid map(80, 40, 0.05, {}, OccupancyGrid::kFree);
  for (int r = 0; r < 40; ++r)
    for (int c = 60; c < 80; ++c) map.at(c, r) = OccupancyGrid::kUnknown;
  map.at(20, 20) = OccupancyGrid::kUnknown;
  const LikelihoodField field(map, 1.0);
  // Half a cell in front of the block's border cells' centres = on the face of the block: half a cell away.
  EXPECT_NEAR(field.value(3.0, 0.6), 0.025, 0.005);
  EXPECT_NEAR(field.value(2.5, 0.6), 0.525, 0.01);  // 0.5 m further out
  // The speck is no surface: the field there is far from zero (nothing occupied within the 1 m clamp but the block).
  EXPECT_GT(field.value(1.025, 1.025), 0.9);
  // Unknown never a surface: the block is open space as well.
  const LikelihoodField open(map, 1.0, -1);
  EXPECT_GT(open.value(3.0, 0.6), 0.9);
}

// The field's bicubic interpolation (float lanes) against Catmull-Rom convolution in double precision on the
// same samples (read back at the cell centres, where the interpolant equals them), value and gradient, at random
// points of a map with a rotated origin.
TEST(LikelihoodFieldSurfaces, InterpolationEqualsCatmullRomInDouble) {
  OccupancyGrid map = synth::roomMap();
  const Pose2 o{-3.2, 1.7, 0.4};
  map.setOrigin(o);
  const LikelihoodField field(map, 1.0);
  const double res = map.resolution(), c = std::cos(o.yaw), s = std::sin(o.yaw);
  const auto world = [&](double gx, double gy) {  // grid coordinates (cells) to world
    return std::pair<double, double>{o.x + res * (c * gx - s * gy), o.y + res * (s * gx + c * gy)};
  };
  const auto sample = [&](int q, int r) {
    if (q < 0 || r < 0 || q >= map.width() || r >= map.height()) return field.maxDistance();
    const auto [x, y] = world(q + 0.5, r + 0.5);
    return field.value(x, y);
  };
  const auto kernel = [](double t, int i, bool d) {  // Keys' a = -1/2 weights of samples -1..2 and derivatives
    const double t2 = t * t, t3 = t2 * t;
    const double w[4] = {0.5 * (-t3 + 2 * t2 - t), 0.5 * (3 * t3 - 5 * t2 + 2), 0.5 * (-3 * t3 + 4 * t2 + t),
                         0.5 * (t3 - t2)};
    const double dw[4] = {0.5 * (-3 * t2 + 4 * t - 1), 0.5 * (9 * t2 - 10 * t), 0.5 * (-9 * t2 + 8 * t + 1),
                          0.5 * (3 * t2 - 2 * t)};
    return d ? dw[i] : w[i];
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> Ux(1.5, map.width() - 2.5), Uy(1.5, map.height() - 2.5);
  double maxErr = 0, maxGradErr = 0;
  for (int n = 0; n < 2000; ++n) {
    const double gx = Ux(rng), gy = Uy(rng);
    const double u = gx - 0.5, v = gy - 0.5;
    const int iu = int(std::floor(u)), iv = int(std::floor(v));
    double ref = 0, du = 0, dv = 0;
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        const double f = sample(iu - 1 + i, iv - 1 + j);
        ref += kernel(u - iu, i, false) * kernel(v - iv, j, false) * f;
        du += kernel(u - iu, i, true) * kernel(v - iv, j, false) * f;
        dv += kernel(u - iu, i, false) * kernel(v - iv, j, true) * f;
      }
    const auto [x, y] = world(gx, gy);
    double fx = 0, fy = 0;
    maxErr = std::max(maxErr, std::abs(field.value(x, y, &fx, &fy) - ref));
    maxGradErr = std::max({maxGradErr, std::abs(fx - (c * du - s * dv) / res), std::abs(fy - (s * du + c * dv) / res)});
  }
  EXPECT_LT(maxErr, 1e-6);      // m
  EXPECT_LT(maxGradErr, 2e-5);  // per m (the derivative of a 0.05 m cell's float samples)
}

// correctionNis: for a consistent linear-Gaussian update the correction d = x+ - x- has covariance P- - P+, so the
// statistic has mean 3 (seeded draws; the standard error of the mean of 20000 chi-square(3) draws is 0.017).
TEST(AdaptiveMotionNoise, CorrectionNisHasMeanThreeForAConsistentUpdate) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n01;
  Eigen::Matrix3d Pm, R;
  Pm << 0.04, 0.01, 0.002, 0.01, 0.03, -0.001, 0.002, -0.001, 0.01;
  R << 0.01, 0.002, 0, 0.002, 0.02, 0.001, 0, 0.001, 0.005;
  const Eigen::Matrix3d Lp = Pm.llt().matrixL(), Lr = R.llt().matrixL();
  const Eigen::Matrix3d K = Pm * (Pm + R).inverse(), Pp = (Eigen::Matrix3d::Identity() - K) * Pm;
  double sum = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = Lp * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));  // truth about the prior mean 0
    const Eigen::Vector3d z = x + Lr * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    const Eigen::Vector3d d = K * z;  // the correction of the prior mean 0
    sum += localization::correctionNis({d(0), d(1), d(2)}, {}, Pm, Pp);
  }
  EXPECT_NEAR(sum / n, 3.0, 0.06);
  EXPECT_TRUE(std::isnan(localization::correctionNis({1, 1, 1}, {}, Pp, Pm)));  // P- - P+ not PD
}
