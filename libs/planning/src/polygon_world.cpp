// Polygon files: obstacles as simple polygons in a rectangular workspace; validation (simple, disjoint,
// inside the bounds), exact segment test and rasterization. Predicates are the usual orientation tests
// (de Berg et al., "Computational Geometry", ch. 1-2).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "amr/core/error.hpp"
#include "amr/planning/trapezoidal_decomposition.hpp"

namespace amr::planning {

namespace {

double orient(const Point& a, const Point& b, const Point& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}
int sgn(double v) { return v > 1e-12 ? 1 : v < -1e-12 ? -1 : 0; }
bool onSegment(const Point& a, const Point& b, const Point& p) {
  return sgn(orient(a, b, p)) == 0 && std::min(a.x, b.x) - 1e-12 <= p.x && p.x <= std::max(a.x, b.x) + 1e-12 &&
         std::min(a.y, b.y) - 1e-12 <= p.y && p.y <= std::max(a.y, b.y) + 1e-12;
}
/// Closed segments intersect.
bool intersects(const Point& a, const Point& b, const Point& c, const Point& d) {
  const int o1 = sgn(orient(a, b, c)), o2 = sgn(orient(a, b, d)), o3 = sgn(orient(c, d, a)), o4 = sgn(orient(c, d, b));
  if (o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0) {
    if (o1 != 0 || o2 != 0) return true;
  }
  return onSegment(a, b, c) || onSegment(a, b, d) || onSegment(c, d, a) || onSegment(c, d, b);
}
double signedArea(const Polyline& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Point& u = p[i];
    const Point& v = p[(i + 1) % p.size()];
    a += u.x * v.y - v.x * u.y;
  }
  return a / 2;
}
bool onBoundary(const Polyline& poly, const Point& p) {
  for (size_t i = 0; i < poly.size(); ++i)
    if (onSegment(poly[i], poly[(i + 1) % poly.size()], p)) return true;
  return false;
}
/// Strictly inside (crossing number; boundary points are not inside).
bool strictlyInside(const Polyline& poly, const Point& p) {
  if (onBoundary(poly, p)) return false;
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point& a = poly[i];
    const Point& b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

}  // namespace

bool selfIntersects(const Polyline& poly) {
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Point& a = poly[i];
    const Point& b = poly[(i + 1) % n];
    if (dist(a, b) < 1e-12) return true;  // repeated vertex
    for (size_t j = i + 1; j < n; ++j) {
      const Point& c = poly[j];
      const Point& d = poly[(j + 1) % n];
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (!adjacent) {
        if (intersects(a, b, c, d)) return true;
      } else {
        // Adjacent edges share one vertex; they must not overlap (fold back).
        const Point& shared = j == i + 1 ? b : a;
        const Point& u = j == i + 1 ? a : b;
        const Point& w = j == i + 1 ? d : c;
        if (sgn(orient(u, shared, w)) == 0 &&
            (w.x - shared.x) * (u.x - shared.x) + (w.y - shared.y) * (u.y - shared.y) > 0)
          return true;
      }
    }
  }
  return false;
}

PolygonWorld readPolygonFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throwBadInput(file.string(), "cannot open polygon file");
  PolygonWorld w;
  bool haveBounds = false;
  std::vector<long> lines;
  std::string line;
  long lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ss(line);
    std::string kw;
    if (!(ss >> kw)) continue;
    if (kw == "bounds") {
      if (!(ss >> w.xmin >> w.ymin >> w.xmax >> w.ymax) || !(w.xmax > w.xmin) || !(w.ymax > w.ymin))
        throwBadInput(file.string(), lineNo, "expected 'bounds XMIN YMIN XMAX YMAX' with XMAX > XMIN, YMAX > YMIN");
      haveBounds = true;
    } else if (kw == "polygon") {
      Polyline p;
      std::string tok;
      while (ss >> tok) {
        const auto comma = tok.find(',');
        try {
          if (comma == std::string::npos) throw 0;
          size_t u1 = 0, u2 = 0;
          const double x = std::stod(tok.substr(0, comma), &u1), y = std::stod(tok.substr(comma + 1), &u2);
          if (u1 != comma || u2 != tok.size() - comma - 1 || !std::isfinite(x) || !std::isfinite(y)) throw 0;
          p.push_back({x, y});
        } catch (...) {
          throwBadInput(file.string(), lineNo, "bad vertex '" + tok + "' (expected x,y)");
        }
      }
      if (p.size() >= 2 && dist(p.front(), p.back()) < 1e-12) p.pop_back();
      if (p.size() < 3) throwBadInput(file.string(), lineNo, "a polygon needs at least 3 vertices");
      if (selfIntersects(p)) throwBadInput(file.string(), lineNo, "polygon is self-intersecting");
      if (std::abs(signedArea(p)) < 1e-12) throwBadInput(file.string(), lineNo, "polygon has zero area");
      w.obstacles.push_back(std::move(p));
      lines.push_back(lineNo);
    } else {
      throwBadInput(file.string(), lineNo, "unknown keyword '" + kw + "' (expected bounds or polygon)");
    }
  }
  if (!haveBounds) throwBadInput(file.string(), "missing 'bounds XMIN YMIN XMAX YMAX' line");
  for (size_t i = 0; i < w.obstacles.size(); ++i) {
    for (const Point& p : w.obstacles[i])
      if (!(p.x > w.xmin && p.x < w.xmax && p.y > w.ymin && p.y < w.ymax))
        throwBadInput(file.string(), lines[i], "polygon vertex outside the bounds (must be strictly inside)");
    for (size_t j = i + 1; j < w.obstacles.size(); ++j) {
      const auto& A = w.obstacles[i];
      const auto& B = w.obstacles[j];
      bool cross = strictlyInside(A, B[0]) || strictlyInside(B, A[0]);
      for (size_t a = 0; a < A.size() && !cross; ++a)
        for (size_t b = 0; b < B.size() && !cross; ++b)
          cross = intersects(A[a], A[(a + 1) % A.size()], B[b], B[(b + 1) % B.size()]);
      if (cross)
        throwBadInput(file.string(), lines[j],
                      "polygon touches or overlaps the polygon of line " + std::to_string(lines[i]));
    }
  }
  return w;
}

Loops PolygonWorld::freeLoops() const {
  Loops loops;
  loops.push_back({{xmin, ymin}, {xmax, ymin}, {xmax, ymax}, {xmin, ymax}});
  for (Polyline p : obstacles) {
    if (signedArea(p) > 0) std::reverse(p.begin(), p.end());  // holes clockwise
    loops.push_back(std::move(p));
  }
  return loops;
}

bool PolygonWorld::pointFree(const Point& p) const {
  if (!(p.x >= xmin && p.x <= xmax && p.y >= ymin && p.y <= ymax)) return false;
  for (const auto& o : obstacles)
    if (strictlyInside(o, p)) return false;
  return true;
}

bool PolygonWorld::segmentFree(const Point& a, const Point& b) const {
  if (!pointFree(a) || !pointFree(b)) return false;
  const double dx = b.x - a.x, dy = b.y - a.y, L2 = dx * dx + dy * dy;
  for (const auto& o : obstacles) {
    // Parameters where the segment meets the polygon boundary; the pieces between must be outside.
    std::vector<double> ts{0.0, 1.0};
    for (size_t i = 0; i < o.size(); ++i) {
      const Point& c = o[i];
      const Point& d = o[(i + 1) % o.size()];
      if (!intersects(a, b, c, d)) continue;
      const double den = dx * (d.y - c.y) - dy * (d.x - c.x);
      if (std::abs(den) > 1e-15) {
        ts.push_back(((c.x - a.x) * (d.y - c.y) - (c.y - a.y) * (d.x - c.x)) / den);
      } else if (L2 > 0) {
        ts.push_back(((c.x - a.x) * dx + (c.y - a.y) * dy) / L2);
        ts.push_back(((d.x - a.x) * dx + (d.y - a.y) * dy) / L2);
      }
    }
    std::sort(ts.begin(), ts.end());
    for (size_t k = 0; k + 1 < ts.size(); ++k) {
      const double t0 = std::clamp(ts[k], 0.0, 1.0), t1 = std::clamp(ts[k + 1], 0.0, 1.0);
      if (t1 - t0 < 1e-12) continue;
      const double t = (t0 + t1) / 2;
      if (strictlyInside(o, {a.x + t * dx, a.y + t * dy})) return false;
    }
  }
  return true;
}

maps::OccupancyGrid rasterize(const PolygonWorld& w, double resolution) {
  const int W = std::max(1, int(std::ceil((w.xmax - w.xmin) / resolution - 1e-9)));
  const int H = std::max(1, int(std::ceil((w.ymax - w.ymin) / resolution - 1e-9)));
  maps::OccupancyGrid g(W, H, resolution, Pose2{w.xmin, w.ymin, 0}, maps::OccupancyGrid::kFree);
  for (const auto& o : w.obstacles) {
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (const auto& p : o) {
      x0 = std::min(x0, p.x);
      y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x);
      y1 = std::max(y1, p.y);
    }
    const int c0 = std::max(0, int((x0 - w.xmin) / resolution) - 1), c1 = std::min(W - 1, int((x1 - w.xmin) / resolution) + 1);
    const int r0 = std::max(0, int((y0 - w.ymin) / resolution) - 1), r1 = std::min(H - 1, int((y1 - w.ymin) / resolution) + 1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        const Point p{w.xmin + (c + 0.5) * resolution, w.ymin + (r + 0.5) * resolution};
        if (strictlyInside(o, p) || onBoundary(o, p)) g.at(c, r) = maps::OccupancyGrid::kOccupied;
      }
  }
  return g;
}

}  // namespace amr::planning
