// Unicycle process model, EKF prediction step: Thrun, Burgard, Fox, "Probabilistic Robotics" (2005),
// eq. 5.9 (exact circular-arc motion) and Table 7.1 lines 2-7 (mu' = g(u, mu), Sigma' = G Sigma G^T + V M V^T).
// Euler and midpoint (RK2) discretisations of xdot = v cos th, ydot = v sin th, thdot = w are the usual
// first/second-order approximations of the same arc.
#include "amr/localization/unicycle.hpp"

#include <cmath>
#include <string>

#include "amr/core/error.hpp"

namespace amr::localization {

Integration parseIntegration(const std::string& name) {
  if (name == "euler") return Integration::Euler;
  if (name == "rk2") return Integration::RK2;
  if (name == "exact") return Integration::Exact;
  throw BadInput("--integration: '" + name + "' is not one of euler, rk2, exact");
}

const char* integrationName(Integration i) {
  switch (i) {
    case Integration::Euler: return "euler";
    case Integration::RK2: return "rk2";
    default: return "exact";
  }
}

UnicycleControl controlFromVelocity(double v, double w, double dt) { return {v * dt, w * dt}; }

namespace {
// sin(a)/a and its derivative-friendly series near 0.
double sinc(double a) { return std::abs(a) < 1e-4 ? 1.0 - a * a / 6.0 : std::sin(a) / a; }
// (1 - cos a)/a
double cosc(double a) { return std::abs(a) < 1e-4 ? a / 2.0 - a * a * a / 24.0 : (1.0 - std::cos(a)) / a; }
}  // namespace

UnicycleControl controlFromOdometry(const Pose2& d) {
  const double chord = std::hypot(d.x, d.y);
  // Direction of travel: forward if the chord points ahead of the half-turn direction.
  const double half = d.yaw / 2.0;
  const double along = d.x * std::cos(half) + d.y * std::sin(half);
  const double sgn = along < 0 ? -1.0 : 1.0;
  return {sgn * chord / sinc(half), d.yaw};
}

Pose2 unicyclePredict(const Pose2& x, const UnicycleControl& u, Integration integ) {
  Pose2 o;
  switch (integ) {
    case Integration::Euler:
      o.x = x.x + u.ds * std::cos(x.yaw);
      o.y = x.y + u.ds * std::sin(x.yaw);
      break;
    case Integration::RK2:
      o.x = x.x + u.ds * std::cos(x.yaw + u.dtheta / 2);
      o.y = x.y + u.ds * std::sin(x.yaw + u.dtheta / 2);
      break;
    case Integration::Exact: {
      // ds/dth (sin(th+dth) - sin th) = ds [sinc(dth) cos th - cosc(dth) sin th], continuous at dth = 0.
      const double s = sinc(u.dtheta), c = cosc(u.dtheta);
      o.x = x.x + u.ds * (s * std::cos(x.yaw) - c * std::sin(x.yaw));
      o.y = x.y + u.ds * (s * std::sin(x.yaw) + c * std::cos(x.yaw));
      break;
    }
  }
  o.yaw = wrapAngle(x.yaw + u.dtheta);
  return o;
}

void unicycleJacobians(const Pose2& x, const UnicycleControl& u, Integration integ, Eigen::Matrix3d& F,
                       Eigen::Matrix<double, 3, 2>& G) {
  F.setIdentity();
  G.setZero();
  G(2, 1) = 1.0;
  switch (integ) {
    case Integration::Euler: {
      const double c = std::cos(x.yaw), s = std::sin(x.yaw);
      F(0, 2) = -u.ds * s;
      F(1, 2) = u.ds * c;
      G(0, 0) = c;
      G(1, 0) = s;
      break;
    }
    case Integration::RK2: {
      const double a = x.yaw + u.dtheta / 2, c = std::cos(a), s = std::sin(a);
      F(0, 2) = -u.ds * s;
      F(1, 2) = u.ds * c;
      G(0, 0) = c;
      G(1, 0) = s;
      G(0, 1) = -u.ds * s / 2;
      G(1, 1) = u.ds * c / 2;
      break;
    }
    case Integration::Exact: {
      const double th = x.yaw, dth = u.dtheta;
      const double sc = sinc(dth), cc = cosc(dth);
      const double c = std::cos(th), s = std::sin(th);
      F(0, 2) = u.ds * (-sc * s - cc * c);
      F(1, 2) = u.ds * (sc * c - cc * s);
      G(0, 0) = sc * c - cc * s;
      G(1, 0) = sc * s + cc * c;
      // d/d(dth) of sinc and cosc.
      double dsc, dcc;
      if (std::abs(dth) < 1e-3) {
        dsc = -dth / 3.0;
        dcc = 0.5 - dth * dth / 8.0;
      } else {
        dsc = (dth * std::cos(dth) - std::sin(dth)) / (dth * dth);
        dcc = (dth * std::sin(dth) - (1.0 - std::cos(dth))) / (dth * dth);
      }
      G(0, 1) = u.ds * (dsc * c - dcc * s);
      G(1, 1) = u.ds * (dsc * s + dcc * c);
      break;
    }
  }
}

Eigen::Matrix3d unicycleCovariance(const Pose2& x, const Eigen::Matrix3d& P, const UnicycleControl& u,
                                   Integration integ, const MotionNoise& n) {
  Eigen::Matrix3d F;
  Eigen::Matrix<double, 3, 2> G;
  unicycleJacobians(x, u, integ, F, G);
  Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
  const double ds2 = u.ds * u.ds, dth2 = u.dtheta * u.dtheta;
  M(0, 0) = n.a1 * ds2 + n.a2 * dth2;
  M(1, 1) = n.a3 * ds2 + n.a4 * dth2;
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  Q(0, 0) = Q(1, 1) = n.floorXY;
  Q(2, 2) = n.floorYaw;
  Eigen::Matrix3d Pn = F * P * F.transpose() + G * M * G.transpose() + Q;
  return 0.5 * (Pn + Pn.transpose());
}

Pose2 composePredict(const Pose2& x, const Pose2& d) { return x.compose(d); }

Eigen::Matrix3d robotToWorldCovariance(double theta, const Eigen::Matrix3d& C) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G(0, 0) = c, G(0, 1) = -s, G(1, 0) = s, G(1, 1) = c;
  return G * C * G.transpose();
}

Eigen::Matrix3d composeCovariance(const Pose2& x, const Eigen::Matrix3d& P, const Pose2& d, const Eigen::Matrix3d& M) {
  const double c = std::cos(x.yaw), s = std::sin(x.yaw);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -s * d.x - c * d.y;
  F(1, 2) = c * d.x - s * d.y;
  Eigen::Matrix3d Pn = F * P * F.transpose() + robotToWorldCovariance(x.yaw, M);
  return 0.5 * (Pn + Pn.transpose());
}

Eigen::Matrix3d composeCovariance(const Pose2& x, const Eigen::Matrix3d& P, const Pose2& d, const MotionNoise& n) {
  const double d2 = d.x * d.x + d.y * d.y, t2 = d.yaw * d.yaw;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  M(0, 0) = M(1, 1) = n.a1 * d2 + n.a2 * t2 + n.floorXY;
  M(2, 2) = n.a3 * d2 + n.a4 * t2 + n.floorYaw;
  return composeCovariance(x, P, d, M);
}

}  // namespace amr::localization
