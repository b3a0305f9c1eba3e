// Path smoothing by a uniform cubic B-spline (C. de Boor, "A Practical Guide to Splines", 1978; the basis
// B0 = (1-u)^3/6, B1 = (3u^3 - 6u^2 + 4)/6, B2 = (-3u^3 + 3u^2 + 3u + 1)/6, B3 = u^3/6 on each span, curvature
// kappa = |x'y'' - y'x''| / |p'|^3), with the path's vertices as control points. The curve lies in the convex
// hull of each span's four control points and is obtained from its control polygon by corner cutting, so it is
// no longer than the polygon. Collisions are removed by tightening corners: control points inserted on the two
// legs of a corner at a fraction t of their length pull the curve into the corner (t halved per round).
#include "amr/planning/bspline.hpp"

#include <algorithm>
#include <cmath>

namespace amr::planning {

namespace {

struct Span {
  Point p[4];
  Point at(double u) const {
    const double v = 1 - u, b0 = v * v * v / 6, b1 = (3 * u * u * u - 6 * u * u + 4) / 6,
                 b2 = (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6, b3 = u * u * u / 6;
    return {b0 * p[0].x + b1 * p[1].x + b2 * p[2].x + b3 * p[3].x, b0 * p[0].y + b1 * p[1].y + b2 * p[2].y + b3 * p[3].y};
  }
  double curvature(double u) const {
    const double d[4] = {-(1 - u) * (1 - u) / 2, (3 * u * u - 4 * u) / 2, (-3 * u * u + 2 * u + 1) / 2, u * u / 2};
    const double dd[4] = {1 - u, 3 * u - 2, -3 * u + 1, u};
    Point d1{0, 0}, d2{0, 0};
    for (int k = 0; k < 4; ++k) {
      d1 = {d1.x + d[k] * p[k].x, d1.y + d[k] * p[k].y};
      d2 = {d2.x + dd[k] * p[k].x, d2.y + dd[k] * p[k].y};
    }
    const double s = std::hypot(d1.x, d1.y);
    if (s < 1e-9) return 0;  // a tripled end point: the span is straight there
    return std::abs(d1.x * d2.y - d1.y * d2.x) / (s * s * s);
  }
};

}  // namespace

SplineFit fitBSpline(const CSpace& cs, const Polyline& path, int maxLevel) {
  SplineFit out;
  out.path = path;
  if (path.size() < 3) {
    out.fitted = true;
    return out;
  }
  const size_t n = path.size();
  std::vector<int> level(n, 0);  // 0: plain vertex; L: legs cut at 2^-L
  for (int round = 0; round <= maxLevel + 1; ++round) {
    // Control polygon; owner[k] = the path vertex whose corner control point k belongs to.
    std::vector<Point> c;
    std::vector<size_t> owner;
    auto push = [&](const Point& p, size_t v) {
      c.push_back(p);
      owner.push_back(v);
    };
    push(path[0], 0);
    push(path[0], 0);
    for (size_t i = 0; i < n; ++i) {
      if (i > 0 && i + 1 < n && level[i] > 0) {
        const double t = std::ldexp(1.0, -level[i]);
        const Point &a = path[i - 1], &p = path[i], &b = path[i + 1];
        push({p.x + t * (a.x - p.x), p.y + t * (a.y - p.y)}, i);
        push(p, i);
        push({p.x + t * (b.x - p.x), p.y + t * (b.y - p.y)}, i);
      } else {
        push(path[i], i);
      }
    }
    push(path[n - 1], n - 1);
    push(path[n - 1], n - 1);
    Polyline curve;
    double kmax = 0;
    std::vector<size_t> bad;  // spans with a colliding sample segment
    for (size_t j = 0; j + 3 < c.size(); ++j) {
      const Span s{{c[j], c[j + 1], c[j + 2], c[j + 3]}};
      const double len = dist(c[j], c[j + 1]) + dist(c[j + 1], c[j + 2]) + dist(c[j + 2], c[j + 3]);
      const int m = std::max(8, int(std::ceil(len / 3 * 4)));  // >= 8 per span, ~4 per cell of its reach
      bool collides = false;
      for (int k = 0; k <= 4 * m; ++k) kmax = std::max(kmax, s.curvature(double(k) / (4 * m)));
      for (int k = j == 0 ? 0 : 1; k <= m; ++k) {
        const double u = double(k) / m;
        const Point q = s.at(u);
        if (!curve.empty() && !collides && !cs.segmentFreeFast(curve.back(), q)) collides = true;
        if (curve.empty() || dist(curve.back(), q) > 1e-12) curve.push_back(q);
      }
      if (collides) bad.push_back(j);
    }
    if (bad.empty()) {
      curve.front() = path.front();
      curve.back() = path.back();
      out.path = removeCollinear(curve);
      out.fitted = true;
      out.refinements = round;
      out.maxCurvature = kmax;
      return out;
    }
    bool tightened = false;
    for (size_t j : bad)
      for (size_t k = j; k < j + 4; ++k) {
        const size_t v = owner[k];
        if (v == 0 || v + 1 == n || level[v] > maxLevel) continue;
        ++level[v];
        tightened = true;
      }
    // Several control points of one span can share a corner: the increments above may count it more than once;
    // that only tightens faster.
    if (!tightened) break;
  }
  out.path = path;
  out.fitted = false;
  out.refinements = maxLevel + 1;
  return out;
}

}  // namespace amr::planning
