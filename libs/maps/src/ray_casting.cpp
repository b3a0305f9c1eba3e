// Ray casting by sphere tracing on a distance transform: J. C. Hart, "Sphere tracing: a geometric method
// for the antialiased ray tracing of implicit surfaces", The Visual Computer 12(10), 1996.
// Safe step: every free cell stores the exact distance from its square to the nearest non-free cell's
// square, i.e. sqrt(max(|di| - 1, 0)^2 + max(|dj| - 1, 0)^2) over the non-free cells at offset (di, dj):
// the Euclidean distance transform of the non-free cells dilated by one cell (3 x 3). From any point of
// the cell the ray can advance that far without touching a non-free cell. Where that is short the ray
// walks cell by cell instead (J. Amanatides, A. Woo, "A fast voxel traversal algorithm for ray tracing",
// Eurographics 1987), so the hit is the exact entry point of the first occupied cell: the parameter of
// the cell border crossed, computed from the border's index (not accumulated along the walk).
// Surface normal: normalised gradient of the (bilinear) distance field just in front of the hit.
#include "amr/maps/ray_casting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace amr::maps {

RayCaster::RayCaster(const maps::OccupancyGrid& grid, double unknownGapCells, int minObstacleCells) : grid_(&grid) {
  std::vector<uint8_t> state_(grid.size());  // 0 free, 1 occupied, 2 unknown
  std::vector<uint8_t> seed(grid.size());
  for (size_t i = 0; i < grid.size(); ++i) {
    const int8_t v = grid.cells()[i];
    state_[i] = v < 0 ? 2 : (maps::OccupancyGrid::isOccupiedValue(v) ? 1 : 0);
  }
  if (unknownGapCells > 0) {
    std::vector<uint8_t> freeSeed(grid.size());
    for (size_t i = 0; i < grid.size(); ++i) freeSeed[i] = state_[i] == 0;
    const maps::DistanceField toFree = maps::euclideanDistanceTransform(freeSeed, grid.width(), grid.height());
    for (size_t i = 0; i < grid.size(); ++i)
      if (state_[i] == 2 && toFree.dist[i] <= unknownGapCells) state_[i] = 0;
  }
  if (minObstacleCells > 1) {
    // Remove small occupied blobs (8-connected), by flood fill.
    const int W = grid.width(), H = grid.height();
    std::vector<uint8_t> seen(grid.size(), 0);
    std::vector<size_t> blob, stack;
    for (size_t i0 = 0; i0 < grid.size(); ++i0) {
      if (state_[i0] != 1 || seen[i0]) continue;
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
            if (state_[j] == 1 && !seen[j]) {
              seen[j] = 1;
              stack.push_back(j);
            }
          }
      }
      if (int(blob.size()) < minObstacleCells && stack.empty())
        for (size_t i : blob) state_[i] = 0;
    }
  }
  for (size_t i = 0; i < grid.size(); ++i) seed[i] = state_[i] != 0;
  df_ = maps::euclideanDistanceTransform(seed, grid.width(), grid.height(), false);
  // Square-to-square distances: the transform of the non-free cells dilated by one cell.
  const int W = grid.width(), H = grid.height();
  std::vector<uint8_t> dilated(grid.size(), 0);
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      if (!seed[size_t(r) * size_t(W) + size_t(c)]) continue;
      for (int rr = std::max(0, r - 1); rr <= std::min(H - 1, r + 1); ++rr)
        for (int cc = std::max(0, c - 1); cc <= std::min(W - 1, c + 1); ++cc) dilated[size_t(rr) * size_t(W) + size_t(cc)] = 1;
    }
  const maps::DistanceField sq = maps::euclideanDistanceTransform(dilated, W, H, false);
  clear_.resize(grid.size());
  for (size_t i = 0; i < grid.size(); ++i)
    clear_[i] = state_[i] == 1 ? kOccupiedCell : (state_[i] == 2 ? kUnknownCell : sq.dist[i]);
  cosO_ = std::cos(grid.origin().yaw);
  sinO_ = std::sin(grid.origin().yaw);
}

int RayCaster::stateAt(double x, double y) const {
  int c, r;
  grid_->worldToCell(x, y, c, r);
  if (!grid_->inside(c, r)) return 3;
  const float v = clear_[grid_->index(c, r)];
  return v == kOccupiedCell ? 1 : (v == kUnknownCell ? 2 : 0);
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
  const double res = grid_->resolution();
  double gx, gy;
  grid_->worldToGrid(x, y, gx, gy);
  // Direction in grid coordinates (the grid may be rotated by its origin yaw).
  const double ca = std::cos(angle), sa = std::sin(angle);
  const double dx = cosO_ * ca + sinO_ * sa, dy = -sinO_ * ca + cosO_ * sa;
  const double tMax = maxRange / res;
  const int W = grid_->width(), H = grid_->height();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // The next vertical border of column c is x = c + 1 moving right, x = c moving left: the ray meets it at
  // t = (c + borderX) / dx. Likewise for rows.
  const bool movesX = std::abs(dx) > 1e-12, movesY = std::abs(dy) > 1e-12;
  const int stepX = dx > 0 ? 1 : -1, stepY = dy > 0 ? 1 : -1;
  const double invX = movesX ? 1.0 / dx : 0.0, invY = movesY ? 1.0 / dy : 0.0;
  const double borderX = (dx > 0 ? 1.0 : 0.0) - gx, borderY = (dy > 0 ? 1.0 : 0.0) - gy;
  // A jump advances by the cell's clearance shrunk by a relative 1e-5 (the float distances round).
  constexpr double kShrink = 1 - 1e-5;
  // Jump when the clearance exceeds this (cells); closer, walk (a step advances ~0.8 cells on average).
  constexpr float kJump = 1.0f;

  const bool startInside = gx >= 0 && gy >= 0 && gx < W && gy < H;
  // Where the ray leaves the grid (0 when it starts outside); the walk ends at tEnd.
  double tExit = kInf;
  if (movesX) tExit = std::min(tExit, ((dx > 0 ? W : 0) - gx) / dx);
  if (movesY) tExit = std::min(tExit, ((dy > 0 ? H : 0) - gy) / dy);
  tExit = startInside ? std::max(0.0, tExit) : 0.0;
  const double tEnd = std::min(tMax, tExit);

  double t = 0, tX = kInf, tY = kInf;
  bool walking = false;  // tX, tY are the next borders of cell (c, r)
  uint64_t n = 0;
  if (startInside) {
    int c = int(gx), r = int(gy);
    for (;;) {
      ++n;
      const float s = clear_[size_t(r) * size_t(W) + size_t(c)];
      if (s < 0) {
        out.result = s == kOccupiedCell ? RayResult::Hit : RayResult::Unknown;
        break;
      }
      if (s > kJump) {  // sphere tracing: jump
        t += double(s) * kShrink;
        if (t >= tEnd) break;
        const double px = gx + t * dx, py = gy + t * dy;
        if (!(px >= 0 && py >= 0 && px < W && py < H)) break;  // (rounding at the border)
        c = int(px);  // non-negative: truncation is floor
        r = int(py);
        walking = false;
        continue;
      }
      // Cell step: cross the nearer of the next vertical / horizontal border.
      if (!walking) {
        tX = movesX ? (c + borderX) * invX : kInf;
        tY = movesY ? (r + borderY) * invY : kInf;
        walking = true;
      }
      if (tX < tY) {
        t = tX;
        c += stepX;
        tX = (c + borderX) * invX;
      } else {
        t = tY;
        r += stepY;
        tY = (r + borderY) * invY;
      }
      if (t >= tEnd || c < 0 || r < 0 || c >= W || r >= H) break;
    }
  }
  samples += n;
  if (out.result == RayResult::MaxRange) {  // no hit before tEnd: left the grid first, or out of range
    if (tExit >= tMax) {
      out.range = maxRange;
      return out;
    }
    out.result = RayResult::OutOfMap;
    t = tExit;
  }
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
