// Dijkstra over points of the portals of a cell decomposition (Latombe, "Robot Motion Planning", 1991, ch. 5-6:
// connectivity graph, channel, path through the cells' common boundaries; each portal's midpoint and its two ends
// drawn in), then the shortest path through the chosen channel's portals by the funnel algorithm (Lee & Preparata
// 1984).
#include "portal_search.hpp"

#include <algorithm>
#include <cmath>
#include "amr/core/graph_search.hpp"
#include "amr/planning/funnel.hpp"

namespace amr::planning::detail {

namespace {
// A portal's end drawn in by half a cell (a quarter of a short portal).
Point drawnIn(const Portal& p, bool endA) {
  const double len = dist(p.a, p.b), in = len > 0 ? std::min(0.5, 0.25 * len) / len : 0.0;
  const Point &e = endA ? p.a : p.b, &o = endA ? p.b : p.a;
  return {e.x + in * (o.x - e.x), e.y + in * (o.y - e.y)};
}
Point nodePoint(const Portal& p, int slot) { return slot == 0 ? p.mid() : drawnIn(p, slot == 1); }
}  // namespace

PortalPath searchPortals(const std::vector<Portal>& portals, const std::vector<std::vector<int>>& cellPortals,
                         const std::vector<Point>& cellCentre, int startCell, int goalCell, const Point& start,
                         const Point& goal, const std::function<bool(const Point&, const Point&)>& segmentOk,
                         int portalPoints) {
  const int kNodes = portalPoints == 3 ? 3 : 1;  // slot 0 the midpoint, 1 and 2 the ends drawn in
  PortalPath out;
  if (startCell < 0 || goalCell < 0) return out;
  if (startCell == goalCell && segmentOk(start, goal)) {
    out.found = true;
    out.points = out.searchPoints = {start, goal};
    out.cells = {startCell};
    return out;
  }
  const int P = int(portals.size()), N = kNodes * P;
  const int S = N, G = N + 1;  // virtual nodes; node v < N is slot v % kNodes of portal v / kNodes
  auto pos = [&](int v) { return v == S ? start : v == G ? goal : nodePoint(portals[size_t(v / kNodes)], v % kNodes); };
  // Edge ids: 2 * cell + (1 when the edge goes through the cell's centre).
  auto edge = [&](int u, int v, int cell, auto&& relax) {
    const Point a = pos(u), b = pos(v), c = cellCentre[size_t(cell)];
    // Two portals on one straight side of the cell: the segment between them runs along the cell's
    // border (touching the obstacle there), so go through the cell's interior instead.
    auto onLine = [](const Portal& p, const Portal& q) {
      return (p.a.x == p.b.x && q.a.x == q.b.x && std::abs(p.a.x - q.a.x) < 1e-12) ||
             (p.a.y == p.b.y && q.a.y == q.b.y && std::abs(p.a.y - q.a.y) < 1e-12);
    };
    const bool sameSide = u < N && v < N && onLine(portals[size_t(u / kNodes)], portals[size_t(v / kNodes)]);
    if (!sameSide && segmentOk(a, b)) relax(v, dist(a, b), 2 * cell);
    else if (segmentOk(a, c) && segmentOk(c, b)) relax(v, dist(a, c) + dist(c, b), 2 * cell + 1);
  };
  const SearchResult r = graphSearch(
      size_t(N) + 2, {{S, 0.0}},
      [&](int u, auto&& relax) {
        if (u == S) {
          for (int q : cellPortals[size_t(startCell)])
            for (int k = 0; k < kNodes; ++k) edge(u, kNodes * q + k, startCell, relax);
          return;
        }
        const int pu = u / kNodes;
        for (int cell : {portals[size_t(pu)].cellA, portals[size_t(pu)].cellB}) {
          for (int q : cellPortals[size_t(cell)])
            if (q != pu)
              for (int k = 0; k < kNodes; ++k) edge(u, kNodes * q + k, cell, relax);
          if (cell == goalCell) edge(u, G, cell, relax);
        }
      },
      NoHeuristic{}, [G](int v) { return v == G; });
  if (!r.found()) return out;
  out.found = true;
  std::vector<int> crossed;  // the portals in order, from the start
  for (int v = G; v != -1; v = r.parent[size_t(v)]) {
    out.searchPoints.push_back(pos(v));
    if (v < N) crossed.push_back(v / kNodes);
    const int e = r.via[size_t(v)];
    if (e >= 0 && (e & 1)) out.searchPoints.push_back(cellCentre[size_t(e / 2)]);
    if (e >= 0) out.cells.push_back(e / 2);
  }
  std::reverse(out.searchPoints.begin(), out.searchPoints.end());
  std::reverse(out.cells.begin(), out.cells.end());
  std::reverse(crossed.begin(), crossed.end());
  // Each portal's ends as left / right seen from the cell before it towards the cell after it (cells[k + 1]),
  // drawn in (a shortest path hugs the corners it turns around, and one touching the C-obstacles would not pass
  // the collision checks).
  std::vector<Point> left, right;
  for (size_t k = 0; k < crossed.size(); ++k) {
    const Portal& p = portals[size_t(crossed[k])];
    const Point& next = cellCentre[size_t(out.cells[k + 1])];
    const Point m = p.mid();
    const Point n{-(p.b.y - p.a.y), p.b.x - p.a.x};  // a normal of the portal
    const double side = n.x * (next.x - m.x) + n.y * (next.y - m.y);
    const Point d = side >= 0 ? n : Point{-n.x, -n.y};  // the direction of travel through it
    const bool aLeft = d.x * (p.a.y - m.y) - d.y * (p.a.x - m.x) > 0;
    left.push_back(drawnIn(p, aLeft));
    right.push_back(drawnIn(p, !aLeft));
  }
  out.points = funnelPath(start, goal, left, right);
  // The funnel's path lies in the channel; should rounding put a segment on an obstacle, Dijkstra's points stand.
  for (size_t k = 0; k + 1 < out.points.size(); ++k)
    if (!segmentOk(out.points[k], out.points[k + 1])) {
      out.points = out.searchPoints;
      break;
    }
  return out;
}

}  // namespace amr::planning::detail
