// Ray casting by sphere tracing on the Euclidean distance transform: J. C. Hart, "Sphere tracing: a
// geometric method for the antialiased ray tracing of implicit surfaces", The Visual Computer 12(10), 1996.
// Safe step: a point p in a cell whose centre is d cells from the nearest non-free cell centre is at least
// d - sqrt(2) cells from every non-free cell square (both centres are within sqrt(2)/2 of their squares).
// Closer than that the ray walks cell by cell (Amanatides & Woo 1987), so the hit is exact.
// Surface normal: normalised gradient of the (bilinear) distance field just in front of the hit.
#include "amr/maps/ray_casting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace amr::maps {

RayCaster::RayCaster(const maps::OccupancyGrid& grid, double unknownGapCells, int minObstacleCells) : grid_(&grid) {
  state_.resize(grid.size());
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
  cosO_ = std::cos(grid.origin().yaw);
  sinO_ = std::sin(grid.origin().yaw);
}

int RayCaster::stateAt(double x, double y) const {
  int c, r;
  grid_->worldToCell(x, y, c, r);
  if (!grid_->inside(c, r)) return 3;
  return state_[grid_->index(c, r)];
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
  const int stepX = dx > 0 ? 1 : -1, stepY = dy > 0 ? 1 : -1;
  const double invX = std::abs(dx) > 1e-12 ? 1.0 / std::abs(dx) : std::numeric_limits<double>::infinity();
  const double invY = std::abs(dy) > 1e-12 ? 1.0 / std::abs(dy) : std::numeric_limits<double>::infinity();
  constexpr double kSafe = 1.41421356237 + 1e-6;

  double t = 0;
  int c = int(std::floor(gx)), r = int(std::floor(gy));
  uint64_t n = 0;
  for (;;) {
    ++n;
    if (c < 0 || r < 0 || c >= W || r >= H) {
      out.result = RayResult::OutOfMap;
      break;
    }
    const size_t i = size_t(r) * size_t(W) + size_t(c);
    const uint8_t s = state_[i];
    if (s == 1) {
      out.result = RayResult::Hit;
      break;
    }
    if (s == 2) {
      out.result = RayResult::Unknown;
      break;
    }
    const float d = df_.dist[i];
    const double jump = double(d) - kSafe;
    if (jump > 1.0) {
      t += jump;
      if (t >= tMax) break;
      c = int(std::floor(gx + t * dx));
      r = int(std::floor(gy + t * dy));
      continue;
    }
    // Cell step: advance to the nearer of the next vertical / horizontal cell border.
    const double px = gx + t * dx, py = gy + t * dy;
    const double bx = std::max(0.0, stepX > 0 ? (c + 1 - px) : (px - c));
    const double by = std::max(0.0, stepY > 0 ? (r + 1 - py) : (py - r));
    const double tx = std::isfinite(invX) ? bx * invX : invX, ty = std::isfinite(invY) ? by * invY : invY;
    if (tx < ty) {
      t += tx;
      c += stepX;
    } else {
      t += ty;
      r += stepY;
    }
    if (t >= tMax) break;
  }
  samples += n;
  if (out.result == RayResult::MaxRange || t >= tMax) {
    out.result = RayResult::MaxRange;
    out.range = maxRange;
    return out;
  }
  if (out.result == RayResult::OutOfMap) {
    // Exact exit through the grid border (0 when the ray starts outside).
    double tExit = std::numeric_limits<double>::infinity();
    if (std::abs(dx) > 1e-12) tExit = std::min(tExit, ((dx > 0 ? W : 0) - gx) / dx);
    if (std::abs(dy) > 1e-12) tExit = std::min(tExit, ((dy > 0 ? H : 0) - gy) / dy);
    const bool startInside = gx >= 0 && gy >= 0 && gx < W && gy < H;
    t = startInside ? std::max(0.0, std::min(t, tExit)) : 0.0;
    if (t >= tMax) {
      out.result = RayResult::MaxRange;
      out.range = maxRange;
      return out;
    }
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
