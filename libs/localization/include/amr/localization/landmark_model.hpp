#pragma once
// Range-bearing measurement model to point landmarks (Probabilistic Robotics, ch. 6.6 and
// Table 7.2 / 7.3: EKF localization with known and unknown correspondences; Table 10.1: EKF SLAM),
// with its Jacobians with respect to the robot pose and the landmark, the inverse observation model
// (landmark initialisation) and the SE(2) composition Jacobians used by both filters.
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include "amr/core/pose2.hpp"
#include "amr/core/landmark.hpp"

namespace amr::localization {

using amr::Landmark;  // the project's one landmark type and CSV format (amr/core/landmark.hpp)

struct LandmarkMap {
  std::vector<Landmark> landmarks;
  /// Index of the landmark with `id`, -1 if none.
  int indexOf(int id) const;
};

/// Reads a landmark CSV with readLandmarksCsv ("id,x,y", optional header, '#' comments) and
/// also rejects an empty map and duplicate ids. Throws BadInput naming the file (and line).
LandmarkMap readLandmarks(const std::filesystem::path& file);

/// One range-bearing observation in the sensor frame; id -1 when unknown.
struct RangeBearingObs {
  RangeBearingObs(int id_ = -1, double range_ = 0, double bearing_ = 0,
                  std::optional<Eigen::Matrix2d> cov = std::nullopt)
      : id(id_), range(range_), bearing(bearing_), covariance(std::move(cov)) {}
  int id;
  double range, bearing;
  std::optional<Eigen::Matrix2d> covariance;  ///< the measurement's own noise, where the sensor gives one
};

/// Predicted [range, bearing] of landmark (mx, my) from robot pose x with the sensor at `sensor` on
/// the robot, H = dh/d(x, y, theta) and Hm = dh/d(mx, my) (= -H's first two columns).
Eigen::Vector2d predictRangeBearing(const Pose2& x, const Pose2& sensor, double mx, double my,
                                    Eigen::Matrix<double, 2, 3>* H = nullptr, Eigen::Matrix2d* Hm = nullptr);

/// Inverse observation model: the landmark m = g(x, z) seen at z = (range, bearing) from robot pose x
/// with the sensor at `sensor`, with Gx = dg/d(x, y, theta) and Gz = dg/d(range, bearing).
Eigen::Vector2d inverseRangeBearing(const Pose2& x, const Pose2& sensor, double range, double bearing,
                                    Eigen::Matrix<double, 2, 3>* Gx = nullptr, Eigen::Matrix2d* Gz = nullptr);

/// Jacobians of the SE(2) composition c = a (+) b: Ja = dc/da, Jb = dc/db (yaw last).
void composeJacobians(const Pose2& a, const Pose2& b, Eigen::Matrix3d* Ja, Eigen::Matrix3d* Jb);

/// z - h with the bearing wrapped to (-pi, pi].
Eigen::Vector2d rangeBearingInnovation(const RangeBearingObs& z, const Eigen::Vector2d& predicted);

/// The observation has no covariance of its own, or a finite, positive definite one.
bool hasUsableCovariance(const RangeBearingObs& z);

/// The measurement noise of one sensor reading, for both filters: each observation's own covariance where it has
/// one (and `useOwn`), else diag(sr^2 + (rangeStdRel r)^2, sb^2); `mean` (for the association tests) is the mean
/// of those when any observation has its own, else the sigmas' at the mean range.
struct ReadingNoise {
  std::vector<Eigen::Matrix2d> each;
  Eigen::Matrix2d mean = Eigen::Matrix2d::Zero();
};
ReadingNoise readingNoise(const std::vector<RangeBearingObs>& obs, double sr, double sb, double rangeStdRel,
                          bool useOwn);

}  // namespace amr::localization
