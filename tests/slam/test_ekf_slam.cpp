#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "amr/core/consistency.hpp"
#include "amr/core/tum.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/eval/landmark_metrics.hpp"
#include "amr/io/simulator.hpp"
#include "amr/slam/association_scoring.hpp"
#include "amr/slam/ekf_slam.hpp"

using namespace amr;
using namespace amr::slam;
using localization::RangeBearingObs;

namespace {

struct RunResult {
  double lmRmse = 0, ateRmse = 0, meanNees = 0, minEig = 1, rangeBias = 0, rangeBiasStd = 0;
  Eigen::Vector2d odometryScales{1, 1}, odometryScalesStd{0, 0};
  AssociationScore score;
  size_t mapSize = 0;
  bool healthy = true;
  int nodeLimits = 0;
  long guardChecks = 0, guardRepairs = 0;
};

struct Log {
  std::vector<io::RawlogStep> steps;
  std::vector<StampedPose2> truth;
  std::vector<Landmark> landmarks;
};

// Simulated 40-landmark world (as `amr-simulate landmarks --random 40 --area 0,20,0,14`), seeded; landmarks at
// least `minSeparation` apart (closer pairs are not resolvable with 5 cm / 1 deg noise at 6 m).
Log simLog(bool knownIds, size_t steps = 800, uint64_t seed = 7, double minSeparation = 0.8) {
  const double area[4] = {0, 20, 0, 14};
  io::Rng lr(seed ^ 0x9e3779b97f4a7c15ull);
  Log L;
  while (L.landmarks.size() < 40) {
    const Landmark c = io::randomLandmarks(1, area, lr).front();
    bool ok = true;
    for (const auto& l : L.landmarks) ok = ok && std::hypot(l.x - c.x, l.y - c.y) >= minSeparation;
    if (ok) L.landmarks.push_back({int(L.landmarks.size()), c.x, c.y});
  }
  io::LandmarkSimOptions o;
  o.steps = steps;
  o.seed = seed;
  o.knownIds = knownIds;
  o.sensorPose = {0.1, 0.05, 0};
  auto sim = io::simulateLandmarks(L.landmarks, area, o);
  L.steps = std::move(sim.steps);
  L.truth = std::move(sim.truth);
  return L;
}

// The bundled `amr-simulate landmarks --ids unknown` dataset (datasets/README.md).
Log bundledUnknown() {
  const std::string d = std::string(AMR_SOURCE_DIR) + "/datasets/landmarks_unknown_ids";
  return {io::readRawlog(d + ".rawlog"), readTum(d + ".gt.tum"), readLandmarksCsv(d + ".landmarks.csv")};
}

RunResult runLog(const Log& log, Association assoc, RobotModel robot = RobotModel::Unicycle,
                 EkfSlamConfig cfg = EkfSlamConfig{}) {
  const auto& truth = log.landmarks;
  bool knownIds = false;
  for (const auto& s : log.steps)
    for (const auto& sc : s.landmarks)
      for (const auto& it : sc.items) knownIds = knownIds || it.id >= 0;
  cfg.robot = robot;
  cfg.association = assoc;
  EkfSlam slam(cfg);
  slam.reset(log.truth.front().pose);
  RunResult r;
  double se = 0, nees = 0;
  size_t n = 0;
  std::vector<ObservationRecord> recs;
  for (size_t k = 0; k < log.steps.size(); ++k) {
    const auto& s = log.steps[k];
    if (k > 0) {
      const auto& od = s.odometry;
      slam.predict(od ? &od->delta : nullptr, od && od->covariance ? &*od->covariance : nullptr);
    }
    for (const auto& sc : s.landmarks) {
      std::vector<RangeBearingObs> obs;
      for (const auto& it : sc.items) obs.push_back({it.id, it.range, it.bearing});
      const SlamStepStats st = slam.update(obs, sc.sensorPose, sc.rangeStd, sc.bearingStd, sc.maxRange, sc.fieldOfView);
      r.nodeLimits += st.jcbbNodeLimit;
      for (size_t j = 0; j < obs.size(); ++j)
        recs.push_back({trueLandmarkOf(obs[j], log.truth[k].pose, sc.sensorPose, truth, 0.5), st.landmarkIds[j]});
    }
    const Pose2 e = slam.pose(), t = log.truth[k].pose;
    se += std::pow(e.x - t.x, 2) + std::pow(e.y - t.y, 2);
    if (robot == RobotModel::Unicycle && k > 0) nees += poseNees(e, t, slam.poseCovariance());
    ++n;
    r.healthy = r.healthy && slam.healthy();
  }
  r.guardChecks = slam.covarianceGuard().checks;
  r.guardRepairs = slam.covarianceGuard().repairs;
  r.ateRmse = std::sqrt(se / double(n));
  r.meanNees = nees / double(n - 1);
  std::vector<Landmark> est;
  for (const auto& l : slam.landmarks()) est.push_back({l.id, l.m(0), l.m(1)});
  eval::LandmarkOptions lo;
  lo.align = eval::Alignment::None;
  lo.useIds = knownIds;
  r.lmRmse = eval::evaluateLandmarks(est, truth, lo).rmse;
  r.score = scoreAssociation(recs);
  r.mapSize = est.size();
  r.rangeBias = slam.rangeBias();
  r.rangeBiasStd = std::sqrt(slam.rangeBiasVariance());
  r.odometryScales = slam.odometryScales();
  r.odometryScalesStd = slam.odometryScalesCovariance().diagonal().cwiseSqrt();
  const Eigen::MatrixXd P = slam.covariance();
  r.minEig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues().minCoeff();
  return r;
}

}  // namespace

TEST(LandmarkModel, InverseModelAndJacobiansMatchNumeric) {
  const Pose2 x{1, 2, 0.7}, sensor{0.3, -0.1, 0.2};
  const double r = 4.2, b = -0.6;
  Eigen::Matrix<double, 2, 3> Gx;
  Eigen::Matrix2d Gz, Hm;
  const Eigen::Vector2d m = localization::inverseRangeBearing(x, sensor, r, b, &Gx, &Gz);
  // Round trip through the forward model.
  Eigen::Matrix<double, 2, 3> H;
  const Eigen::Vector2d z = localization::predictRangeBearing(x, sensor, m(0), m(1), &H, &Hm);
  EXPECT_NEAR(z(0), r, 1e-12);
  EXPECT_NEAR(z(1), b, 1e-12);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Pose2 a = x, c = x;
    (i == 0 ? a.x : i == 1 ? a.y : a.yaw) += h;
    (i == 0 ? c.x : i == 1 ? c.y : c.yaw) -= h;
    const Eigen::Vector2d d = (localization::inverseRangeBearing(a, sensor, r, b) -
                               localization::inverseRangeBearing(c, sensor, r, b)) / (2 * h);
    EXPECT_NEAR(d(0), Gx(0, i), 1e-6);
    EXPECT_NEAR(d(1), Gx(1, i), 1e-6);
  }
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d d = (localization::inverseRangeBearing(x, sensor, r + (i == 0) * h, b + (i == 1) * h) -
                               localization::inverseRangeBearing(x, sensor, r - (i == 0) * h, b - (i == 1) * h)) / (2 * h);
    EXPECT_NEAR(d(0), Gz(0, i), 1e-6);
    EXPECT_NEAR(d(1), Gz(1, i), 1e-6);
    const Eigen::Vector2d zp = localization::predictRangeBearing(x, sensor, m(0) + (i == 0) * h, m(1) + (i == 1) * h);
    const Eigen::Vector2d zm = localization::predictRangeBearing(x, sensor, m(0) - (i == 0) * h, m(1) - (i == 1) * h);
    EXPECT_NEAR((zp(0) - zm(0)) / (2 * h), Hm(0, i), 1e-6);
    EXPECT_NEAR(wrapAngle(zp(1) - zm(1)) / (2 * h), Hm(1, i), 1e-6);
  }
  // SE(2) composition Jacobians.
  const Pose2 d{0.4, -0.2, 0.3};
  Eigen::Matrix3d Ja, Jb;
  localization::composeJacobians(x, d, &Ja, &Jb);
  for (int i = 0; i < 3; ++i) {
    Pose2 a = x, c = x, da = d, dc = d;
    (i == 0 ? a.x : i == 1 ? a.y : a.yaw) += h;
    (i == 0 ? c.x : i == 1 ? c.y : c.yaw) -= h;
    (i == 0 ? da.x : i == 1 ? da.y : da.yaw) += h;
    (i == 0 ? dc.x : i == 1 ? dc.y : dc.yaw) -= h;
    const Pose2 pa = a.compose(d), pc = c.compose(d), qa = x.compose(da), qc = x.compose(dc);
    EXPECT_NEAR((pa.x - pc.x) / (2 * h), Ja(0, i), 1e-6);
    EXPECT_NEAR((pa.y - pc.y) / (2 * h), Ja(1, i), 1e-6);
    EXPECT_NEAR(wrapAngle(pa.yaw - pc.yaw) / (2 * h), Ja(2, i), 1e-6);
    EXPECT_NEAR((qa.x - qc.x) / (2 * h), Jb(0, i), 1e-6);
    EXPECT_NEAR((qa.y - qc.y) / (2 * h), Jb(1, i), 1e-6);
    EXPECT_NEAR(wrapAngle(qa.yaw - qc.yaw) / (2 * h), Jb(2, i), 1e-6);
  }
}

namespace {
// One dense textbook EKF update (I-KH) P (I-KH)^T + K R K^T with the full H, linearised at x (robot pose, the
// range bias b at row 3 when `bias`, then landmarks at rows lo + 2 l): h = (r + b, bearing).
void denseUpdate(Eigen::VectorXd& x, Eigen::MatrixXd& P, const RangeBearingObs& z, int l, const Pose2& sensor,
                 const Eigen::Matrix2d& R, bool bias = false) {
  const int n = int(x.size()), lo = bias ? 4 : 3;
  Eigen::Matrix<double, 2, 3> Hr;
  Eigen::Matrix2d Hl;
  Eigen::Vector2d zp =
      localization::predictRangeBearing({x(0), x(1), x(2)}, sensor, x(lo + 2 * l), x(lo + 1 + 2 * l), &Hr, &Hl);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, n);
  H.leftCols(3) = Hr;
  if (bias) zp(0) += x(3), H(0, 3) = 1;
  H.block(0, lo + 2 * l, 2, 2) = Hl;
  const Eigen::MatrixXd S = H * P * H.transpose() + R;
  const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
  const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(n, n) - K * H;
  P = (IKH * P * IKH.transpose() + K * R * K.transpose()).eval();
  x += K * localization::rangeBearingInnovation(z, zp);
}
}  // namespace

TEST(EkfSlam, SparseJosephUpdateEqualsDenseFormula) {
  // Two landmarks in the map; then readings with re-observations: the O(n^2) update (rank-2 and rank-4 Joseph
  // forms, the terms of one reading deferred) equals the dense textbook EKF update with the full 7-column H
  // (8 with the range bias in the state), applied observation by observation, each linearised at the state the
  // previous one left.
  for (const int variant : {0, 1, 2, 3}) {
    const bool joseph = variant & 1, bias = variant & 2;
    const int lo = bias ? 4 : 3;
    EkfSlamConfig cfg;
    cfg.josephUpdate = joseph;
    cfg.huberThreshold = 0;  // the plain EKF update (Huber weights only change R; EkfSlam.HuberUpdate...)
    cfg.iterations = 1;      // one linearisation (EkfSlam.IteratedUpdateReachesTheMapOptimum)
    cfg.rangeBiasStd = bias ? 0.03 : 0;
    EkfSlam slam(cfg);
    slam.reset({0, 0, 0.1}, Eigen::Vector3d(0.01, 0.02, 0.003).asDiagonal());
    const Pose2 sensor{0.2, 0, 0};
    slam.update({{5, 3.0, 0.4}, {9, 4.0, -0.5}}, sensor, 0.05, 0.02);
    const Pose2 d{0.5, 0.05, 0.1};
    const Eigen::Matrix3d C = Eigen::Vector3d(1e-3, 2e-3, 5e-4).asDiagonal();
    slam.predict(&d, &C);
    Eigen::MatrixXd P = slam.covariance();
    const auto lm = slam.landmarks();
    ASSERT_EQ(lm.size(), 2u);
    Eigen::VectorXd x(lo + 4);
    x.head(3) << slam.pose().x, slam.pose().y, slam.pose().yaw;
    if (bias) x(3) = slam.rangeBias();
    x.tail(4) << lm[0].m, lm[1].m;
    const Eigen::Matrix2d R = Eigen::Vector2d(0.05 * 0.05, 0.02 * 0.02).asDiagonal();
    const RangeBearingObs z{5, 2.6, 0.35};
    denseUpdate(x, P, z, 0, sensor, R, bias);
    slam.update({z}, sensor, 0.05, 0.02);
    EXPECT_LT((slam.covariance() - P).cwiseAbs().maxCoeff(), 1e-12) << variant;
    EXPECT_NEAR(slam.pose().x, x(0), 1e-12);
    EXPECT_NEAR(slam.pose().yaw, x(2), 1e-12);
    EXPECT_NEAR(slam.landmarks()[1].m(1), x(lo + 3), 1e-12);
    // Three observations in one reading (the first landmark twice).
    const std::vector<RangeBearingObs> zs = {{9, 3.5, -0.55}, {5, 2.62, 0.33}, {5, 2.59, 0.36}};
    for (const auto& o : zs) denseUpdate(x, P, o, o.id == 5 ? 0 : 1, sensor, R, bias);
    slam.update(zs, sensor, 0.05, 0.02);
    EXPECT_LT((slam.covariance() - P).cwiseAbs().maxCoeff(), 1e-12) << variant;
    EXPECT_EQ(slam.covariance(), slam.covariance().transpose());
    EXPECT_NEAR(slam.pose().x, x(0), 1e-12);
    EXPECT_NEAR(slam.pose().y, x(1), 1e-12);
    EXPECT_NEAR(slam.pose().yaw, x(2), 1e-12);
    EXPECT_NEAR(slam.landmarks()[0].m(0), x(lo), 1e-12);
    EXPECT_NEAR(slam.landmarks()[1].m(1), x(lo + 3), 1e-12);
    if (bias) {
      EXPECT_NEAR(slam.rangeBias(), x(3), 1e-12);
      EXPECT_GT(std::abs(slam.rangeBias()), 1e-4);  // the re-observations moved it
      EXPECT_LT(slam.rangeBiasVariance(), 0.03 * 0.03);
    }
    // Initialisation: the new landmark's covariance is Gy P_yy Gy^T + Gz R Gz^T, y the pose (and the range bias
    // b, the landmark at g(x, z - b): dg/db = -dg/dz_range).
    EkfSlam s2(cfg);
    const Eigen::Matrix3d P3 = Eigen::Vector3d(0.01, 0.02, 0.003).asDiagonal();
    s2.reset({1, 2, 0.3}, P3);
    s2.update({{1, 2.0, 0.5}}, sensor, 0.05, 0.02);
    Eigen::Matrix<double, 2, 3> Gx;
    Eigen::Matrix2d Gz;
    localization::inverseRangeBearing({1, 2, 0.3}, sensor, 2.0, 0.5, &Gx, &Gz);
    Eigen::Matrix2d Pmm = Gx * P3 * Gx.transpose() + Gz * R * Gz.transpose();
    if (bias) Pmm += 0.03 * 0.03 * Gz.col(0) * Gz.col(0).transpose();
    EXPECT_LT((s2.landmarks()[0].P - Pmm).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((s2.covariance().block(lo, 0, 2, 3) - Gx * P3).cwiseAbs().maxCoeff(), 1e-15);
    if (bias) {
      EXPECT_LT((s2.covariance().block<2, 1>(lo, 3) + 0.03 * 0.03 * Gz.col(0)).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

TEST(EkfSlam, IteratedUpdateReachesTheMapOptimum) {
  // A landmark mapped, then a turn with a wide heading uncertainty and a re-observation: the iterated update's
  // mean is the maximum a posteriori state of prior + observation (the gradient of
  //   (x - xbar)^T Pbar^-1 (x - xbar) + nu(x)^T R^-1 nu(x)
  // vanishes), its covariance the EKF's at that point; the plain EKF's (one linearisation) mean is not. With and
  // without the range bias b in the state (h = (r + b, bearing)).
  for (const bool bias : {false, true}) {
    const int d = bias ? 6 : 5, lo = bias ? 4 : 3;
    auto state = [&](const EkfSlam& slam) {
      Eigen::VectorXd x(d);
      x.head(3) << slam.pose().x, slam.pose().y, slam.pose().yaw;
      if (bias) x(3) = slam.rangeBias();
      x.tail(2) = slam.landmarks()[0].m;
      return x;
    };
    auto run = [&](int iterations, Eigen::VectorXd* xbar, Eigen::MatrixXd* Pbar) {
      EkfSlamConfig cfg;
      cfg.huberThreshold = 0;
      cfg.iterations = iterations;
      cfg.rangeBiasStd = bias ? 0.05 : 0;
      EkfSlam slam(cfg);
      slam.reset({0, 0, 0}, Eigen::Vector3d(0.01, 0.01, 1e-3).asDiagonal());
      slam.update({{4, 3.0, 0.2}}, Pose2{}, 0.05, 0.01);
      const Pose2 dlt{0.5, 0, 0.4};
      const Eigen::Matrix3d C = Eigen::Vector3d(0.01, 0.01, 0.09).asDiagonal();  // 17 deg
      slam.predict(&dlt, &C);
      *Pbar = slam.covariance();
      *xbar = state(slam);
      slam.update({{4, 2.4, -0.55}}, Pose2{}, 0.05, 0.01);
      return std::pair<Eigen::VectorXd, Eigen::MatrixXd>{state(slam), slam.covariance()};
    };
    const Eigen::Matrix2d R = Eigen::Vector2d(0.05 * 0.05, 0.01 * 0.01).asDiagonal();
    const RangeBearingObs z{4, 2.4, -0.55};
    auto gradient = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& xbar, const Eigen::MatrixXd& Pbar) {
      Eigen::Matrix<double, 2, 3> Hr;
      Eigen::Matrix2d Hl;
      Eigen::Vector2d zp = localization::predictRangeBearing({x(0), x(1), x(2)}, Pose2{}, x(lo), x(lo + 1), &Hr, &Hl);
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, d);
      H.leftCols(3) = Hr;
      if (bias) zp(0) += x(3), H(0, 3) = 1;
      H.rightCols(2) = Hl;
      Eigen::VectorXd dx = x - xbar;
      dx(2) = wrapAngle(dx(2));
      const Eigen::VectorXd g =
          Pbar.ldlt().solve(dx) - H.transpose() * R.inverse() * localization::rangeBearingInnovation(z, zp);
      return std::pair<double, Eigen::MatrixXd>{g.norm(), H};
    };
    Eigen::VectorXd xbar;
    Eigen::MatrixXd Pbar;
    const auto plain = run(1, &xbar, &Pbar);
    const auto iterated = run(10, &xbar, &Pbar);
    const auto [gPlain, H0] = gradient(plain.first, xbar, Pbar);
    const auto [gIter, H] = gradient(iterated.first, xbar, Pbar);
    EXPECT_GT(gPlain, 1.0) << bias;
    EXPECT_LT(gIter, 1e-6 * gPlain) << bias;
    const Eigen::MatrixXd S = H * Pbar * H.transpose() + R;
    const Eigen::MatrixXd P = Pbar - Pbar * H.transpose() * S.inverse() * H * Pbar;
    EXPECT_LT((iterated.second - P).cwiseAbs().maxCoeff(), 1e-12) << bias;
    EXPECT_GT((plain.first - iterated.first).norm(), 1e-4) << bias;
  }
}

TEST(EkfSlam, KnownIdsMapsTheSimulatedWorld) {
  const RunResult r = runLog(simLog(true), Association::Known);
  std::cout << "known: landmark RMSE " << r.lmRmse << " ATE " << r.ateRmse << " NEES " << r.meanNees << " map "
            << r.mapSize << " min eig " << r.minEig << "\n";
  EXPECT_TRUE(r.healthy);
  EXPECT_GT(r.minEig, 0);
  EXPECT_GT(r.guardChecks, 100);  // P checked after every reading with updates, never indefinite
  EXPECT_EQ(r.guardRepairs, 0);
  EXPECT_LT(r.lmRmse, 0.15);
  EXPECT_LT(r.ateRmse, 0.15);
  // 3 dof; EKF-SLAM is over-confident over long runs (Bailey et al., "Consistency of the EKF-SLAM algorithm",
  // IROS 2006), so a loose bound that still catches a broken covariance (orders of magnitude off).
  EXPECT_LT(r.meanNees, 8.0);
  EXPECT_GE(r.score.precision, 0.999);
}

TEST(EkfSlam, UnknownIdsNearestNeighbourAndJcbb) {
  for (Association a : {Association::NearestNeighbour, Association::Jcbb}) {
    const RunResult r = runLog(simLog(false), a);
    std::cout << localization::associationName(a) << ": precision " << r.score.precision << " recall "
              << r.score.recall << " map " << r.mapSize << " duplicates " << r.score.duplicates << " landmark RMSE "
              << r.lmRmse << " ATE " << r.ateRmse << "\n";
    EXPECT_TRUE(r.healthy);
    EXPECT_GE(r.score.precision, 0.99);
    EXPECT_GE(r.score.recall, 0.99);
    EXPECT_EQ(r.score.duplicates, 0u);
    EXPECT_LT(r.lmRmse, 0.2);
    EXPECT_EQ(r.nodeLimits, 0);
  }
  // The bundled dataset made by `amr-simulate landmarks --ids unknown` (300 steps, 40 landmarks).
  for (Association a : {Association::NearestNeighbour, Association::Jcbb}) {
    const RunResult r = runLog(bundledUnknown(), a);
    std::cout << "bundled " << localization::associationName(a) << ": precision " << r.score.precision << " recall "
              << r.score.recall << " map " << r.mapSize << " duplicates " << r.score.duplicates << " landmark RMSE "
              << r.lmRmse << " ATE " << r.ateRmse << "\n";
    EXPECT_GE(r.score.precision, 0.99);
    EXPECT_GE(r.score.recall, 0.99);
  }
}

TEST(EkfSlam, RangeBiasIsEstimated) {
  // The simulated world with every range 10 cm long (the simulator's range sigma is 5 cm): with the range bias in
  // the state (prior sigma 1 cm) the filter finds 0.092 +- 0.002 m of it, the landmark RMSE falls 0.165 -> 0.081 m
  // and the ATE 0.117 -> 0.074 m; on the unbiased log the estimate stays at -0.2 mm, landmarks 0.0897 m either way,
  // ATE 0.0800 -> 0.0776 m.
  Log biased = simLog(true);
  for (auto& s : biased.steps)
    for (auto& sc : s.landmarks)
      for (auto& it : sc.items) it.range += 0.1;
  EkfSlamConfig off, on;
  off.rangeBiasStd = 0;
  on.rangeBiasStd = 0.01;
  const RunResult b0 = runLog(biased, Association::Known, RobotModel::Unicycle, off);
  const RunResult b1 = runLog(biased, Association::Known, RobotModel::Unicycle, on);
  const RunResult u0 = runLog(simLog(true), Association::Known, RobotModel::Unicycle, off);
  const RunResult u1 = runLog(simLog(true), Association::Known, RobotModel::Unicycle, on);
  std::cout << "biased log: landmark RMSE " << b0.lmRmse << " -> " << b1.lmRmse << ", ATE " << b0.ateRmse << " -> "
            << b1.ateRmse << ", bias " << b1.rangeBias << " +- " << b1.rangeBiasStd << "; unbiased: landmark RMSE "
            << u0.lmRmse << " -> " << u1.lmRmse << ", ATE " << u0.ateRmse << " -> " << u1.ateRmse << ", bias "
            << u1.rangeBias << " +- " << u1.rangeBiasStd << "\n";
  EXPECT_TRUE(b1.healthy && u1.healthy);
  EXPECT_NEAR(b1.rangeBias, 0.1, 0.015);
  EXPECT_LT(b1.rangeBiasStd, 0.005);
  EXPECT_LT(b1.lmRmse, 0.6 * b0.lmRmse);
  EXPECT_LT(b1.ateRmse, 0.8 * b0.ateRmse);
  EXPECT_LT(std::abs(u1.rangeBias), 0.002);
  EXPECT_LT(u1.lmRmse, u0.lmRmse + 1e-3);
  EXPECT_LT(u1.ateRmse, u0.ateRmse + 1e-3);
  EXPECT_EQ(b0.rangeBias, 0.0);
  EXPECT_EQ(b0.rangeBiasStd, 0.0);
}

TEST(EkfSlam, OdometryScalesAreEstimated) {
  // The simulated world with odometry that reports 1 / 0.7 of every turn (MRCLAM Dataset 9's robots turn ~0.62 of
  // theirs): with the scales (k_s, k_theta) in the state the filter finds k_theta = 0.7, and the map and path come
  // back near those of the calibrated log (landmark RMSE 0.649 -> 0.088 m, ATE 0.542 -> 0.079 m; the calibrated
  // log's 0.091 / 0.081 m).
  Log biased = simLog(true);
  const double kTheta = 0.7;
  for (auto& s : biased.steps)
    if (s.odometry)  // the reported increment d with scaledIncrement(d, 1, kTheta) = the true one
      s.odometry->delta = scaledIncrement(s.odometry->delta, 1, 1 / kTheta);
  EkfSlamConfig off, on;
  on.odometryCalibration.enabled = true;
  const RunResult b0 = runLog(biased, Association::Known, RobotModel::Unicycle, off);
  const RunResult b1 = runLog(biased, Association::Known, RobotModel::Unicycle, on);
  const RunResult u0 = runLog(simLog(true), Association::Known, RobotModel::Unicycle, off);
  const RunResult u1 = runLog(simLog(true), Association::Known, RobotModel::Unicycle, on);
  std::cout << "turns over-stated: landmark RMSE " << b0.lmRmse << " -> " << b1.lmRmse << ", ATE " << b0.ateRmse
            << " -> " << b1.ateRmse << ", scales " << b1.odometryScales.transpose() << " +- "
            << b1.odometryScalesStd.transpose() << "; calibrated log: landmark RMSE " << u0.lmRmse << " -> "
            << u1.lmRmse << ", ATE " << u0.ateRmse << " -> " << u1.ateRmse << ", scales "
            << u1.odometryScales.transpose() << "\n";
  EXPECT_TRUE(b1.healthy && u1.healthy);
  // Measured: k_theta 0.696 +- 0.008 (1.00 on the calibrated log); k_s 0.967 +- 0.014 on both, the regression
  // dilution of noisy increments that amr-localize's scales show too (docs/localization.md).
  EXPECT_NEAR(b1.odometryScales(1), kTheta, 0.02);
  EXPECT_NEAR(b1.odometryScales(0), 1.0, 0.05);
  EXPECT_NEAR(u1.odometryScales(1), 1.0, 0.02);
  EXPECT_NEAR(u1.odometryScales(0), 1.0, 0.05);
  EXPECT_LT(b1.lmRmse, 0.5 * b0.lmRmse);
  EXPECT_LT(b1.ateRmse, 0.5 * b0.ateRmse);
  EXPECT_LT(b1.lmRmse, 1.5 * u0.lmRmse);
  EXPECT_EQ(b0.odometryScales, Eigen::Vector2d(1, 1));
}

TEST(EkfSlam, PointRobotTracks) {
  const RunResult r = runLog(simLog(true), Association::Known, RobotModel::Point);
  std::cout << "point: landmark RMSE " << r.lmRmse << " ATE " << r.ateRmse << "\n";
  EXPECT_TRUE(r.healthy);
  EXPECT_LT(r.ateRmse, 1.0);  // its heading is dead reckoning (not estimated): drifts
}

TEST(EkfSlam, BadObservationsAreCountedNotFused) {
  EkfSlam slam;
  slam.reset({0, 0, 0});
  const SlamStepStats a = slam.update({{1, std::nan(""), 0.1}, {2, 3.0, std::nan("")}, {3, -1.0, 0}, {4, 2.0, 0.2}},
                                      {}, 0.05, 0.02);
  EXPECT_EQ(a.rejected, 3);
  EXPECT_EQ(a.newLandmarks, 1);
  // An id that jumps to 1e9 is one more landmark, no huge allocation.
  const SlamStepStats b = slam.update({{1000000000, 2.5, -0.3}, {4, 2.0, 0.2}}, {}, 0.05, 0.02);
  EXPECT_EQ(b.newLandmarks, 1);
  EXPECT_EQ(b.associated, 1);
  EXPECT_EQ(slam.landmarkCount(), 2u);
  // No odometry: the step is a zero motion with the no-odometry noise, the state stays finite.
  EXPECT_FALSE(slam.predict(nullptr));
  const Pose2 nanDelta{std::nan(""), 0, 0};
  EXPECT_FALSE(slam.predict(&nanDelta));
  EXPECT_TRUE(slam.healthy());
  EXPECT_NEAR(slam.poseCovariance()(0, 0), 0.02, 1e-9);  // two steps of 0.1^2
}

TEST(EkfSlam, MeasurementsOwnCovarianceInitialisesAndIsChecked) {
  // A landmark started from an observation with its own covariance gets Gx P Gx^T + Gz R_own Gz^T; a covariance
  // that is not positive definite is a counted rejection.
  EkfSlamConfig cfg;
  cfg.association = Association::Known;
  const Pose2 sensor{0.1, 0, 0};
  const Eigen::Matrix2d own = (Eigen::Matrix2d() << 0.09, 0.001, 0.001, 4e-4).finished();
  EkfSlam s(cfg);
  const Eigen::Matrix3d P3 = Eigen::Vector3d(0.01, 0.02, 0.003).asDiagonal();
  s.reset({1, 2, 0.3}, P3);
  const SlamStepStats st = s.update({{1, 2.0, 0.5, own}, {2, 3.0, 0.1, -own}}, sensor, 0.05, 0.02);
  EXPECT_EQ(st.newLandmarks, 1);
  EXPECT_EQ(st.rejected, 1);
  Eigen::Matrix<double, 2, 3> Gx;
  Eigen::Matrix2d Gz;
  localization::inverseRangeBearing({1, 2, 0.3}, sensor, 2.0, 0.5, &Gx, &Gz);
  ASSERT_EQ(s.landmarkCount(), 1u);
  EXPECT_LT((s.landmarks()[0].P - (Gx * P3 * Gx.transpose() + Gz * own * Gz.transpose())).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(AdaptiveMotionNoise, FollowsTheMeanNisPerDofWithinItsBounds) {
  localization::AdaptiveMotionNoise a(10, 0.5, 4);
  EXPECT_DOUBLE_EQ(a.scale(), 1);
  // NIS / dof = 3 for long: the exponential mean 1 + 2 (1 - (1 - 1/10)^k) approaches 3.
  for (int k = 0; k < 200; ++k) a.update(6, 2);
  EXPECT_NEAR(a.scale(), 3, 1e-6);
  a.update(std::nan(""), 2);  // ignored
  a.update(5, 0);             // ignored
  EXPECT_NEAR(a.scale(), 3, 1e-6);
  for (int k = 0; k < 200; ++k) a.update(20, 1);
  EXPECT_DOUBLE_EQ(a.scale(), 4);  // clamped above
  for (int k = 0; k < 400; ++k) a.update(0, 2);
  EXPECT_DOUBLE_EQ(a.scale(), 0.5);  // and below
  a.reset();
  EXPECT_DOUBLE_EQ(a.scale(), 1);
}

TEST(EkfSlam, AdaptiveMotionNoiseScalesTheMotionNoiseWithKnownIdsOnly) {
  // Observations 3 sigma off every time: the mean NIS / dof grows above 1 and the motion noise with it.
  EkfSlamConfig cfg;
  cfg.adaptiveMotionNoise = true;
  cfg.adaptiveMotionMemory = 5;
  cfg.rangeStd = 0.1;
  cfg.bearingStdDeg = 1;
  cfg.useObservationNoise = false;
  for (Association a : {Association::Known, Association::NearestNeighbour}) {
    cfg.association = a;
    EkfSlam slam(cfg);
    slam.reset(Pose2{}, Eigen::Matrix3d::Identity() * 1e-6);
    const Pose2 still{};
    const Eigen::Matrix3d C = Eigen::Vector3d(1e-6, 1e-6, 1e-8).asDiagonal();
    slam.update({{1, 2.0, 0.0}}, Pose2{});
    for (int k = 0; k < 50; ++k) {
      slam.predict(&still, &C);
      slam.update({{1, 2.0 + (k % 2 ? 0.3 : -0.3), 0.0}}, Pose2{});
    }
    if (a == Association::Known)
      EXPECT_GT(slam.motionNoiseScale(), 2);
    else
      EXPECT_EQ(slam.motionNoiseScale(), 1);
  }
}

TEST(EkfSlam, HuberUpdateBoundsAnOutlierAndLeavesInliersAlone) {
  // One landmark mapped, then a re-observation: within c predicted sigmas the update is the plain EKF's; an
  // outlier 20 sigmas off in range moves the estimate far less than the plain update, and is still fused.
  auto run = [](double c, double rangeError) {
    EkfSlamConfig cfg;
    cfg.huberThreshold = c;
    cfg.useObservationNoise = false;
    cfg.rangeStd = 0.1;
    cfg.bearingStdDeg = 1;
    EkfSlam slam(cfg);
    slam.reset(Pose2{}, Eigen::Vector3d(0.01, 0.01, 1e-4).asDiagonal());
    slam.update({{3, 2.0, 0.3}}, Pose2{});
    const Pose2 d{0.1, 0, 0};
    const Eigen::Matrix3d C = Eigen::Vector3d(1e-4, 1e-4, 1e-6).asDiagonal();
    slam.predict(&d, &C);
    const Eigen::Vector2d m0 = slam.landmarks()[0].m;
    const double rangeNow = (m0 - Eigen::Vector2d(0.1, 0)).norm();
    const Eigen::Vector2d bearingDir = m0 - Eigen::Vector2d(0.1, 0);
    const SlamStepStats st = slam.update({{3, rangeNow + rangeError, std::atan2(bearingDir.y(), bearingDir.x())}}, Pose2{});
    EXPECT_EQ(st.associated, 1);
    return std::pair<Eigen::Vector3d, Eigen::MatrixXd>{
        Eigen::Vector3d(slam.pose().x, slam.pose().y, slam.pose().yaw), slam.covariance()};
  };
  const auto inPlain = run(0, 0.05), inHuber = run(1.345, 0.05);
  EXPECT_LT((inPlain.first - inHuber.first).norm(), 1e-15);
  EXPECT_LT((inPlain.second - inHuber.second).cwiseAbs().maxCoeff(), 1e-15);
  const auto outPlain = run(0, 3.0), outHuber = run(1.345, 3.0);
  const double movePlain = (outPlain.first - Eigen::Vector3d(0.1, 0, 0)).norm();
  const double moveHuber = (outHuber.first - Eigen::Vector3d(0.1, 0, 0)).norm();
  EXPECT_GT(movePlain, 0.01);
  EXPECT_LT(moveHuber, 0.2 * movePlain);
  EXPECT_GT(moveHuber, 0);
  EXPECT_TRUE(outHuber.second.allFinite());
}
