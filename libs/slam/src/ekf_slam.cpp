// EKF-SLAM with point landmarks: Thrun, Burgard, Fox, "Probabilistic Robotics" (2005), Table 10.1 (known
// correspondences) and Table 10.2 (maximum likelihood correspondences with a new-landmark hypothesis); the
// omnidirectional point robot keeps its heading out of the state (taken from odometry).
// Costs per step: prediction O(n) (only the robot rows and columns change: P_rr = F P_rr F^T + Q,
// P_rm = F P_rm); per observation A = P H^T from the robot's and the landmark's columns (H is sparse),
// S = H A + R, K = A S^-1. The Joseph form P' = (I-KH) P (I-KH)^T + K R K^T expands for any gain K to
//   P' = P - K A^T - A K^T + K S K^T = P - (K M^T + M K^T),  M = A - K S / 2,
// a symmetric rank-4 update (EkfSlamConfig::josephUpdate); at the optimal gain K = A S^-1 it is
//   P' = P - A S^-1 A^T = P - L L^T,  L = A C^-T,  C C^T = S (Cholesky),
// a symmetric rank-2 update at half the cost (the default). No n x n Jacobian products either way. The updates of
// one reading stay sequential (each linearised at the state the previous one left) but their covariance terms
// are deferred: with pending terms P = P0 - U V^T (V = U for the rank-2 form), the next A = P0 H^T - U (H V)^T
// costs O(n q), and P is written once per reading, its lower triangle by one rank-q product (O(q n^2) in one pass
// over P instead of one pass per observation), mirrored and checked PSD by amr::CovarianceGuard::checkLower
// (eigenvalues clipped if it is not). Landmark initialisation by the inverse observation model m = g(x, z):
// P_mm = Gx P_rr Gx^T + Gz R Gz^T, P_mx = Gx P_rx (O(n)). With known ids the odometry noise is scaled by the
// adaptive fading factor of Xia et al. 1994 (amr/localization/adaptive_motion_noise.hpp) from the landmark NIS.
// Robust update: the Huber M-estimator (Huber, "Robust estimation of a location parameter", Ann. Math. Stat.
// 1964) in the Kalman update as in Karlgaard & Schaub, "Huber-based divided difference filtering", J. Guidance
// 2007: each innovation component normalised by its predicted sigma, r_i = |nu_i| / sqrt(S_ii); beyond the
// threshold c its measurement variance is divided by the Huber weight c / r_i. With the iterated update the
// weights are then re-taken at each iterate y_i from the residual z - h(y_i) against the measurement sigma
// (iteratively reweighted least squares of the Huber MAP estimate; Holland & Welsch, "Robust regression using
// iteratively reweighted least-squares", Commun. Statist. 6(9), 1977), so a reading that the state moves to
// explain regains its full weight while one it cannot explain keeps a small one. An outlier moves the state by
// O(c sigma) instead of its full size, and is never rejected (a gate with known ids loses track after a long
// drift).
// Odometry self-calibration (EkfSlamConfig::odometryCalibration): the scales (k_s, k_theta) of the increments
// as two states after the robot's (Roy & Thrun 1999; Martinelli et al. 2007), x' = x (+) d(k).
// Range-bias self-calibration (EkfSlamConfig::rangeBiasStd): the state is augmented by a constant range bias b,
// h = (r + b, bearing), with the prior N(0, rangeBiasStd^2) and no process noise (B. Friedland, "Treatment of bias
// in recursive filtering", IEEE Trans. Automatic Control 14(4), 1969: bias as an augmented state; sensor
// parameters in the SLAM state: E. Foxlin, "Generalized architecture for simultaneous localization,
// auto-calibration, and map-building", IROS 2002). State [robot, b, landmarks]; every observation's H has
// dh/db = (1, 0), a new landmark is g(x, z_range - b) with dg/db = -dg/dz_range.
#include "amr/slam/ekf_slam.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "amr/core/consistency.hpp"
#include "amr/core/error.hpp"

namespace amr::slam {

using namespace amr::localization;

RobotModel parseRobotModel(const std::string& s) {
  if (s == "unicycle") return RobotModel::Unicycle;
  if (s == "point") return RobotModel::Point;
  throw BadInput("--robot: '" + s + "' is not one of unicycle, point");
}

const char* robotModelName(RobotModel m) { return m == RobotModel::Unicycle ? "unicycle" : "point"; }

namespace {
AssociationOptions withNewLandmarks(AssociationOptions o) {
  o.newLandmarks = true;
  return o;
}
// P_ has kPad rows more than its capacity: a power-of-two column stride maps a row of P onto one cache set,
// and the transposing walks (mirroring the lower triangle) would miss the cache at every element.
constexpr int kPad = 8;
bool finitePose(const Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw); }
// h = (r + b, bearing) with the range bias b (0 when it is not estimated), Hr, Hl and Hb = dh/db.
Eigen::Vector2d biasedRangeBearing(const Pose2& x, const Pose2& sensor, double b, double mx, double my,
                                   Eigen::Matrix<double, 2, 3>& Hr, Eigen::Matrix2d& Hl, Eigen::Vector2d& Hb) {
  Eigen::Vector2d z = predictRangeBearing(x, sensor, mx, my, &Hr, &Hl);
  z(0) += b;
  Hb << 1, 0;
  return z;
}
}  // namespace

EkfSlam::EkfSlam(EkfSlamConfig cfg)
    : cfg_(cfg), da_(withNewLandmarks(cfg.da)), adaptive_(cfg.adaptiveMotionMemory, cfg.adaptiveMotionMin, cfg.adaptiveMotionMax) {
  reset(Pose2{});
}

void EkfSlam::reset(const Pose2& x, const Eigen::Matrix3d& P0) {
  rd_ = cfg_.robot == RobotModel::Unicycle ? 3 : 2;
  n_ = rd_;
  x_ = Eigen::VectorXd::Zero(64);
  P_ = Eigen::MatrixXd::Zero(64 + kPad, 64);
  bc_ = -1;
  if (cfg_.rangeBiasStd > 0) {  // the range bias, b ~ N(0, rangeBiasStd^2), uncorrelated with the start pose
    bc_ = rd_;
    P_(bc_, bc_) = cfg_.rangeBiasStd * cfg_.rangeBiasStd;
    ++n_;
  }
  kc_ = -1;
  if (rd_ == 3 && cfg_.odometryCalibration.enabled) {  // k = (1, 1) with the prior sigmas, uncorrelated at the start
    kc_ = n_;
    x_(kc_) = x_(kc_ + 1) = 1;
    P_(kc_, kc_) = std::pow(cfg_.odometryCalibration.translationPriorStd, 2);
    P_(kc_ + 1, kc_ + 1) = std::pow(cfg_.odometryCalibration.rotationPriorStd, 2);
    n_ += 2;
  }
  lo_ = n_;
  x_(0) = x.x;
  x_(1) = x.y;
  if (rd_ == 3) x_(2) = wrapAngle(x.yaw);
  heading_ = wrapAngle(x.yaw);
  P_.topLeftCorner(rd_, rd_) = 0.5 * (P0 + P0.transpose()).topLeftCorner(rd_, rd_);
  ids_.clear();
  indexOf_.clear();
  nextId_ = 0;
  pending_ = 0;
  adaptive_.reset();
}

void EkfSlam::reserve(int n) {
  if (n <= x_.size()) return;
  int cap = int(x_.size());
  while (cap < n) cap *= 2;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(cap);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(cap + kPad, cap);
  x.head(n_) = x_.head(n_);
  P.topLeftCorner(n_, n_) = P_.topLeftCorner(n_, n_);
  x_.swap(x);
  P_.swap(P);
}

Pose2 EkfSlam::robotPose() const { return {x_(0), x_(1), rd_ == 3 ? x_(2) : heading_}; }
Pose2 EkfSlam::pose() const { return robotPose(); }

Eigen::Matrix3d EkfSlam::poseCovariance() const {
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  C.topLeftCorner(rd_, rd_) = P_.topLeftCorner(rd_, rd_);
  return C;
}

std::vector<EkfSlam::MapLandmark> EkfSlam::landmarks() const {
  std::vector<MapLandmark> out;
  for (size_t i = 0; i < ids_.size(); ++i) {
    const int c = lo_ + 2 * int(i);
    out.push_back({ids_[i], x_.segment<2>(c), P_.block<2, 2>(c, c)});
  }
  return out;
}

bool EkfSlam::healthy() const {
  // O(n): symmetry is exact after every update (the covariance guard mirrors P) and the prediction writes the
  // cross terms in mirrored pairs. The landmark blocks change only in the updates, whose non-finite results the
  // guard counts; the prediction writes the robot's rows, a new landmark's rows are built from them. So the
  // robot's rows, the diagonal and the guard's count are what is left to check here.
  if (!x_.head(n_).allFinite() || !P_.topRows(rd_).leftCols(n_).allFinite() || guard_.nonFinite > 0) return false;
  const auto d = P_.diagonal().head(n_).array();
  return d.allFinite() && (d >= 0).all();
}

bool EkfSlam::predict(const Pose2* delta, const Eigen::Matrix3d* C) {
  const bool have = delta && finitePose(*delta);
  const Pose2 d = have ? *delta : Pose2{};
  const Pose2 x = robotPose();
  // Motion noise in the robot frame at the previous step.
  Eigen::Matrix3d Cr;
  if (!have) {
    const double s = cfg_.noOdometryStdXY, p = deg2rad(cfg_.noOdometryStdYawDeg);
    Cr = Eigen::Vector3d(s * s, s * s, p * p).asDiagonal();
  } else if (cfg_.useOdometryCovariance && C && C->allFinite()) {
    Cr = 0.5 * (*C + C->transpose());
  } else {  // the odometry model, in the world frame, mapped back to the robot frame
    const Eigen::Matrix3d Qw = composeCovariance(x, Eigen::Matrix3d::Zero(), d, cfg_.motion);
    Eigen::Matrix3d Jb;
    composeJacobians(x, d, nullptr, &Jb);
    Cr = Jb.transpose() * Qw * Jb;  // Jb is a rotation
  }
  if (have) Cr *= adaptive_.scale();  // 1 unless the adaptive motion noise is on (known ids)
  const int m = n_ - rd_;
  if (rd_ == 3) {
    // x' = x (+) d, F = dx'/dx. With the odometry scales k the increment is d(k) (odometry_calibration.hpp) and
    // G = dx'/dk, so P_rr' = [F G] [P_rr P_rk; P_kr P_kk] [F G]^T + Q and P_rj' = F P_rj + G P_kj for every other j.
    const bool calibrated = kc_ >= 0;
    Eigen::Matrix<double, 3, 2> Jk = Eigen::Matrix<double, 3, 2>::Zero();
    const auto& oc = cfg_.odometryCalibration;
    const Pose2 dk = calibrated ? scaledOdometryIncrement(
                                      d, x_.segment<2>(kc_).cwiseMax(oc.minScale).cwiseMin(oc.maxScale), &Jk)
                                : d;
    Eigen::Matrix3d F, Jb;
    composeJacobians(x, dk, &F, &Jb);
    const Pose2 xn = x.compose(dk);
    x_(0) = xn.x;
    x_(1) = xn.y;
    x_(2) = xn.yaw;
    const Eigen::Matrix3d Prr = P_.topLeftCorner<3, 3>();
    P_.topLeftCorner<3, 3>() = F * Prr * F.transpose() + Jb * Cr * Jb.transpose();
    const Eigen::Matrix<double, 3, 2> G = Jb * Jk;
    if (calibrated) {
      const Eigen::Matrix<double, 3, 2> FPrk = F * P_.block<3, 2>(0, kc_);
      P_.topLeftCorner<3, 3>() +=
          FPrk * G.transpose() + G * FPrk.transpose() + G * P_.block<2, 2>(kc_, kc_) * G.transpose();
    }
    for (int j = 3; j < 3 + m; ++j) {  // column by column, no temporary (the k rows do not change here)
      Eigen::Vector3d v = F * P_.block<3, 1>(0, j);
      if (calibrated) v.noalias() += G * P_.block<2, 1>(kc_, j);
      P_.block<3, 1>(0, j) = v;
      P_.block<1, 3>(j, 0) = v.transpose();
    }
    if (calibrated) {  // random walk of the scales per metre travelled / radian turned
      P_(kc_, kc_) += oc.driftStd * oc.driftStd * std::hypot(d.x, d.y);
      P_(kc_ + 1, kc_ + 1) += oc.driftStd * oc.driftStd * std::abs(d.yaw);
    }
  } else {  // point robot: translation by the increment rotated by the known heading
    const double c = std::cos(heading_), s = std::sin(heading_);
    Eigen::Matrix2d Rot;
    Rot << c, -s, s, c;
    x_.head<2>() += Rot * Eigen::Vector2d(d.x, d.y);
    heading_ = wrapAngle(heading_ + d.yaw);
    P_.topLeftCorner<2, 2>() += Rot * Cr.topLeftCorner<2, 2>() * Rot.transpose();
  }
  P_.topLeftCorner(rd_, rd_) = (0.5 * (P_.topLeftCorner(rd_, rd_) + P_.topLeftCorner(rd_, rd_).transpose())).eval();
  return have;
}

void EkfSlam::predictLandmark(int idx, const Pose2& sensor, const Eigen::Matrix2d& R, Predicted& p) const {
  const int c = lo_ + 2 * idx;
  p.idx = idx;
  p.z = biasedRangeBearing(robotPose(), sensor, rangeBias(), x_(c), x_(c + 1), p.Hr, p.Hl, p.Hb);
  Pairing q;
  q.Hr = p.Hr;
  q.Hl = p.Hl;
  q.landmarkCol = c;
  q.He = p.Hb;
  q.extraCol = bc_;
  AssociationCovariance cov;
  const Eigen::MatrixXd& P = P_;
  cov.P = &P;
  cov.robotDim = rd_;
  cov.R = R;
  p.Sinv = cov.innovationCov(q).inverse();
}

bool EkfSlam::fuse(int idx, const RangeBearingObs& z, const Pose2& sensor, const Eigen::Matrix2d& R, double* nis) {
  const bool joseph = cfg_.josephUpdate;
  const int w = joseph ? 4 : 2;  // columns of U per update
  const int c = lo_ + 2 * idx, n = n_, rd = rd_, q = w * pending_, bc = bc_;
  Eigen::Matrix<double, 2, 3> Hr;
  Eigen::Matrix2d Hl;
  Eigen::Vector2d Hb;
  const Eigen::Vector2d zp = biasedRangeBearing(robotPose(), sensor, rangeBias(), x_(c), x_(c + 1), Hr, Hl, Hb);
  Eigen::Vector2d nu = rangeBearingInnovation(z, zp);
  Eigen::Matrix2d Reff = R;
  double nisPrior = 0;
  if (cfg_.iterations > 1 && !iterate(idx, z, sensor, R, Hr, Hl, Hb, nu, Reff, nisPrior)) return false;
  if (U_.rows() < x_.size() || U_.cols() < q + w) {  // grows rarely: capacity doubles
    const Eigen::Index cols = std::max<Eigen::Index>(std::max<Eigen::Index>(U_.cols(), 32), 2 * (q + w));
    U_.conservativeResize(x_.size(), cols);
    if (joseph) V_.conservativeResize(x_.size(), cols);
    HV_.conservativeResize(2, cols);
    dx_.resize(x_.size());
  }
  const Eigen::MatrixXd& V = joseph ? V_ : U_;
  auto Pn = P_.topLeftCorner(n, n);
  // A = P H^T (n x 2) from the robot's and the landmark's columns of the stored P, minus the pending terms:
  // P = P0 - U V^T, so P H^T = P0 H^T - U (H V)^T. A is built in the place of M (Joseph) or L.
  auto A = U_.block(0, q + w - 2, n, 2);
  A.noalias() = Pn.leftCols(rd) * Hr.leftCols(rd).transpose();
  A.noalias() += Pn.middleCols(c, 2) * Hl.transpose();
  if (bc >= 0) A.noalias() += Pn.col(bc) * Hb.transpose();
  if (q > 0) {
    auto HV = HV_.leftCols(q);
    HV.noalias() = Hr.leftCols(rd) * V.block(0, 0, rd, q);
    HV.noalias() += Hl * V.block(c, 0, 2, q);
    if (bc >= 0) HV.noalias() += Hb * V.block(bc, 0, 1, q);
    // Matrix-vector products (a 2-column GEMM would repack U).
    for (int k = 0; k < 2; ++k) A.col(k).noalias() -= U_.block(0, 0, n, q) * HV.row(k).transpose();
  }
  Eigen::Matrix2d S = Hr.leftCols(rd) * A.topRows(rd) + Hl * A.middleRows(c, 2);
  if (bc >= 0) S.noalias() += Hb * A.row(bc);
  if (cfg_.iterations > 1) S += Reff;  // the Huber weights of iterate()'s last iterate
  else S += huberNoise(S, nu, R);
  Eigen::LLT<Eigen::Matrix2d> llt(S);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix2d Sinv = llt.solve(Eigen::Matrix2d::Identity());
  const double d2 = cfg_.iterations > 1 ? nisPrior : nu.dot(Sinv * nu);  // at the prior
  if (!std::isfinite(d2)) return false;
  auto dx = dx_.head(n);
  dx.noalias() = A * (Sinv * nu);  // K nu
  if (!dx.allFinite()) return false;
  if (joseph) {  // U gets [K M], V [M K]: P -= K M^T + M K^T, M = A - K S / 2
    auto K = U_.block(0, q, n, 2);
    K.noalias() = A * Sinv;
    A.noalias() -= K * (0.5 * S);
    V_.block(0, q, n, 2) = A;
    V_.block(0, q + 2, n, 2) = K;
  } else {  // U gets L = A C^-T: P -= L L^T
    const Eigen::Matrix2d CinvT = llt.matrixL().solve(Eigen::Matrix2d::Identity()).transpose();
    A = (A * CinvT).eval();
  }
  ++pending_;
  x_.head(n) += dx;
  if (rd == 3) x_(2) = wrapAngle(x_(2));
  if (nis) *nis = d2;
  return true;
}

Eigen::Matrix2d EkfSlam::huberNoise(const Eigen::Matrix2d& HPH, const Eigen::Vector2d& nu, const Eigen::Matrix2d& R) const {
  Eigen::Matrix2d Reff = R;
  if (cfg_.huberThreshold > 0)  // Huber weights w = c / |r| on the measurement noise: R_ii / w
    for (int i = 0; i < 2; ++i) {
      const double r = std::abs(nu(i)) / std::sqrt(HPH(i, i) + R(i, i));
      if (r > cfg_.huberThreshold) Reff(i, i) = R(i, i) * (r / cfg_.huberThreshold);
    }
  return Reff;
}

bool EkfSlam::iterate(int idx, const RangeBearingObs& z, const Pose2& sensor, const Eigen::Matrix2d& R,
                      Eigen::Matrix<double, 2, 3>& Hr, Eigen::Matrix2d& Hl, Eigen::Vector2d& Hb,
                      Eigen::Vector2d& nu, Eigen::Matrix2d& Reff, double& nisPrior) const {
  // y = [robot, range bias (when estimated), landmark]: rd + e + 2 <= 6 rows of the state.
  const int c = lo_ + 2 * idx, rd = rd_, e = bc_ >= 0 ? 1 : 0, l = rd + e, d = l + 2,
            q = (cfg_.josephUpdate ? 4 : 2) * pending_;
  // Prior block of the robot, the range bias and the landmark, with the pending covariance terms: P = P0 - U V^T.
  int rows[6] = {0, 1, 2, 0, 0, 0};
  if (e) rows[rd] = bc_;
  rows[l] = c, rows[l + 1] = c + 1;
  Eigen::Matrix<double, 6, 6> Pyy = Eigen::Matrix<double, 6, 6>::Zero();
  for (int a = 0; a < d; ++a)
    for (int b = 0; b < d; ++b) Pyy(a, b) = P_(rows[a], rows[b]);
  if (q > 0) {  // the pending terms' rows of the block, gathered once
    const Eigen::MatrixXd& V = cfg_.josephUpdate ? V_ : U_;
    Uy_.resize(d, q);
    Vy_.resize(d, q);
    for (int a = 0; a < d; ++a) Uy_.row(a) = U_.row(rows[a]).head(q), Vy_.row(a) = V.row(rows[a]).head(q);
    Pyy.topLeftCorner(d, d).noalias() -= Uy_ * Vy_.transpose();
  }
  const auto Hy = [&](const Eigen::Matrix<double, 2, 3>& hr, const Eigen::Matrix2d& hl, const Eigen::Vector2d& hb) {
    Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
    H.leftCols(rd) = hr.leftCols(rd);
    if (e) H.col(rd) = hb;
    H.block<2, 2>(0, l) = hl;
    return H;
  };
  const auto Py = Pyy.topLeftCorner(d, d);
  Eigen::Matrix<double, 2, 6> H = Hy(Hr, Hl, Hb);
  Reff = huberNoise(H.leftCols(d) * Py * H.leftCols(d).transpose(), nu, R);
  const Pose2 x0 = robotPose();
  const Eigen::Vector2d m0(x_(c), x_(c + 1));
  const double b0 = rangeBias();
  Eigen::Matrix<double, 6, 1> dy = Eigen::Matrix<double, 6, 1>::Zero();  // y_i - ybar
  Eigen::Vector2d nuEff = nu;  // z - h(y_i) - H_i (ybar - y_i)
  for (int it = 1; it < cfg_.iterations; ++it) {
    const auto Hd = H.leftCols(d);
    const Eigen::Matrix2d S = Hd * Py * Hd.transpose() + Reff;
    Eigen::LLT<Eigen::Matrix2d> llt(S);
    if (llt.info() != Eigen::Success) return false;
    if (it == 1) nisPrior = nu.dot(llt.solve(nu));
    Eigen::Matrix<double, 6, 1> next = Eigen::Matrix<double, 6, 1>::Zero();
    next.head(d) = Py * Hd.transpose() * llt.solve(nuEff);
    if (!next.allFinite()) return false;
    const double change = (next - dy).norm();
    dy = next;
    const Pose2 xi{x0.x + dy(0), x0.y + dy(1), rd == 3 ? wrapAngle(x0.yaw + dy(2)) : x0.yaw};
    const Eigen::Vector2d zp =
        biasedRangeBearing(xi, sensor, e ? b0 + dy(rd) : 0.0, m0(0) + dy(l), m0(1) + dy(l + 1), Hr, Hl, Hb);
    H = Hy(Hr, Hl, Hb);
    const Eigen::Vector2d residual = rangeBearingInnovation(z, zp);  // z - h(y_i)
    nuEff = residual + H.leftCols(d) * dy.head(d);
    // IRLS: the Huber weights of the residual at this iterate against the measurement sigma (r_i / sqrt(R_ii)).
    Reff = huberNoise(Eigen::Matrix2d::Zero(), residual, R);
    if (change < 1e-9) break;
  }
  nu = nuEff;
  return nu.allFinite();
}

void EkfSlam::flushUpdates() {
  if (pending_ == 0) return;
  const int n = n_, q = (cfg_.josephUpdate ? 4 : 2) * pending_;
  pending_ = 0;
  const Eigen::MatrixXd& V = cfg_.josephUpdate ? V_ : U_;
  // The lower triangle of the symmetric rank-q update (one pass over P), mirrored into the upper one while the
  // covariance guard checks it.
  auto Pn = P_.topLeftCorner(n, n);
  Pn.triangularView<Eigen::Lower>() -= U_.topLeftCorner(n, q) * V.topLeftCorner(n, q).transpose();
  guard_.checkLower(Pn, "EKF-SLAM update");
}

void EkfSlam::addLandmark(int id, const RangeBearingObs& z, const Pose2& sensor, const Eigen::Matrix2d& R) {
  Eigen::Matrix<double, 2, 3> Gx;
  Eigen::Matrix2d Gz;
  // With the range bias b the landmark is at the range z - b: dg/db = -dg/dz_range.
  const double r = z.range - rangeBias();
  const Eigen::Vector2d m = inverseRangeBearing(robotPose(), sensor, r, z.bearing, &Gx, &Gz);
  if (!m.allFinite()) return;
  flushUpdates();  // the new rows are built from the updated P
  const int n = n_, rd = rd_, g = lo_;  // g: the robot's, the range bias' and the odometry scales' columns
  reserve(n + 2);
  Eigen::Matrix<double, 2, Eigen::Dynamic> Gr = Eigen::MatrixXd::Zero(2, g);  // the odometry scales' columns 0
  Gr.leftCols(rd) = Gx.leftCols(rd);
  if (bc_ >= 0) Gr.col(bc_) = -Gz.col(0);
  const Eigen::Matrix2d Pmm = Gr * P_.topLeftCorner(g, g) * Gr.transpose() + Gz * R * Gz.transpose();
  x_.segment<2>(n) = m;
  P_.block(n, 0, 2, n).noalias() = Gr * P_.topRows(g).leftCols(n);  // P_mx, 2 x n
  P_.block(0, n, n, 2) = P_.block(n, 0, 2, n).transpose();
  P_.block<2, 2>(n, n) = 0.5 * (Pmm + Pmm.transpose());
  n_ = n + 2;
  indexOf_[id] = int(ids_.size());
  ids_.push_back(id);
}

SlamStepStats EkfSlam::update(const std::vector<RangeBearingObs>& obsIn, const Pose2& sensor, double rangeStd,
                              double bearingStd, double maxRange, double fov) {
  SlamStepStats st;
  st.observations = int(obsIn.size());
  st.landmarkIds.assign(obsIn.size(), -1);
  const double sr = (cfg_.useObservationNoise && rangeStd > 0) ? rangeStd : cfg_.rangeStd;
  const double sb = (cfg_.useObservationNoise && bearingStd > 0) ? bearingStd : deg2rad(cfg_.bearingStdDeg);
  const double rMax = maxRange > 0 ? maxRange : cfg_.maxRange;
  const double halfFov = 0.5 * (fov > 0 ? fov : cfg_.fieldOfView);

  // Valid observations only (counted rejections otherwise).
  std::vector<size_t> valid;
  for (size_t j = 0; j < obsIn.size(); ++j) {
    const auto& o = obsIn[j];
    if (std::isfinite(o.range) && std::isfinite(o.bearing) && o.range >= cfg_.minRange && o.range < 1e6 &&
        hasUsableCovariance(o))
      valid.push_back(j);
    else
      ++st.rejected;
  }
  if (valid.empty() || !finitePose(sensor)) {
    if (!finitePose(sensor)) st.rejected = st.observations;
    return st;
  }
  // Each valid measurement's noise: its own covariance where it has one, else the declared sigmas (the range's
  // growing with the range when rangeStdRel > 0); association and visibility use the reading's mean.
  std::vector<RangeBearingObs> validObs;
  for (size_t j : valid) validObs.push_back(obsIn[j]);
  const localization::ReadingNoise noise =
      localization::readingNoise(validObs, sr, sb, cfg_.rangeStdRel, cfg_.useObservationNoise);
  const std::vector<Eigen::Matrix2d>& Rk = noise.each;
  const Eigen::Matrix2d& R = noise.mean;

  // Association at the predicted state. assoc: landmark index, kUnassociated or kNewLandmark.
  std::vector<int> assoc(valid.size(), kUnassociated);
  if (cfg_.association == Association::Known) {
    const double gate = cfg_.knownGateProb > 0 ? chi2Quantile(cfg_.knownGateProb, 2) : 0;
    for (size_t k = 0; k < valid.size(); ++k) {
      const auto& o = obsIn[valid[k]];
      auto it = indexOf_.find(o.id);
      if (it == indexOf_.end()) {
        assoc[k] = kNewLandmark;
        continue;
      }
      if (gate > 0) {
        Predicted p;
        predictLandmark(it->second, sensor, Rk[k], p);
        const Eigen::Vector2d nu = rangeBearingInnovation(o, p.z);
        if (!(nu.dot(p.Sinv * nu) <= gate)) continue;
      }
      assoc[k] = it->second;
    }
  } else {
    // Predicted visibility: landmarks whose predicted measurement is within range and field of view (widened by
    // visibilitySigmas predicted sigmas). Landmarks behind the robot or out of range are no candidates, and an
    // observation is new only when it is far from every candidate.
    std::vector<Predicted> vis;
    const double k = cfg_.visibilitySigmas;
    for (int l = 0; l < int(ids_.size()); ++l) {
      Predicted p;
      predictLandmark(l, sensor, R, p);
      const Eigen::Matrix2d S = p.Sinv.inverse();
      const double sR = std::sqrt(std::max(S(0, 0), 0.0)), sB = std::sqrt(std::max(S(1, 1), 0.0));
      if (rMax > 0 && p.z(0) - k * sR > rMax) continue;
      if (halfFov > 0 && halfFov < kPi && std::abs(p.z(1)) - k * sB > halfFov) continue;
      vis.push_back(p);
    }
    std::vector<std::vector<Pairing>> cand(valid.size());
    std::vector<double> ranges(valid.size());
    for (size_t j = 0; j < valid.size(); ++j) {
      const auto& o = obsIn[valid[j]];
      ranges[j] = o.range;
      cand[j].reserve(vis.size());
      for (const Predicted& p : vis) {
        Pairing q;
        q.landmark = p.idx;
        q.nu = rangeBearingInnovation(o, p.z);
        q.Hr = p.Hr;
        q.Hl = p.Hl;
        q.landmarkCol = lo_ + 2 * p.idx;
        q.He = p.Hb;
        q.extraCol = bc_;
        q.d2 = q.nu.dot(p.Sinv * q.nu);
        if (!std::isfinite(q.d2)) q.d2 = std::numeric_limits<double>::infinity();
        cand[j].push_back(q);
      }
    }
    AssociationCovariance cov;
    const Eigen::MatrixXd& P = P_;
    cov.P = &P;
    cov.robotDim = rd_;
    cov.R = R;
    const AssociationResult r = cfg_.association == Association::Jcbb ? da_.jcbb(cand, cov, &ranges)
                                                                      : da_.nearestNeighbour(cand, cov);
    assoc = r.assoc;
    st.jcbbNodes = r.nodes;
    st.jcbbNodeLimit = r.nodeLimitHit;
  }

  // Updates with the associated landmarks (sequential EKF, each re-linearised at the current estimate),
  // then the new landmarks from the updated pose.
  double nisSum = 0;
  for (size_t k = 0; k < valid.size(); ++k) {
    if (assoc[k] < 0) continue;
    double nis = 0;
    if (fuse(assoc[k], obsIn[valid[k]], sensor, Rk[k], &nis)) {
      ++st.associated;
      nisSum += nis;
      st.dof += 2;
      st.landmarkIds[valid[k]] = ids_[size_t(assoc[k])];
    } else {
      ++st.unassociated;
    }
  }
  for (size_t k = 0; k < valid.size(); ++k) {
    if (assoc[k] == kUnassociated) ++st.unassociated;
    if (assoc[k] != kNewLandmark) continue;
    const auto& o = obsIn[valid[k]];
    int id = o.id;
    if (cfg_.association == Association::Known && id < 0) {  // known association needs an id
      ++st.unassociated;
      continue;
    }
    if (cfg_.association == Association::Known && indexOf_.count(id)) {  // added earlier in this step
      double nis = 0;
      if (fuse(indexOf_[id], o, sensor, Rk[k], &nis)) {
        ++st.associated;
        nisSum += nis;
        st.dof += 2;
        st.landmarkIds[valid[k]] = id;
      } else {
        ++st.unassociated;
      }
      continue;
    }
    if (cfg_.association != Association::Known) {  // unknown ids: our own labels
      while (indexOf_.count(nextId_)) ++nextId_;
      id = nextId_++;
    }
    const size_t before = ids_.size();
    addLandmark(id, o, sensor, Rk[k]);
    if (ids_.size() > before) {
      ++st.newLandmarks;
      st.landmarkIds[valid[k]] = id;
    } else {
      ++st.unassociated;
    }
  }
  flushUpdates();
  if (st.dof > 0) st.nis = nisSum;
  if (cfg_.adaptiveMotionNoise && cfg_.association == Association::Known) adaptive_.update(st.nis, st.dof);
  return st;
}

}  // namespace amr::slam
