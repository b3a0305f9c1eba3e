// Ray casting by sphere tracing on a distance transform: J. C. Hart, "Sphere tracing: a geometric method
// for the antialiased ray tracing of implicit surfaces", The Visual Computer 12(10), 1996.
// Safe step: every free cell holds the distance from its square to the nearest non-free cell's square,
// sqrt(max(|di| - 1, 0)^2 + max(|dj| - 1, 0)^2) over the non-free cells at offset (di, dj), i.e. the
// Euclidean distance transform of the non-free cells dilated by one cell (3 x 3), rounded down to one of
// 253 values (1/8 cell steps up to 16 cells, then 3 % steps) so that it fits in a byte. From any point of
// the cell the ray can advance that far without touching a non-free cell. The grid is padded by a ring of
// "outside" cells, which count as non-free: no step ever leaves the padded grid.
// Where the clearance is short the ray walks cell by cell instead (J. Amanatides, A. Woo, "A fast voxel
// traversal algorithm for ray tracing", Eurographics 1987), so the hit is the exact entry point of the
// first occupied (or unknown, or outside) cell: the parameter of the cell border crossed, computed from the
// border's index.
// Surface normal: normalised gradient of the (bilinear) distance field just in front of the hit.
#include "amr/maps/ray_casting.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace amr::maps {
namespace {

// Cell codes: three non-free ones, then free cells by clearance.
constexpr uint8_t kOccupiedCode = 0, kUnknownCode = 1, kOutsideCode = 2, kFirstFreeCode = 3;

// Code -> clearance in cells: negative for the non-free codes, then 1/8 cell steps below 16 cells and
// steps of 3 % above (up to ~630 cells).
const std::array<double, 256> kCodeClearance = [] {
  std::array<double, 256> c{};
  c[kOccupiedCode] = -1;
  c[kUnknownCode] = -2;
  c[kOutsideCode] = -3;
  for (int q = kFirstFreeCode; q < 256; ++q) {
    const int k = q - kFirstFreeCode;
    c[size_t(q)] = k < 128 ? k / 8.0 : 16 * std::pow(1.03, k - 127);
  }
  return c;
}();

}  // namespace

RayCaster::RayCaster(const maps::OccupancyGrid& grid, double unknownGapCells, int minObstacleCells) : grid_(&grid) {
  std::vector<uint8_t> state(grid.size());  // 0 free, 1 occupied, 2 unknown
  std::vector<uint8_t> seed(grid.size());
  for (size_t i = 0; i < grid.size(); ++i) {
    const int8_t v = grid.cells()[i];
    state[i] = v < 0 ? 2 : (maps::OccupancyGrid::isOccupiedValue(v) ? 1 : 0);
  }
  if (unknownGapCells > 0) {
    std::vector<uint8_t> freeSeed(grid.size());
    for (size_t i = 0; i < grid.size(); ++i) freeSeed[i] = state[i] == 0;
    const maps::DistanceField toFree = maps::euclideanDistanceTransform(freeSeed, grid.width(), grid.height());
    for (size_t i = 0; i < grid.size(); ++i)
      if (state[i] == 2 && toFree.dist[i] <= unknownGapCells) state[i] = 0;
  }
  if (minObstacleCells > 1) {
    // Remove small occupied blobs (8-connected), by flood fill.
    const int W = grid.width(), H = grid.height();
    std::vector<uint8_t> seen(grid.size(), 0);
    std::vector<size_t> blob, stack;
    for (size_t i0 = 0; i0 < grid.size(); ++i0) {
      if (state[i0] != 1 || seen[i0]) continue;
      blob.clear();
      stack.assign(1, i0);
      seen[i0] = 1;
      while (!stack.empty() && int(blob.size()) < minObstacleCells) {
        const size_t i = stack.back();
        stack.pop_back();
        blob.push_back(i);
        const int c = int(i % size_t(W)), r = int(i / size_t(W));
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int cc = c + dc, rr = r + dr;
            if (cc < 0 || rr < 0 || cc >= W || rr >= H) continue;
            const size_t j = size_t(rr) * size_t(W) + size_t(cc);
            if (state[j] == 1 && !seen[j]) {
              seen[j] = 1;
              stack.push_back(j);
            }
          }
      }
      if (int(blob.size()) < minObstacleCells && stack.empty())
        for (size_t i : blob) state[i] = 0;
    }
  }
  for (size_t i = 0; i < grid.size(); ++i) seed[i] = state[i] != 0;
  df_ = maps::euclideanDistanceTransform(seed, grid.width(), grid.height(), false);
  // Square-to-square clearance on the padded grid: the transform of the non-free and outside cells dilated
  // by one cell.
  const int W = grid.width(), H = grid.height(), SW = W + 2, SH = H + 2;
  stride_ = SW;
  auto padded = [SW](int c, int r) { return size_t(r + 1) * size_t(SW) + size_t(c + 1); };
  std::vector<uint8_t> dilated(size_t(SW) * size_t(SH), 0);
  for (int r = -1; r <= H; ++r)
    for (int c = -1; c <= W; ++c) {
      const bool inside = c >= 0 && r >= 0 && c < W && r < H;
      if (inside && !seed[size_t(r) * size_t(W) + size_t(c)]) continue;
      for (int rr = std::max(-1, r - 1); rr <= std::min(H, r + 1); ++rr)
        for (int cc = std::max(-1, c - 1); cc <= std::min(W, c + 1); ++cc) dilated[padded(cc, rr)] = 1;
    }
  const maps::DistanceField sq = maps::euclideanDistanceTransform(dilated, SW, SH, false);
  code_.assign(size_t(SW) * size_t(SH), kOutsideCode);
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const size_t i = padded(c, r);
      const uint8_t st = state[size_t(r) * size_t(W) + size_t(c)];
      if (st != 0) {
        code_[i] = st == 1 ? kOccupiedCode : kUnknownCode;
        continue;
      }
      // The largest code not above the clearance, less a relative 1e-5 for the float rounding of the EDT.
      const double d = double(sq.dist[i]) * (1 - 1e-5);
      code_[i] = uint8_t(std::upper_bound(kCodeClearance.begin() + kFirstFreeCode, kCodeClearance.end(), d) -
                         kCodeClearance.begin() - 1);
    }
  cosO_ = std::cos(grid.origin().yaw);
  sinO_ = std::sin(grid.origin().yaw);
  invRes_ = 1.0 / grid.resolution();
}

int RayCaster::stateAt(double x, double y) const {
  int c, r;
  grid_->worldToCell(x, y, c, r);
  if (!grid_->inside(c, r)) return 3;
  const uint8_t q = code_[size_t(r + 1) * size_t(stride_) + size_t(c + 1)];
  return q == kOccupiedCode ? 1 : (q == kUnknownCode ? 2 : 0);
}

double RayCaster::clearance(double x, double y) const {
  int c, r;
  grid_->worldToCell(x, y, c, r);
  if (!grid_->inside(c, r)) return 0;
  const float d = df_.at(c, r);
  return std::isfinite(d) ? d * grid_->resolution() : std::numeric_limits<double>::infinity();
}

double RayCaster::fieldAt(double gx, double gy) const {
  // Bilinear interpolation between cell centres, clamped to the grid; +inf capped.
  const int W = df_.width, H = df_.height;
  double fx = gx - 0.5, fy = gy - 0.5;
  int c0 = int(std::floor(fx)), r0 = int(std::floor(fy));
  const double ax = fx - c0, ay = fy - r0;
  auto at = [&](int c, int r) {
    c = c < 0 ? 0 : (c >= W ? W - 1 : c);
    r = r < 0 ? 0 : (r >= H ? H - 1 : r);
    const float v = df_.at(c, r);
    return std::isfinite(v) ? double(v) : 1e6;
  };
  return (1 - ay) * ((1 - ax) * at(c0, r0) + ax * at(c0 + 1, r0)) +
         ay * ((1 - ax) * at(c0, r0 + 1) + ax * at(c0 + 1, r0 + 1));
}

RayHit RayCaster::cast(double x, double y, double angle, double maxRange, bool withNormal) const {
  RayHit out;
  // Start and direction in grid coordinates (cells; the grid may be rotated by its origin yaw).
  const double ox = x - grid_->origin().x, oy = y - grid_->origin().y;
  const double gx = (cosO_ * ox + sinO_ * oy) * invRes_, gy = (-sinO_ * ox + cosO_ * oy) * invRes_;
  const double ca = std::cos(angle), sa = std::sin(angle);
  const double dx = cosO_ * ca + sinO_ * sa, dy = -sinO_ * ca + cosO_ * sa;
  const double tMax = maxRange * invRes_;
  const int W = grid_->width(), H = grid_->height();
  if (!(gx >= 0 && gy >= 0 && gx < W && gy < H)) {
    out.result = RayResult::OutOfMap;  // starts outside: range 0
    return out;
  }
  // Cell walk: the ray meets the next vertical border of column c (x = c + 1 moving right, x = c moving
  // left) at t = (c + borderX) / dx, and the following ones every 1 / |dx|. Likewise for rows.
  constexpr double kNever = 1e300;  // border parameter along an axis the ray does not move on
  const bool movesX = std::abs(dx) > 1e-12, movesY = std::abs(dy) > 1e-12;
  const int stepX = dx > 0 ? 1 : -1, stepY = dy > 0 ? 1 : -1;
  const std::ptrdiff_t stepRow = stepY * std::ptrdiff_t(stride_);
  const double invX = movesX ? 1.0 / dx : 0.0, invY = movesY ? 1.0 / dy : 0.0;
  const double deltaX = movesX ? std::abs(invX) : 0.0, deltaY = movesY ? std::abs(invY) : 0.0;
  const double borderX = (dx > 0 ? 1.0 : 0.0) - gx, borderY = (dy > 0 ? 1.0 : 0.0) - gy;
  // Jump when the clearance exceeds this (cells); closer, walk (a step advances ~0.8 cells on average).
  constexpr double kJump = 1.0;

  const uint8_t* base = code_.data() + stride_ + 1;  // cell (0, 0) of the padded grid
  int c = int(gx), r = int(gy);  // non-negative: truncation is floor
  const uint8_t* cell = base + std::ptrdiff_t(r) * stride_ + c;
  double t = 0, s, px = gx, py = gy;
  double tX = movesX ? (c + borderX) * invX : kNever, tY = movesY ? (r + borderY) * invY : kNever;
  bool lastX = false;  // the last cell step crossed a vertical border
  uint64_t n = 0;
  for (;;) {
    ++n;
    s = kCodeClearance[*cell];
    if (s > kJump) {  // sphere tracing: jump
      t += s;
      if (t >= tMax) break;
      px += s * dx;
      py += s * dy;
      c = int(px);  // inside the grid (the outside ring is non-free): truncation is floor
      r = int(py);
      cell = base + std::ptrdiff_t(r) * stride_ + c;
      tX = movesX ? (c + borderX) * invX : kNever;
      tY = movesY ? (r + borderY) * invY : kNever;
      continue;
    }
    if (s < 0) break;  // occupied, unknown or outside
    // Cell step across the nearer border.
    lastX = tX < tY;
    if (lastX) {
      t = tX;
      tX += deltaX;
      c += stepX;
      cell += stepX;
    } else {
      t = tY;
      tY += deltaY;
      r += stepY;
      cell += stepRow;
    }
    px = gx + t * dx;
    py = gy + t * dy;
    if (t >= tMax) break;
  }
  samples += n;
  if (t >= tMax) {
    out.range = maxRange;
    return out;
  }
  // Exact entry: the parameter of the border crossed by the last step (0 when the start cell is non-free).
  if (t > 0) t = lastX ? (c - stepX + borderX) * invX : (r - stepY + borderY) * invY;
  out.result = *cell == kOccupiedCode ? RayResult::Hit : (*cell == kUnknownCode ? RayResult::Unknown : RayResult::OutOfMap);
  const double res = grid_->resolution();
  out.range = t * res;
  if (withNormal && out.result == RayResult::Hit) {
    // Gradient of the distance field a few cells in front of the hit (central differences, 2 cells apart,
    // averaged over 2, 3 and 4 cells back): smooths the staircase of a rasterised slanted wall.
    double ngx = 0, ngy = 0;
    for (double back : {2.0, 3.0, 4.0}) {
      const double bk = std::min(back, t);
      const double qx = gx + (t - bk) * dx, qy = gy + (t - bk) * dy;
      ngx += fieldAt(qx + 1, qy) - fieldAt(qx - 1, qy);
      ngy += fieldAt(qx, qy + 1) - fieldAt(qx, qy - 1);
    }
    double nn = std::hypot(ngx, ngy);
    if (nn < 1e-9) {  // degenerate: face the ray
      ngx = -dx;
      ngy = -dy;
      nn = 1;
    }
    ngx /= nn;
    ngy /= nn;
    out.nx = cosO_ * ngx - sinO_ * ngy;
    out.ny = sinO_ * ngx + cosO_ * ngy;
  }
  return out;
}

}  // namespace amr::maps
