#pragma once
// amr's filters estimate planar poses (x, y, yaw). A rawlog of a robot moving in 3-D (MRPT's kf-slam_6D demos:
// CActionRobotMovement3D with z, pitch and roll) cannot be read as planar without silently wrong results, while
// 3-D landmarks seen by a level sensor on a planar robot can: their horizontal range is r cos(elevation).
#include <string>
#include <vector>

#include "amr/io/rawlog_reader.hpp"

namespace amr::io {

struct Planarity {
  double maxZ = 0;          ///< largest |z| of one odometry increment, m
  double maxTilt = 0;       ///< largest |pitch| or |roll| of one increment, rad
  double maxElevation = 0;  ///< largest |elevation| of a range-bearing reading, rad
  size_t projected = 0;     ///< readings with an elevation, now planar
  /// A one-line note for the run's warnings when readings were projected, else "".
  std::string projectionNote() const;
};

/// Checks that the motion stays in the plane and projects range-bearing readings with an elevation onto it
/// (range r cos(elevation), bearing unchanged). Throws BadInput naming `file` when an increment leaves the plane
/// (|z| > 1 mm or |pitch|, |roll| > 1 mrad), unless `allowOutOfPlane` (the apps' --force-planar: the motion's
/// planar part is used as it is).
Planarity projectToPlane(std::vector<RawlogStep>& steps, const std::string& file, bool allowOutOfPlane = false);

}  // namespace amr::io
