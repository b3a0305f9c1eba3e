#pragma once
// Unicycle process model driven by odometry increments (or v, w over dt), with three
// discretisations, its Jacobians and the propagated covariance (Thrun, Burgard, Fox,
// "Probabilistic Robotics", 2005, ch. 5.3 and Table 7.1 (EKF prediction)).
#include <Eigen/Core>
#include <string>

#include "amr/core/pose2.hpp"

namespace amr::localization {

enum class Integration { Euler, RK2, Exact };
/// "euler" | "rk2" | "exact"; throws BadInput otherwise.
Integration parseIntegration(const std::string& name);
const char* integrationName(Integration i);

/// Control over one step: travelled arc length ds (m) and heading change dtheta (rad).
struct UnicycleControl {
  double ds = 0, dtheta = 0;
};

/// Control from velocities: ds = v dt, dtheta = w dt.
UnicycleControl controlFromVelocity(double v, double w, double dt);
/// Control from an odometry increment (in the robot frame at the previous step): the constant-curvature
/// arc through the increment's end point: dtheta = delta.yaw, ds = chord / sinc(dtheta / 2), signed by
/// the direction of travel.
UnicycleControl controlFromOdometry(const Pose2& delta);

/// Odometry-style motion noise (Probabilistic Robotics Table 5.5 style): variances of the controls
///   var(ds) = a1 ds^2 + a2 dtheta^2,   var(dtheta) = a3 ds^2 + a4 dtheta^2
/// plus a floor added in the robot frame per step (so a robot at rest stays SPD).
struct MotionNoise {
  double a1 = 0.01, a2 = 0.0005, a3 = 0.001, a4 = 0.01;
  double floorXY = 1e-6, floorYaw = 1e-6;  ///< variances (m^2, rad^2) per step
};

/// x_{k+1} = f(x_k, u) with the chosen discretisation:
///   Euler:  x += ds cos(th),            y += ds sin(th)
///   RK2:    x += ds cos(th + dth/2),    y += ds sin(th + dth/2)   (midpoint rule)
///   Exact:  x += ds/dth (sin(th+dth) - sin th), y += ds/dth (cos th - cos(th+dth)), series for dth -> 0
Pose2 unicyclePredict(const Pose2& x, const UnicycleControl& u, Integration integ);
/// F = df/dx (3x3) and G = df/du (3x2) of the same discretisation.
void unicycleJacobians(const Pose2& x, const UnicycleControl& u, Integration integ, Eigen::Matrix3d& F,
                       Eigen::Matrix<double, 3, 2>& G);
/// P' = F P F^T + G M G^T + Q_floor, symmetrised.
Eigen::Matrix3d unicycleCovariance(const Pose2& x, const Eigen::Matrix3d& P, const UnicycleControl& u,
                                   Integration integ, const MotionNoise& noise);

/// Odometry increments with a lateral component (robots that report them, or increments between
/// far-apart scans that are not one arc) are integrated exactly by SE(2) composition x (+) delta, which equals
/// the exact unicycle arc when delta is one. Noise on delta: var(dx) = var(dy) = a1 d^2 + a2 dth^2,
/// var(dth) = a3 d^2 + a4 dth^2 (d = |(dx, dy)|), plus the floor.
Pose2 composePredict(const Pose2& x, const Pose2& delta);
Eigen::Matrix3d composeCovariance(const Pose2& x, const Eigen::Matrix3d& P, const Pose2& delta, const MotionNoise& noise);
/// The same with the increment's own covariance C (robot frame, x y yaw; e.g. as stored in a rawlog):
/// P' = F P F^T + R(theta) C R(theta)^T.
Eigen::Matrix3d composeCovariance(const Pose2& x, const Eigen::Matrix3d& P, const Pose2& delta,
                                  const Eigen::Matrix3d& incrementCov);
/// R(theta) C R(theta)^T: a covariance given in the robot frame at heading theta, in the world frame.
Eigen::Matrix3d robotToWorldCovariance(double theta, const Eigen::Matrix3d& C);

}  // namespace amr::localization
