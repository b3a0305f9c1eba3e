// Shortcut smoothing (R. Geraerts, M. Overmars, "Creating high-quality paths for motion planning",
// IJRR 26(8), 2007): replace a stretch of the path by the straight segment between two of its points
// whenever that segment is collision-free. First greedily from each kept vertex to the farthest visible
// vertex, then random pairs of points on the path (seeded), each accepted only when it shortens the path.
#include "amr/planning/shortcut.hpp"

#include "amr/core/random.hpp"

namespace amr::planning {

Polyline shortcutPath(const CSpace& cs, const Polyline& path, uint64_t seed, int randomTries) {
  if (path.size() < 3) return path;
  Polyline p{path.front()};
  for (size_t i = 0; i + 1 < path.size();) {
    size_t j = path.size() - 1;
    while (j > i + 1 && !cs.segmentFreeFast(path[i], path[j])) --j;
    p.push_back(path[j]);
    i = j;
  }
  Random rng(seed);
  for (int t = 0; t < randomTries && p.size() >= 3; ++t) {
    // Cumulative arc length; two random positions s1 < s2 on different segments.
    std::vector<double> cum{0};
    for (size_t i = 1; i < p.size(); ++i) cum.push_back(cum.back() + dist(p[i - 1], p[i]));
    double s1 = rng.uniform(0, cum.back()), s2 = rng.uniform(0, cum.back());
    if (s1 > s2) std::swap(s1, s2);
    auto at = [&](double s, size_t& seg) {
      seg = size_t(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin()) - 1;
      seg = std::min(seg, p.size() - 2);
      const double L = cum[seg + 1] - cum[seg], f = L > 0 ? (s - cum[seg]) / L : 0;
      return Point{p[seg].x + f * (p[seg + 1].x - p[seg].x), p[seg].y + f * (p[seg + 1].y - p[seg].y)};
    };
    size_t i1, i2;
    const Point a = at(s1, i1), b = at(s2, i2);
    if (i1 == i2) continue;  // same segment: nothing to gain
    if (!cs.segmentFreeFast(a, b)) continue;
    const double old = (cum[i1 + 1] - s1) + (cum[i2] - cum[i1 + 1]) + (s2 - cum[i2]);
    if (dist(a, b) >= old - 1e-9) continue;
    Polyline q(p.begin(), p.begin() + long(i1) + 1);
    if (dist(q.back(), a) > 1e-9) q.push_back(a);
    if (dist(b, p[i2 + 1]) > 1e-9) q.push_back(b);
    q.insert(q.end(), p.begin() + long(i2) + 1, p.end());
    p = std::move(q);
  }
  return removeCollinear(p);
}

}  // namespace amr::planning
