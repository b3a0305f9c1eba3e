// Signed distance field of an occupancy grid with Catmull-Rom bicubic interpolation (cubic convolution,
// R. Keys, IEEE Trans. ASSP 29(6), 1981, a = -1/2; the kernel Ceres' BiCubicInterpolator uses). Distances from
// the exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012, amr::maps).
#include "amr/localization/likelihood_field.hpp"

#include <algorithm>
#include <cmath>

#include "amr/maps/distance_transform.hpp"

namespace amr::localization {

namespace {
constexpr int kPad = 2;

// Catmull-Rom weights of the four samples at -1, 0, 1, 2 for fraction t in [0, 1), and their derivatives.
inline void cubicWeights(double t, double w[4], double dw[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2 * t2 - t);
  w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
  w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
  dw[0] = 0.5 * (-3 * t2 + 4 * t - 1);
  dw[1] = 0.5 * (9 * t2 - 10 * t);
  dw[2] = 0.5 * (-9 * t2 + 8 * t + 1);
  dw[3] = 0.5 * (3 * t2 - 2 * t);
}
}  // namespace

LikelihoodField::LikelihoodField(const maps::OccupancyGrid& map, double maxDistance, double unknownSurfaceCells)
    : res_(map.resolution()), maxD_(maxDistance), origin_(map.origin()), cosYaw_(std::cos(origin_.yaw)),
      sinYaw_(std::sin(origin_.yaw)) {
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
  const double gx = (c * dx + s * dy) / res_, gy = (-s * dx + c * dy) / res_;
  return gx >= 0 && gy >= 0 && gx < w_ - 2 * kPad && gy < h_ - 2 * kPad;
}

double LikelihoodField::value(double x, double y, double* gxOut, double* gyOut) const {
  const double dx = x - origin_.x, dy = y - origin_.y;
  const double cy = cosYaw_, sy = sinYaw_;
  // Grid coordinates of the sample lattice (cell centres at integer + 0.5 of the unpadded grid).
  const double u = (cy * dx + sy * dy) / res_ - 0.5 + kPad, v = (-sy * dx + cy * dy) / res_ - 0.5 + kPad;
  // The 4 x 4 samples around (u, v) lie inside the padded grid (false for NaN too); then u, v >= 1 and truncation
  // is the floor (std::floor is a library call without SSE4.1).
  if (!(u >= 1 && v >= 1 && u < w_ - 2 && v < h_ - 2)) {
    if (gxOut) *gxOut = 0;
    if (gyOut) *gyOut = 0;
    return maxD_;
  }
  const int iu = int(u), iv = int(v);
  const double fu = iu, fv = iv;
  const int i0 = iu - 1, j0 = iv - 1;
  double wu[4], dwu[4], wv[4], dwv[4];
  cubicWeights(u - fu, wu, dwu);
  cubicWeights(v - fv, wv, dwv);
  double val = 0, du = 0, dv = 0;
  for (int j = 0; j < 4; ++j) {
    const float* row = &f_[size_t(j0 + j) * size_t(w_) + size_t(i0)];
    double rv = 0, rd = 0;
    for (int i = 0; i < 4; ++i) {
      rv += wu[i] * row[i];
      rd += dwu[i] * row[i];
    }
    val += wv[j] * rv;
    du += wv[j] * rd;
    dv += dwv[j] * rv;
  }
  // d/dworld = R(-yaw)^T d/dgrid / res
  if (gxOut) *gxOut = (cy * du - sy * dv) / res_;
  if (gyOut) *gyOut = (sy * du + cy * dv) / res_;
  return val;
}

}  // namespace amr::localization
