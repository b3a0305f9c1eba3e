#pragma once
// Range-bearing measurement model to known point landmarks (Probabilistic Robotics, ch. 6.6 and
// Table 7.2 / 7.3: EKF localization with known and unknown correspondences).
#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "amr/core/pose2.hpp"
#include "amr/io/simulator.hpp"

namespace amr::localization {

using io::Landmark;  // the project's one landmark type and CSV format (amr/io)

struct LandmarkMap {
  std::vector<Landmark> landmarks;
  /// Index of the landmark with `id`, -1 if none.
  int indexOf(int id) const;
};

/// Reads a landmark CSV with io::readLandmarksCsv ("id,x,y", optional header, '#' comments) and
/// also rejects an empty map and duplicate ids. Throws BadInput naming the file (and line).
LandmarkMap readLandmarks(const std::filesystem::path& file);

/// One range-bearing observation in the sensor frame; id -1 when unknown.
struct RangeBearingObs {
  int id = -1;
  double range = 0, bearing = 0;
};

/// Predicted [range, bearing] of landmark (mx, my) from robot pose x with the sensor at `sensor` on
/// the robot, and H = dh/d(x, y, theta).
Eigen::Vector2d predictRangeBearing(const Pose2& x, const Pose2& sensor, double mx, double my,
                                    Eigen::Matrix<double, 2, 3>* H = nullptr);

/// z - h with the bearing wrapped to (-pi, pi].
Eigen::Vector2d rangeBearingInnovation(const RangeBearingObs& z, const Eigen::Vector2d& predicted);

}  // namespace amr::localization
