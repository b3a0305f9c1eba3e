// Configuration space of a disc robot on an occupancy grid (Lozano-Pérez, "Spatial planning: a
// configuration space approach", IEEE Trans. Computers 32(2), 1983): obstacles grown by the robot radius
// (amr::maps::inflate), plus the workspace clearance from the exact EDT.
#include <algorithm>
#include <cmath>

#include "amr/core/error.hpp"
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
  const int c = int(std::floor(g.x)), r = int(std::floor(g.y));
  return isFree(c, r);
}

double CSpace::clearanceAt(const Point& g) const {
  const int c = std::clamp(int(std::floor(g.x)), 0, width - 1), r = std::clamp(int(std::floor(g.y)), 0, height - 1);
  return clearance[idx(c, r)];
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
