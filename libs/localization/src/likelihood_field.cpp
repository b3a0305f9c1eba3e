// Signed distance field of an occupancy grid with Catmull-Rom bicubic interpolation (cubic convolution,
// R. Keys, IEEE Trans. ASSP 29(6), 1981, a = -1/2; the kernel Ceres' BiCubicInterpolator uses). Distances from
// the exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012, amr::maps).
#include "amr/localization/likelihood_field.hpp"

#include <algorithm>
#include <cmath>

#include "amr/maps/distance_transform.hpp"

namespace amr::localization {


LikelihoodField::LikelihoodField(const maps::OccupancyGrid& map, double maxDistance, double unknownSurfaceCells)
    : res_(map.resolution()), maxD_(maxDistance), origin_(map.origin()), cosYaw_(std::cos(origin_.yaw) / res_),
      sinYaw_(std::sin(origin_.yaw) / res_) {
  const int W = map.width(), H = map.height();
  const size_t n = size_t(W) * size_t(H);
  // Surfaces: the occupied cells, and the unknown regions that survive a morphological opening of radius
  // `unknownSurfaceCells` (erode: unknown cells farther than it from any known cell; dilate back within the unknown).
  std::vector<uint8_t> surface(n, 0);
  if (unknownSurfaceCells >= 0) {
    std::vector<uint8_t> known(n), core(n);
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c) known[size_t(r) * size_t(W) + size_t(c)] = !map.isUnknown(c, r);
    const auto dKnown = maps::euclideanDistanceTransform(known, W, H);
    for (size_t i = 0; i < n; ++i) core[i] = !known[i] && dKnown.dist[i] > unknownSurfaceCells;
    const auto dCore = maps::euclideanDistanceTransform(core, W, H);
    for (size_t i = 0; i < n; ++i) surface[i] = !known[i] && dCore.dist[i] <= unknownSurfaceCells + 0.5;
  }
  std::vector<uint8_t> occ(n), non(n);
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const size_t i = size_t(r) * size_t(W) + size_t(c);
      occ[i] = map.isOccupied(c, r) || surface[i];
      non[i] = !occ[i];
    }
  const auto dOcc = maps::euclideanDistanceTransform(occ, W, H);
  const auto dNon = maps::euclideanDistanceTransform(non, W, H);
  w_ = W + 2 * kPad;
  h_ = H + 2 * kPad;
  f_.assign(size_t(w_) * size_t(h_), float(maxD_));
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const size_t i = size_t(r) * size_t(W) + size_t(c);
      // Zero on the surface cells that touch free (or small unknown) space; one cell per cell away from them.
      const double cells = occ[i] ? 1.0 - double(dNon.dist[i]) : double(dOcc.dist[i]);
      const double m = std::isfinite(cells) ? cells * res_ : maxD_;
      f_[size_t(r + kPad) * size_t(w_) + size_t(c + kPad)] = float(std::clamp(m, -maxD_, maxD_));
    }
}

bool LikelihoodField::inside(double x, double y) const {
  const double dx = x - origin_.x, dy = y - origin_.y;
  const double c = cosYaw_, s = sinYaw_;
  const double gx = c * dx + s * dy, gy = -s * dx + c * dy;
  return gx >= 0 && gy >= 0 && gx < w_ - 2 * kPad && gy < h_ - 2 * kPad;
}

}  // namespace amr::localization
