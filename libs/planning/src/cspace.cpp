// Configuration space of a disc robot on an occupancy grid (Lozano-Pérez, "Spatial planning: a
// configuration space approach", IEEE Trans. Computers 32(2), 1983): obstacles grown by the robot radius
// (amr::maps::inflate), plus the workspace clearance from the exact EDT.
#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "amr/core/error.hpp"
#include "amr/core/huge_pages.hpp"
#include "amr/maps/distance_transform.hpp"
#include "amr/planning/planner.hpp"

namespace amr::planning {

CSpace buildCSpace(const maps::OccupancyGrid& map, double robotRadius, bool unknownFree) {
  if (map.empty()) throw BadInput("map is empty");
  if (!(robotRadius >= 0) || !std::isfinite(robotRadius)) throw BadInput("--robot-radius must be >= 0");
  CSpace cs;
  cs.map = map;
  cs.width = map.width();
  cs.height = map.height();
  cs.resolution = map.resolution();
  cs.robotRadius = robotRadius;
  const bool unknownObstacle = !unknownFree;
  const maps::OccupancyGrid inflated =
      robotRadius > 0 ? maps::inflate(map, robotRadius, unknownObstacle) : map;
  const size_t n = map.size();
  cs.freeMask.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const int8_t v = inflated.cells()[i];
    cs.freeMask[i] = maps::OccupancyGrid::isFreeValue(v) || (unknownFree && v < 0) ? 1 : 0;
  }
  const std::vector<uint8_t> seeds = maps::obstacleMask(map, unknownObstacle);
  maps::DistanceField df = maps::euclideanDistanceTransform(seeds, cs.width, cs.height, false);
  cs.clearance = std::move(df.dist);
  std::vector<uint8_t> blocked(n);
  for (size_t i = 0; i < n; ++i) blocked[i] = cs.freeMask[i] ? 0 : 1;
  cs.freeDist = maps::euclideanDistanceTransform(blocked, cs.width, cs.height, false).dist;
  return cs;
}

Point CSpace::toGrid(const Point& w) const {
  Point g;
  map.worldToGrid(w.x, w.y, g.x, g.y);
  return g;
}

Point CSpace::toWorld(const Point& g) const {
  Point w;
  map.origin().transformPoint(g.x * resolution, g.y * resolution, w.x, w.y);
  return w;
}

bool CSpace::pointFree(const Point& g) const {
  // The rule of segmentFree for a segment of length 0: every closed cell square the point touches is free
  // (a point on a cell border touches two or four cells), so a valid start never begins a colliding path.
  constexpr double eps = 1e-9;
  const double fx = g.x - std::floor(g.x), fy = g.y - std::floor(g.y);
  if (fx > eps && fx < 1 - eps && fy > eps && fy < 1 - eps) return isFree(int(std::floor(g.x)), int(std::floor(g.y)));
  return segmentFree(g, g);
}

double CSpace::clearanceAt(const Point& g) const {
  const int c = std::clamp(int(std::floor(g.x)), 0, width - 1), r = std::clamp(int(std::floor(g.y)), 0, height - 1);
  return clearance[idx(c, r)];
}

double bilinear(const std::vector<float>& f, int width, int height, const Point& g) {
  // Cell centres sit at (c + 0.5, r + 0.5); clamp to the outermost centres.
  const auto at = [&](int c, int r) { return double(f[size_t(r) * size_t(width) + size_t(c)]); };
  const double x = std::clamp(g.x - 0.5, 0.0, double(width - 1)), y = std::clamp(g.y - 0.5, 0.0, double(height - 1));
  const int c = std::min(int(x), std::max(width - 2, 0)), r = std::min(int(y), std::max(height - 2, 0));
  const int c1 = std::min(c + 1, width - 1), r1 = std::min(r + 1, height - 1);
  const double fx = x - c, fy = y - r;
  return (1 - fy) * ((1 - fx) * at(c, r) + fx * at(c1, r)) + fy * ((1 - fx) * at(c, r1) + fx * at(c1, r1));
}

Point bilinearGradient(const std::vector<float>& f, int width, int height, const Point& g) {
  const auto at = [&](int c, int r) { return double(f[size_t(r) * size_t(width) + size_t(c)]); };
  auto diff = [&](int c, int r) {
    const int cl = std::max(c - 1, 0), cr = std::min(c + 1, width - 1);
    const int rd = std::max(r - 1, 0), ru = std::min(r + 1, height - 1);
    return Point{(at(cr, r) - at(cl, r)) / std::max(1, cr - cl), (at(c, ru) - at(c, rd)) / std::max(1, ru - rd)};
  };
  const double x = std::clamp(g.x - 0.5, 0.0, double(width - 1)), y = std::clamp(g.y - 0.5, 0.0, double(height - 1));
  const int c = std::min(int(x), std::max(width - 2, 0)), r = std::min(int(y), std::max(height - 2, 0));
  const int c1 = std::min(c + 1, width - 1), r1 = std::min(r + 1, height - 1);
  const double fx = x - c, fy = y - r;
  const Point d00 = diff(c, r), d10 = diff(c1, r), d01 = diff(c, r1), d11 = diff(c1, r1);
  return {(1 - fy) * ((1 - fx) * d00.x + fx * d10.x) + fy * ((1 - fx) * d01.x + fx * d11.x),
          (1 - fy) * ((1 - fx) * d00.y + fx * d10.y) + fy * ((1 - fx) * d01.y + fx * d11.y)};
}

double CSpace::clearanceSmooth(const Point& g) const { return bilinear(clearance, width, height, g); }

Point CSpace::clearanceGradient(const Point& g) const { return bilinearGradient(clearance, width, height, g); }

bool CSpace::segmentFreeFast(const Point& a, const Point& b) const {
  // A point p of a free cell with centre distance d to the nearest non-free cell centre is at least
  // d - sqrt(2) from every non-free closed square (half a diagonal for each square), and at least
  // its distance to the border from the outside of the map; the segment inside that disc is free.
  constexpr double kHalfDiagonals = 1.4142135623730951, kMinStride = 1.0, kExactPiece = 2.0;
  const double L = dist(a, b);
  if (!pointFree(a) || !pointFree(b)) return false;
  if (L < 1e-12) return true;
  const double ux = (b.x - a.x) / L, uy = (b.y - a.y) / L;
  double t = 0;
  while (t < L) {
    const Point p{a.x + t * ux, a.y + t * uy};
    const int c = int(std::floor(p.x)), r = int(std::floor(p.y));
    if (!isFree(c, r)) return false;
    const double border = std::min(std::min(p.x, width - p.x), std::min(p.y, height - p.y));
    const double stride = std::min(double(freeDist[idx(c, r)]) - kHalfDiagonals, border);
    if (stride >= kMinStride) {
      t += stride;
      continue;
    }
    const double t1 = std::min(L, t + kExactPiece);
    if (!segmentFree(p, t1 >= L ? b : Point{a.x + t1 * ux, a.y + t1 * uy})) return false;
    t = t1;
  }
  return true;
}

bool CSpace::segmentFree(const Point& a, const Point& b) const {
  constexpr double eps = 1e-9;
  const double xmin = std::min(a.x, b.x), xmax = std::max(a.x, b.x);
  const int c0 = int(std::ceil(xmin - eps)) - 1, c1 = int(std::floor(xmax + eps));
  const double dx = b.x - a.x, dy = b.y - a.y;
  for (int c = c0; c <= c1; ++c) {
    const double xa = std::max(double(c), xmin), xb = std::min(double(c + 1), xmax);
    if (xa > xb + eps) continue;
    double ya, yb;
    if (std::abs(dx) < 1e-12) {
      ya = std::min(a.y, b.y);
      yb = std::max(a.y, b.y);
    } else {
      const double y1 = a.y + (xa - a.x) / dx * dy, y2 = a.y + (xb - a.x) / dx * dy;
      ya = std::min(y1, y2);
      yb = std::max(y1, y2);
    }
    const int r0 = int(std::ceil(ya - eps)) - 1, r1 = int(std::floor(yb + eps));
    for (int r = r0; r <= r1; ++r) {
      // Closed squares touched only within eps of their boundary at the very ends are still checked.
      if (!isFree(c, r)) {
        // Exclude cells the segment only reaches by the eps slack (not truly touching).
        const double cx0 = c, cx1 = c + 1, cy0 = r, cy1 = r + 1;
        if (xb < cx0 - eps || xa > cx1 + eps || yb < cy0 - eps || ya > cy1 + eps) continue;
        return false;
      }
    }
  }
  return true;
}

double pathLength(const Polyline& p) {
  double L = 0;
  for (size_t i = 1; i < p.size(); ++i) L += dist(p[i - 1], p[i]);
  return L;
}

int firstCollision(const CSpace& cs, const Polyline& p) {
  if (p.size() == 1) return cs.pointFree(p[0]) ? -1 : 0;
  for (size_t i = 1; i < p.size(); ++i)
    if (!cs.segmentFree(p[i - 1], p[i])) return int(i - 1);
  return -1;
}

double minClearance(const CSpace& cs, const Polyline& p) {
  double m = INFINITY;
  for (size_t i = 0; i < p.size(); ++i) {
    m = std::min(m, cs.clearanceAt(p[i]));
    if (i + 1 < p.size()) {
      const double L = dist(p[i], p[i + 1]);
      const int n = int(std::ceil(L / 0.25));
      for (int k = 1; k < n; ++k) {
        const double t = double(k) / n;
        m = std::min(m, cs.clearanceAt({p[i].x + t * (p[i + 1].x - p[i].x), p[i].y + t * (p[i + 1].y - p[i].y)}));
      }
    }
  }
  return m;
}

void keepFreedMemory(size_t hugeReserveBytes) {
  // glibc serves blocks >= M_MMAP_THRESHOLD by mmap and unmaps them on free, so every full-grid buffer of a
  // build starts on fresh pages and pays one page fault per 4 kB touched; from the heap, freed buffers are
  // reused by the next ones and the pages stay mapped.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // The heap grown once by hugeReserveBytes, advised for transparent huge pages and given back to malloc
  // untouched: the buffers carved from it later fault one 2 MB page instead of 512 small ones.
  static size_t reserved = 0;
  if (hugeReserveBytes <= reserved) return;
  const size_t bytes = std::min<size_t>(hugeReserveBytes, (size_t(1) << 30) - (size_t(8) << 20));  // below the threshold
  if (void* p = std::malloc(bytes)) {
    adviseHugePages(p, bytes);
    std::free(p);
    reserved = bytes;
  }
}

double msSince(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Polyline removeCollinear(const Polyline& p) {
  if (p.size() < 3) return p;
  Polyline out{p[0]};
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    const Point& a = out.back();
    const Point& b = p[i];
    const Point& c = p[i + 1];
    const double cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
    const double dot = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
    if (std::abs(cross) < 1e-9 && dot > 0) continue;
    if (dist(a, b) < 1e-12) continue;
    out.push_back(b);
  }
  out.push_back(p.back());
  return out;
}

}  // namespace amr::planning
