#pragma once
// SE(2) poses and angle helpers.
#include <cmath>

namespace amr {

constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

inline double deg2rad(double d) { return d * kPi / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / kPi; }

/// A planar pose (x, y, yaw); yaw in radians, kept in (-pi, pi] by compose().
struct Pose2 {
  double x = 0, y = 0, yaw = 0;

  /// this ⊕ d: d expressed in this pose's frame.
  Pose2 compose(const Pose2& d) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * d.x - s * d.y, y + s * d.x + c * d.y, wrapAngle(yaw + d.yaw)};
  }
  /// ⊖this
  Pose2 inverse() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {-c * x - s * y, s * x - c * y, wrapAngle(-yaw)};
  }
  /// The pose of `other` in this pose's frame: ⊖this ⊕ other.
  Pose2 between(const Pose2& other) const { return inverse().compose(other); }
  /// Transforms a point given in this pose's frame to the parent frame.
  void transformPoint(double lx, double ly, double& gx, double& gy) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    gx = x + c * lx - s * ly;
    gy = y + s * lx + c * ly;
  }
};

/// An increment d with a systematic scale error: s x its distance and t x its turn, the chord turned by half the
/// extra turn, (t - 1) d.yaw / 2 (an arc's geometry); the yaw is not wrapped. The model of the odometry scales
/// (amr/localization/odometry_calibration.hpp) and of the simulator's systematic odometry error.
inline Pose2 scaledIncrement(const Pose2& d, double s, double t) {
  const double phi = (t - 1) * d.yaw / 2, c = std::cos(phi), sn = std::sin(phi);
  return {s * (c * d.x - sn * d.y), s * (sn * d.x + c * d.y), t * d.yaw};
}

/// True when b lies within `dT` (m, Euclidean) and `dR` (rad, wrapped) of a.
inline bool posesWithin(const Pose2& a, const Pose2& b, double dT, double dR) {
  const double dx = a.x - b.x, dy = a.y - b.y;  // squared: std::hypot is a library call (the searches' hot loop)
  return dx * dx + dy * dy < dT * dT && std::abs(wrapAngle(a.yaw - b.yaw)) < dR;
}

/// A pose with a timestamp (seconds).
struct StampedPose2 {
  double t = 0;
  Pose2 pose;
};

}  // namespace amr
