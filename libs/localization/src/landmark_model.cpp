// Range-bearing landmark model: Thrun, Burgard, Fox, "Probabilistic Robotics" (2005), eq. 6.40
// (r = sqrt(q), phi = atan2(dy, dx) - theta) and its Jacobian, Table 7.2 line 12. Here the sensor
// may be mounted off the robot's origin: s = x (+) sensorPose, so d(s)/d(theta) adds a lever arm.
// Inverse model m = s + r (cos(theta_s + b), sin(theta_s + b)) (Table 10.1 line 17) and the SE(2)
// composition Jacobians (Smith, Self, Cheeseman 1990; Blanco, "A tutorial on SE(3) transformation
// parameterizations and on-manifold optimization", 2010, sec. 5.1 for the planar case).
#include "amr/localization/landmark_model.hpp"

#include <cmath>

#include "amr/core/error.hpp"

namespace amr::localization {

int LandmarkMap::indexOf(int id) const {
  for (size_t i = 0; i < landmarks.size(); ++i)
    if (landmarks[i].id == id) return int(i);
  return -1;
}

LandmarkMap readLandmarks(const std::filesystem::path& file) {
  LandmarkMap m;
  for (const Landmark& l : readLandmarksCsv(file)) {
    if (m.indexOf(l.id) >= 0) throwBadInput(file.string(), "duplicate landmark id " + std::to_string(l.id));
    m.landmarks.push_back(l);
  }
  if (m.landmarks.empty()) throwBadInput(file.string(), "no landmarks");
  return m;
}

Eigen::Vector2d predictRangeBearing(const Pose2& x, const Pose2& sensor, double mx, double my,
                                    Eigen::Matrix<double, 2, 3>* H, Eigen::Matrix2d* Hm) {
  double sx, sy;
  x.transformPoint(sensor.x, sensor.y, sx, sy);
  const double dx = mx - sx, dy = my - sy;
  const double q = std::max(dx * dx + dy * dy, 1e-12), r = std::sqrt(q);
  Eigen::Vector2d z(r, wrapAngle(std::atan2(dy, dx) - x.yaw - sensor.yaw));
  if (H) {
    // ds/dtheta
    const double dsx = -(sy - x.y), dsy = sx - x.x;
    (*H)(0, 0) = -dx / r;
    (*H)(0, 1) = -dy / r;
    (*H)(0, 2) = (-dx * dsx - dy * dsy) / r;
    (*H)(1, 0) = dy / q;
    (*H)(1, 1) = -dx / q;
    (*H)(1, 2) = (dy * dsx - dx * dsy) / q - 1.0;
  }
  if (Hm) *Hm << dx / r, dy / r, -dy / q, dx / q;
  return z;
}

Eigen::Vector2d inverseRangeBearing(const Pose2& x, const Pose2& sensor, double range, double bearing,
                                    Eigen::Matrix<double, 2, 3>* Gx, Eigen::Matrix2d* Gz) {
  double sx, sy;
  x.transformPoint(sensor.x, sensor.y, sx, sy);
  const double a = x.yaw + sensor.yaw + bearing, c = std::cos(a), s = std::sin(a);
  const Eigen::Vector2d m(sx + range * c, sy + range * s);
  if (Gx) *Gx << 1, 0, -(m(1) - x.y), 0, 1, m(0) - x.x;  // d/dtheta: the lever arm robot -> landmark
  if (Gz) *Gz << c, -range * s, s, range * c;
  return m;
}

void composeJacobians(const Pose2& a, const Pose2& b, Eigen::Matrix3d* Ja, Eigen::Matrix3d* Jb) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  if (Ja) *Ja << 1, 0, -s * b.x - c * b.y, 0, 1, c * b.x - s * b.y, 0, 0, 1;
  if (Jb) *Jb << c, -s, 0, s, c, 0, 0, 0, 1;
}

Eigen::Vector2d rangeBearingInnovation(const RangeBearingObs& z, const Eigen::Vector2d& p) {
  return {z.range - p(0), wrapAngle(z.bearing - p(1))};
}

bool hasUsableCovariance(const RangeBearingObs& z) {
  if (!z.covariance) return true;
  const Eigen::Matrix2d& c = *z.covariance;
  return c.allFinite() && c(0, 0) > 0 && c(1, 1) > 0 && c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0) > 0;
}

ReadingNoise readingNoise(const std::vector<RangeBearingObs>& obs, double sr, double sb, double rangeStdRel,
                          bool useOwn) {
  const auto sigmasAt = [&](double range) {
    Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
    R(0, 0) = sr * sr + std::pow(rangeStdRel * range, 2);
    R(1, 1) = sb * sb;
    return R;
  };
  ReadingNoise n;
  if (obs.empty()) return n;
  double meanRange = 0;
  bool own = false;
  for (const auto& o : obs) {
    const bool hasOwn = useOwn && o.covariance;
    own = own || hasOwn;
    n.each.push_back(hasOwn ? *o.covariance : sigmasAt(o.range));
    n.mean += n.each.back() / double(obs.size());
    meanRange += o.range / double(obs.size());
  }
  if (!own) n.mean = sigmasAt(meanRange);
  return n;
}

}  // namespace amr::localization
