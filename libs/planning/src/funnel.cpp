// The funnel algorithm (Lee & Preparata, Networks 14, 1984; Hershberger & Snoeyink, "Computing minimum length
// paths of a given homotopy class", CGTA 4, 1994): the apex and the two sides of the funnel of straight lines
// from it through the portals seen so far; a portal end that would cross the other side makes that side's corner
// the next vertex of the path and the new apex.
#include "amr/planning/funnel.hpp"

namespace amr::planning {

namespace {
double cross(const Point& o, const Point& a, const Point& b) {  // > 0: b lies to the left of the ray o -> a
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}
bool same(const Point& a, const Point& b) { return a.x == b.x && a.y == b.y; }
}  // namespace

Polyline funnelPath(const Point& start, const Point& goal, const std::vector<Point>& leftIn,
                    const std::vector<Point>& rightIn) {
  // Portals 0 and n + 1 are the start and the goal (degenerate segments).
  std::vector<Point> L{start}, R{start};
  L.insert(L.end(), leftIn.begin(), leftIn.end());
  R.insert(R.end(), rightIn.begin(), rightIn.end());
  L.push_back(goal), R.push_back(goal);
  Polyline path{start};
  Point apex = start, left = start, right = start;
  size_t apexAt = 0, leftAt = 0, rightAt = 0;
  for (size_t i = 1; i < L.size(); ++i) {
    const Point &l = L[i], &r = R[i];
    // The right side tightens when r is not right of it; it may not cross the left side.
    if (cross(apex, right, r) >= 0) {
      if (same(apex, right) || cross(apex, left, r) < 0 || same(left, r)) {
        right = r, rightAt = i;
      } else {  // r crosses the left side: the left corner is on the path, restart from it
        path.push_back(left);
        apex = right = left, apexAt = rightAt = leftAt;
        i = apexAt;
        continue;
      }
    }
    if (cross(apex, left, l) <= 0) {
      if (same(apex, left) || cross(apex, right, l) > 0 || same(right, l)) {
        left = l, leftAt = i;
      } else {
        path.push_back(right);
        apex = left = right, apexAt = leftAt = rightAt;
        i = apexAt;
        continue;
      }
    }
  }
  if (!same(path.back(), goal)) path.push_back(goal);
  return path;
}

}  // namespace amr::planning
