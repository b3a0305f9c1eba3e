// Planar check of rawlog steps and projection of elevated range-bearing readings (amr/io/planarity.hpp).
#include "amr/io/planarity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "amr/core/error.hpp"

namespace amr::io {

std::string Planarity::projectionNote() const {
  if (projected == 0) return "";
  char v[32];
  std::snprintf(v, sizeof v, "%.1f", rad2deg(maxElevation));
  return std::to_string(projected) + " range-bearing readings have an elevation (up to " + v +
         " deg): their horizontal range r cos(elevation) is used";
}

Planarity projectToPlane(std::vector<RawlogStep>& steps, const std::string& file, bool allowOutOfPlane) {
  Planarity p;
  for (auto& s : steps) {
    if (s.odometry) {
      const Eigen::Vector3d& o = s.odometry->outOfPlane;
      p.maxZ = std::max(p.maxZ, std::abs(o(0)));
      p.maxTilt = std::max({p.maxTilt, std::abs(o(1)), std::abs(o(2))});
    }
    for (auto& l : s.landmarks)
      for (auto& it : l.items)
        if (it.elevation != 0 && std::isfinite(it.elevation)) {
          p.maxElevation = std::max(p.maxElevation, std::abs(it.elevation));
          it.range *= std::cos(it.elevation);
          it.elevation = 0;
          ++p.projected;
        }
  }
  if (!allowOutOfPlane && (p.maxZ > 1e-3 || p.maxTilt > 1e-3)) {
    char amounts[64];
    std::snprintf(amounts, sizeof amounts, "%.3g m in z, %.3g deg of pitch or roll", p.maxZ, rad2deg(p.maxTilt));
    throwBadInput(file, std::string("the robot moves in 3-D (odometry increments up to ") + amounts +
                            "): amr estimates planar poses (x, y, yaw); --force-planar uses the motion's planar part");
  }
  return p;
}

}  // namespace amr::io
