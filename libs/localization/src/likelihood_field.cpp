// Signed distance field of an occupancy grid with Catmull-Rom bicubic interpolation (cubic convolution,
// R. Keys, IEEE Trans. ASSP 29(6), 1981, a = -1/2; the kernel Ceres' BiCubicInterpolator uses). Distances from
// the exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012, amr::maps).
#include "amr/localization/likelihood_field.hpp"

#include <algorithm>
#include <Eigen/Core>
#include <cmath>

#include "amr/maps/distance_transform.hpp"

namespace amr::localization {

namespace {
constexpr int kPad = 2;

// Catmull-Rom weights of the four samples at -1, 0, 1, 2 for fraction t in [0, 1), w(t) = C0 + t C1 + t^2 C2 +
// t^3 C3, and their derivatives, as 4-lane float vectors (the samples are floats; one SIMD lane per sample).
using Lanes = Eigen::Array4f;
inline void cubicWeights(float t, Lanes& w, Lanes& dw) {
  const Lanes c0(0.0f, 1.0f, 0.0f, 0.0f), c1(-0.5f, 0.0f, 0.5f, 0.0f), c2(1.0f, -2.5f, 2.0f, -0.5f),
      c3(-0.5f, 1.5f, -1.5f, 0.5f);
  w = c0 + t * (c1 + t * (c2 + t * c3));
  dw = c1 + t * (2.0f * c2 + t * (3.0f * c3));
}
}  // namespace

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

double LikelihoodField::value(double x, double y, double* gxOut, double* gyOut) const {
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
  Lanes wu, dwu, wv, dwv;
  cubicWeights(float(u - iu), wu, dwu);
  cubicWeights(float(v - iv), wv, dwv);
  // Columns first: c = sum_j wv[j] row_j, cd = sum_j dwv[j] row_j (4 lanes each), then the dot products along u.
  const float* p = &f_[size_t(iv - 1) * size_t(w_) + size_t(iu - 1)];
  const size_t W = size_t(w_);
  using Row = Eigen::Map<const Lanes>;  // unaligned
  const Lanes r0 = Row(p), r1 = Row(p + W), r2 = Row(p + 2 * W), r3 = Row(p + 3 * W);
  const Lanes col = wv[0] * r0 + wv[1] * r1 + wv[2] * r2 + wv[3] * r3;
  const Lanes colD = dwv[0] * r0 + dwv[1] * r1 + dwv[2] * r2 + dwv[3] * r3;
  const double val = (col * wu).sum(), du = (col * dwu).sum(), dv = (colD * wu).sum();
  // d/dworld = R(-yaw)^T d/dgrid / res
  if (gxOut) *gxOut = cy * du - sy * dv;
  if (gyOut) *gyOut = sy * du + cy * dv;
  return val;
}

}  // namespace amr::localization
