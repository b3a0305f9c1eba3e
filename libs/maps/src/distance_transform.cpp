#include "amr/maps/distance_transform.hpp"

#include <cmath>
#include <limits>

namespace amr::maps {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// 1-D squared distance transform of f (Felzenszwalb & Huttenlocher, algorithm DT(f)).
// d[q] = min_p (q - p)^2 + f[p]; arg[q] = that p.
void dt1d(const float* f, int n, float* d, int* arg, int* v, float* z) {
  int k = 0, first = 0;
  while (first < n && f[first] == kInf) ++first;
  if (first == n) {
    for (int q = 0; q < n; ++q) {
      d[q] = kInf;
      arg[q] = -1;
    }
    return;
  }
  v[0] = first;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = first + 1; q < n; ++q) {
    if (f[q] == kInf) continue;
    // Intersection of parabola q with the rightmost one of the envelope; pop those it hides.
    auto cut = [&](int p) { return ((f[q] + float(q) * q) - (f[p] + float(p) * p)) / (2.0f * float(q - p)); };
    float s = cut(v[k]);
    while (s <= z[k]) s = cut(v[--k]);  // z[0] = -inf stops it
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < float(q)) ++k;
    const float dq = float(q - v[k]);
    d[q] = dq * dq + f[v[k]];
    arg[q] = v[k];
  }
}

}  // namespace

DistanceField euclideanDistanceTransform(const std::vector<uint8_t>& seed, int width, int height,
                                         bool withNearest) {
  DistanceField out;
  out.width = width;
  out.height = height;
  const size_t n = size_t(width) * size_t(height);
  std::vector<float> g(n);
  // Pass 1: along columns (fixed col, varying row): squared distance to the nearest seed in the column.
  std::vector<int32_t> rowOf(withNearest ? n : 0);
  {
    const int m = height;
    std::vector<float> f(m), d(m), z(m + 1);
    std::vector<int> arg(m), v(m);
    for (int c = 0; c < width; ++c) {
      for (int r = 0; r < m; ++r) f[r] = seed[size_t(r) * width + c] ? 0.0f : kInf;
      dt1d(f.data(), m, d.data(), arg.data(), v.data(), z.data());
      for (int r = 0; r < m; ++r) {
        g[size_t(r) * width + c] = d[r];
        if (withNearest) rowOf[size_t(r) * width + c] = arg[r];
      }
    }
  }
  // Pass 2: along rows on the column result.
  out.dist.resize(n);
  if (withNearest) out.nearest.assign(n, -1);
  {
    const int m = width;
    std::vector<float> d(m), z(m + 1);
    std::vector<int> arg(m), v(m);
    for (int r = 0; r < height; ++r) {
      const float* f = &g[size_t(r) * width];
      dt1d(f, m, d.data(), arg.data(), v.data(), z.data());
      for (int c = 0; c < m; ++c) {
        const size_t i = size_t(r) * width + c;
        out.dist[i] = std::sqrt(d[c]);
        if (withNearest && arg[c] >= 0) {
          const int sc = arg[c];
          const int sr = rowOf[size_t(r) * width + sc];
          out.nearest[i] = sr * width + sc;
        }
      }
    }
  }
  return out;
}

std::vector<uint8_t> obstacleMask(const OccupancyGrid& grid, bool unknownIsObstacle) {
  std::vector<uint8_t> m(grid.size());
  const auto& cells = grid.cells();
  for (size_t i = 0; i < m.size(); ++i)
    m[i] = OccupancyGrid::isOccupiedValue(cells[i]) || (unknownIsObstacle && cells[i] < 0);
  return m;
}

OccupancyGrid inflate(const OccupancyGrid& grid, double radius, bool unknownIsObstacle) {
  OccupancyGrid out = grid;
  if (radius <= 0) return out;
  const auto df = euclideanDistanceTransform(obstacleMask(grid, unknownIsObstacle), grid.width(), grid.height());
  const float rCells = float(radius / grid.resolution());
  auto& cells = out.cells();
  for (size_t i = 0; i < cells.size(); ++i)
    if (df.dist[i] <= rCells) cells[i] = OccupancyGrid::kOccupied;
  return out;
}

}  // namespace amr::maps
