// Range-bearing landmark model: Thrun, Burgard, Fox, "Probabilistic Robotics" (2005), eq. 6.40
// (r = sqrt(q), phi = atan2(dy, dx) - theta) and its Jacobian, Table 7.2 line 12. Here the sensor
// may be mounted off the robot's origin: s = x (+) sensorPose, so d(s)/d(theta) adds a lever arm.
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
  for (const Landmark& l : io::readLandmarksCsv(file)) {
    if (m.indexOf(l.id) >= 0) throwBadInput(file.string(), "duplicate landmark id " + std::to_string(l.id));
    m.landmarks.push_back(l);
  }
  if (m.landmarks.empty()) throwBadInput(file.string(), "no landmarks");
  return m;
}

Eigen::Vector2d predictRangeBearing(const Pose2& x, const Pose2& sensor, double mx, double my,
                                    Eigen::Matrix<double, 2, 3>* H) {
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
  return z;
}

Eigen::Vector2d rangeBearingInnovation(const RangeBearingObs& z, const Eigen::Vector2d& p) {
  return {z.range - p(0), wrapAngle(z.bearing - p(1))};
}

}  // namespace amr::localization
