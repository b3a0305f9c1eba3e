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
  /// (Inline: the scan update evaluates it ~1400 times per scan.)
  inline double value(double x, double y, double* gx = nullptr, double* gy = nullptr) const;
  /// False when (x, y) lies outside the grid.
  bool inside(double x, double y) const;
  /// True when the field's sample nearest to (x, y) is negative: the point lies inside an obstacle, at least one
  /// cell from its free side (one read, no interpolation).
  inline bool insideObstacle(double x, double y) const;
  double resolution() const { return res_; }
  double maxDistance() const { return maxD_; }

 private:
  static constexpr int kPad = 2;  // cells of maxDistance around the grid
  int w_ = 0, h_ = 0;  // padded size
  double res_ = 0, maxD_ = 0;
  Pose2 origin_;
  double cosYaw_ = 1, sinYaw_ = 0;  // of origin_.yaw divided by res_ (each lookup rotates into grid cells)
  std::vector<float> f_;  // padded by kPad cells of maxDistance
};

namespace detail {
// Catmull-Rom weights of the four samples at -1, 0, 1, 2 for fraction t in [0, 1), w(t) = C0 + t C1 + t^2 C2 +
// t^3 C3, and their derivatives, as 4-lane float vectors (the samples are floats; one SIMD lane per sample).
using Lanes = Eigen::Array4f;
inline void cubicWeights(float t, Lanes& w, Lanes& dw) {
  const Lanes c0(0.0f, 1.0f, 0.0f, 0.0f), c1(-0.5f, 0.0f, 0.5f, 0.0f), c2(1.0f, -2.5f, 2.0f, -0.5f),
      c3(-0.5f, 1.5f, -1.5f, 0.5f);
  w = c0 + t * (c1 + t * (c2 + t * c3));
  dw = c1 + t * (2.0f * c2 + t * (3.0f * c3));
}
}  // namespace detail

inline double LikelihoodField::value(double x, double y, double* gxOut, double* gyOut) const {
  const double dx = x - origin_.x, dy = y - origin_.y;
  const double cy = cosYaw_, sy = sinYaw_;
  // Grid coordinates of the sample lattice (cell centres at integer + 0.5 of the unpadded grid).
  const double u = cy * dx + sy * dy + (kPad - 0.5), v = -sy * dx + cy * dy + (kPad - 0.5);
  // The 4 x 4 samples around (u, v) lie inside the padded grid (false for NaN too); then u, v >= 1 and truncation
  // is the floor (std::floor is a library call without SSE4.1).
  if (!(u >= 1 && v >= 1 && u < w_ - 2 && v < h_ - 2)) {
    if (gxOut) *gxOut = 0;
    if (gyOut) *gyOut = 0;
    return maxD_;
  }
  const int iu = int(u), iv = int(v);
  detail::Lanes wu, dwu, wv, dwv;
  detail::cubicWeights(float(u - iu), wu, dwu);
  detail::cubicWeights(float(v - iv), wv, dwv);
  // Columns first: c = sum_j wv[j] row_j, cd = sum_j dwv[j] row_j (4 lanes each), then the dot products along u.
  const float* p = &f_[size_t(iv - 1) * size_t(w_) + size_t(iu - 1)];
  const size_t W = size_t(w_);
  using Row = Eigen::Map<const detail::Lanes>;  // unaligned
  const detail::Lanes r0 = Row(p), r1 = Row(p + W), r2 = Row(p + 2 * W), r3 = Row(p + 3 * W);
  const detail::Lanes col = wv[0] * r0 + wv[1] * r1 + wv[2] * r2 + wv[3] * r3;
  const detail::Lanes colD = dwv[0] * r0 + dwv[1] * r1 + dwv[2] * r2 + dwv[3] * r3;
  const double val = (col * wu).sum(), du = (col * dwu).sum(), dv = (colD * wu).sum();
  // d/dworld = R(-yaw)^T d/dgrid / res
  if (gxOut) *gxOut = cy * du - sy * dv;
  if (gyOut) *gyOut = sy * du + cy * dv;
  return val;
}

inline bool LikelihoodField::insideObstacle(double x, double y) const {
  const double dx = x - origin_.x, dy = y - origin_.y;
  const double u = cosYaw_ * dx + sinYaw_ * dy + kPad, v = -sinYaw_ * dx + cosYaw_ * dy + kPad;  // + 0.5: rounding
  if (!(u >= 0 && v >= 0 && u < w_ && v < h_)) return false;
  return f_[size_t(int(v)) * size_t(w_) + size_t(int(u))] < 0;
}

}  // namespace amr::localization
