// Dijkstra over portal midpoints of a cell decomposition (Latombe, "Robot Motion Planning", 1991, ch. 5-6:
// connectivity graph, channel, path through the midpoints of the cells' common boundaries), then the shortest
// path through the channel's portals by the funnel algorithm (Lee & Preparata 1984).
#include "portal_search.hpp"

#include <algorithm>
#include <cmath>
#include "amr/core/graph_search.hpp"

namespace amr::planning::detail {

PortalPath searchPortals(const std::vector<Portal>& portals, const std::vector<std::vector<int>>& cellPortals,
                         const std::vector<Point>& cellCentre, int startCell, int goalCell, const Point& start,
                         const Point& goal, const std::function<bool(const Point&, const Point&)>& segmentOk,
                         const std::function<bool(const Point&, const Point&)>& pathOk) {
  PortalPath out;
  if (startCell < 0 || goalCell < 0) return out;
  if (startCell == goalCell && segmentOk(start, goal)) {
    out.found = true;
    out.points = out.midpoints = {start, goal};
    out.cells = {startCell};
    return out;
  }
  const int P = int(portals.size());
  const int S = P, G = P + 1;  // virtual nodes
  auto pos = [&](int v) { return v == S ? start : v == G ? goal : portals[size_t(v)].mid(); };
  // Edge ids: 2 * cell + (1 when the edge goes through the cell's centre).
  auto edge = [&](int u, int v, int cell, auto&& relax) {
    const Point a = pos(u), b = pos(v), c = cellCentre[size_t(cell)];
    // Two portals on one straight side of the cell: the segment between them runs along the cell's
    // border (touching the obstacle there), so go through the cell's interior instead.
    auto onLine = [](const Portal& p, const Portal& q) {
      return (p.a.x == p.b.x && q.a.x == q.b.x && std::abs(p.a.x - q.a.x) < 1e-12) ||
             (p.a.y == p.b.y && q.a.y == q.b.y && std::abs(p.a.y - q.a.y) < 1e-12);
    };
    const bool sameSide = u < P && v < P && onLine(portals[size_t(u)], portals[size_t(v)]);
    if (!sameSide && segmentOk(a, b)) relax(v, dist(a, b), 2 * cell);
    else if (segmentOk(a, c) && segmentOk(c, b)) relax(v, dist(a, c) + dist(c, b), 2 * cell + 1);
  };
  const SearchResult r = graphSearch(
      size_t(P) + 2, {{S, 0.0}},
      [&](int u, auto&& relax) {
        if (u == S) {
          for (int v : cellPortals[size_t(startCell)]) edge(u, v, startCell, relax);
          return;
        }
        for (int cell : {portals[size_t(u)].cellA, portals[size_t(u)].cellB}) {
          for (int v : cellPortals[size_t(cell)])
            if (v != u) edge(u, v, cell, relax);
          if (cell == goalCell) edge(u, G, cell, relax);
        }
      },
      NoHeuristic{}, [G](int v) { return v == G; });
  if (!r.found()) return out;
  out.found = true;
  std::vector<int> crossed;  // the portals in order, from the start
  for (int v = G; v != -1; v = r.parent[size_t(v)]) {
    out.midpoints.push_back(pos(v));
    if (v < P) crossed.push_back(v);
    const int e = r.via[size_t(v)];
    if (e >= 0 && (e & 1)) out.midpoints.push_back(cellCentre[size_t(e / 2)]);
    if (e >= 0) out.cells.push_back(e / 2);
  }
  std::reverse(out.midpoints.begin(), out.midpoints.end());
  std::reverse(out.cells.begin(), out.cells.end());
  std::reverse(crossed.begin(), crossed.end());
  // Each portal's ends as left / right seen from the cell before it towards the cell after it (cells[k + 1]),
  // drawn in by half a cell (a quarter of a short portal): a shortest path hugs the corners it turns around, and
  // a path touching the C-obstacles would not pass the collision checks.
  std::vector<Point> left, right;
  for (size_t k = 0; k < crossed.size(); ++k) {
    const Portal& p = portals[size_t(crossed[k])];
    const Point& next = cellCentre[size_t(out.cells[k + 1])];
    const Point m = p.mid();
    const Point n{-(p.b.y - p.a.y), p.b.x - p.a.x};  // a normal of the portal
    const double side = n.x * (next.x - m.x) + n.y * (next.y - m.y);
    const Point d = side >= 0 ? n : Point{-n.x, -n.y};  // the direction of travel through it
    const bool aLeft = d.x * (p.a.y - m.y) - d.y * (p.a.x - m.x) > 0;
    const double len = dist(p.a, p.b), in = len > 0 ? std::min(0.5, 0.25 * len) / len : 0.0;
    const Point a{p.a.x + in * (p.b.x - p.a.x), p.a.y + in * (p.b.y - p.a.y)};
    const Point b{p.b.x + in * (p.a.x - p.b.x), p.b.y + in * (p.a.y - p.b.y)};
    left.push_back(aLeft ? a : b);
    right.push_back(aLeft ? b : a);
  }
  out.points = amr::planning::funnelPath(start, goal, left, right);
  // The funnel's path lies in the channel; should rounding put a segment on an obstacle, the midpoints stand.
  for (size_t k = 0; k + 1 < out.points.size(); ++k)
    if (!segmentOk(out.points[k], out.points[k + 1]) || (pathOk && !pathOk(out.points[k], out.points[k + 1]))) {
      out.points = out.midpoints;
      break;
    }
  return out;
}

}  // namespace amr::planning::detail
