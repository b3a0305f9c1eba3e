#pragma once
// Online odometry self-calibration: two scale factors, k_s on the increment's translation and k_theta on its
// rotation, estimated with the pose as an augmented EKF state (Roy & Thrun, "Online self-calibration for mobile
// robots", ICRA 1999; Martinelli, Tomatis & Siegwart, "Simultaneous localization and odometry self calibration
// for mobile robot", Autonomous Robots 22(1), 2007). Wheel radii and a drive's response are rarely what the
// odometry assumes: MRCLAM's robots travel ~0.92 and turn ~0.9 of their reported motion, and an uncalibrated
// filter dead-reckons that error through every stretch without landmarks.
//
// The filter's measurements depend on the pose only, so the scales ride along the 3-state EKF: this class keeps
// k, its covariance P_kk and the cross-covariance C = P_xk. Prediction x' = x (+) d(k) with
//   d(k) = (k_s R((k_theta - 1) dtheta / 2) (dx, dy), k_theta dtheta)
// (a scaled turn also turns the chord by half the change) gives F = dx'/dx, G = dx'/dk and
//   P_xx' = F P_xx F^T + Q + F C G^T + G C^T F^T + G P_kk G^T,  C' = F C + G P_kk,  P_kk' = P_kk + Q_k.
// A pose update from (xbar, Pbar) to (x+, P+) moves k as the linear-Gaussian conditional (the Kalman gain of an
// unobserved state, K_k = C^T Pbar^-1 K_x): with J = C^T Pbar^-1,
//   k += J (x+ - xbar),  P_kk -= J (Pbar - P+) J^T,  C = P+ J^T,
// which composes exactly over several updates from the same prior.
#include <Eigen/Core>

#include "amr/core/pose2.hpp"

namespace amr::localization {

struct OdometryCalibrationConfig {
  bool enabled = true;
  /// Sigmas of the scales at the start (about 1). Rotation is the less reliable: the systematic errors of wheel
  /// odometry are dominated by the effective wheelbase and unequal wheel diameters, which turn the robot
  /// (Borenstein & Feng, "Measurement and correction of systematic odometry errors in mobile robots", IEEE TRA
  /// 12(6), 1996), while a wheel radius is known to a few per cent.
  double translationPriorStd = 0.03, rotationPriorStd = 0.1;
  double driftStd = 0.003;  ///< random walk of k_s per sqrt(m) travelled and of k_theta per sqrt(rad) turned
  double minScale = 0.5, maxScale = 1.5;
};

/// d(k) = scaledIncrement(d, k_s, k_theta) for the scales k = (k_s, k_theta), and in `J` (when given) d d(k) / d k,
/// both in the robot frame.
Pose2 scaledOdometryIncrement(const Pose2& d, const Eigen::Vector2d& k, Eigen::Matrix<double, 3, 2>* J = nullptr);

class OdometryCalibration {
 public:
  explicit OdometryCalibration(OdometryCalibrationConfig cfg = {});

  /// The increment corrected by the current scales, d(k).
  Pose2 corrected(const Pose2& d) const;
  /// After the EKF predicted from `xPrev` by corrected(d) with covariance `P` (= F P_xx F^T + Q): adds the terms
  /// of the scales' uncertainty to `P` and propagates C and P_kk. `d` is the increment as measured.
  void predict(const Pose2& xPrev, const Pose2& d, Eigen::Matrix3d& P);
  /// After a pose update from (Pbar) to (P+), `dx` = x+ - xbar (angle wrapped).
  void update(const Eigen::Matrix3d& Pbar, const Eigen::Vector3d& dx, const Eigen::Matrix3d& Ppost);
  /// The pose was reset (a recovery, a new start): it no longer correlates with the scales.
  void forgetCorrelation() { C_.setZero(); }

  bool enabled() const { return cfg_.enabled; }
  const Eigen::Vector2d& scales() const { return k_; }  ///< (k_s, k_theta)
  const Eigen::Matrix2d& covariance() const { return Pkk_; }

 private:
  OdometryCalibrationConfig cfg_;
  Eigen::Vector2d k_{1, 1};
  Eigen::Matrix2d Pkk_;
  Eigen::Matrix<double, 3, 2> C_ = Eigen::Matrix<double, 3, 2>::Zero();
};

}  // namespace amr::localization
