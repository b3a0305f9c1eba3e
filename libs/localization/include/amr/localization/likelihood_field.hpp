#pragma once
// Smooth scan-to-map measurement model: a signed distance field of the occupancy grid (zero at the centres of the
// occupied cells, and of the cells of large unknown regions, that border free space, positive outside, negative
// inside, clamped at +-maxDistance), interpolated by Catmull-Rom bicubic convolution so that it and its gradient are continuous.
// A beam's endpoint p(x) should lie on a surface: h(x) = f(p(x)), z = 0 — Thrun's likelihood field
// (Probabilistic Robotics 6.4, MRPT's lmLikelihoodField_Thrun) with the smooth interpolated grid of
// Cartographer's Ceres scan matcher (Hess et al., ICRA 2016), so that the EKF gets a usable Jacobian.
#include <Eigen/Core>
#include <vector>

#include "amr/core/pose2.hpp"
#include "amr/maps/occupancy_grid.hpp"

namespace amr::localization {

class LikelihoodField {
 public:
  /// `maxDistance` (m) clamps the field: endpoints farther from any surface carry no gradient (outliers).
  /// Unknown regions that survive a morphological opening of radius `unknownSurfaceCells` (cells) count as surfaces
  /// like the occupied cells: a ray-cast simulator stops at them, and an endpoint in front of an unexplored area
  /// must not be scored as if it were in open space; thinner unknown speckles (between the diverging beams of a map
  /// built from scans) do not. Negative: unknown cells are never surfaces.
  explicit LikelihoodField(const maps::OccupancyGrid& map, double maxDistance = 0.5, double unknownSurfaceCells = 2.0);

  /// Signed distance (m) at world point (x, y); gradient (per m) in gx, gy. Outside the map: maxDistance, 0.
  double value(double x, double y, double* gx = nullptr, double* gy = nullptr) const;
  /// False when (x, y) lies outside the grid.
  bool inside(double x, double y) const;
  double resolution() const { return res_; }
  double maxDistance() const { return maxD_; }

 private:
  int w_ = 0, h_ = 0;  // padded size
  double res_ = 0, maxD_ = 0;
  Pose2 origin_;
  double cosYaw_ = 1, sinYaw_ = 0;  // of origin_.yaw divided by res_ (each lookup rotates into grid cells)
  std::vector<float> f_;  // padded by kPad cells of maxDistance
};

}  // namespace amr::localization
