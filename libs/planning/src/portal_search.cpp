// Dijkstra over portal midpoints of a cell decomposition (Latombe, "Robot Motion Planning", 1991, ch. 5-6:
// connectivity graph, channel, path through the midpoints of the cells' common boundaries).
#include "portal_search.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace amr::planning::detail {

PortalPath searchPortals(const std::vector<Portal>& portals, const std::vector<std::vector<int>>& cellPortals,
                         const std::vector<Point>& cellCentre, int startCell, int goalCell, const Point& start,
                         const Point& goal, const std::function<bool(const Point&, const Point&)>& segmentOk) {
  PortalPath out;
  if (startCell < 0 || goalCell < 0) return out;
  if (startCell == goalCell && segmentOk(start, goal)) {
    out.found = true;
    out.points = {start, goal};
    out.cells = {startCell};
    return out;
  }
  const int P = int(portals.size());
  const int S = P, G = P + 1;  // virtual nodes
  std::vector<double> d(size_t(P) + 2, INFINITY);
  std::vector<int> par(size_t(P) + 2, -1), parCell(size_t(P) + 2, -1);
  std::vector<char> viaCentre(size_t(P) + 2, 0);  // reached through its cell's centre
  auto pos = [&](int v) { return v == S ? start : v == G ? goal : portals[size_t(v)].mid(); };
  using It = std::pair<double, int>;
  std::priority_queue<It, std::vector<It>, std::greater<It>> pq;
  d[size_t(S)] = 0;
  pq.push({0, S});
  auto relax = [&](int u, int v, int cell) {
    const Point a = pos(u), b = pos(v), c = cellCentre[size_t(cell)];
    double nd = d[size_t(u)] + dist(a, b);
    bool via = false;
    if (nd >= d[size_t(v)] - 1e-12) return;
    // Two portals on one straight side of the cell: the segment between them runs along the cell's
    // border (touching the obstacle there), so go through the cell's interior instead.
    auto onLine = [](const Portal& p, const Portal& q) {
      return (p.a.x == p.b.x && q.a.x == q.b.x && std::abs(p.a.x - q.a.x) < 1e-12) ||
             (p.a.y == p.b.y && q.a.y == q.b.y && std::abs(p.a.y - q.a.y) < 1e-12);
    };
    const bool sameSide = u < P && v < P && onLine(portals[size_t(u)], portals[size_t(v)]);
    if (sameSide || !segmentOk(a, b)) {
      nd = d[size_t(u)] + dist(a, c) + dist(c, b);
      if (nd >= d[size_t(v)] - 1e-12 || !segmentOk(a, c) || !segmentOk(c, b)) return;
      via = true;
    }
    d[size_t(v)] = nd;
    par[size_t(v)] = u;
    parCell[size_t(v)] = cell;
    viaCentre[size_t(v)] = via;
    pq.push({nd, v});
  };
  while (!pq.empty()) {
    const auto [du, u] = pq.top();
    pq.pop();
    if (du > d[size_t(u)]) continue;
    if (u == G) break;
    if (u == S) {
      for (int v : cellPortals[size_t(startCell)]) relax(u, v, startCell);
      continue;
    }
    for (int cell : {portals[size_t(u)].cellA, portals[size_t(u)].cellB}) {
      for (int v : cellPortals[size_t(cell)])
        if (v != u) relax(u, v, cell);
      if (cell == goalCell) relax(u, G, cell);
    }
  }
  if (!std::isfinite(d[size_t(G)])) return out;
  out.found = true;
  for (int v = G; v != -1; v = par[size_t(v)]) {
    out.points.push_back(pos(v));
    if (viaCentre[size_t(v)]) out.points.push_back(cellCentre[size_t(parCell[size_t(v)])]);
    if (parCell[size_t(v)] >= 0) out.cells.push_back(parCell[size_t(v)]);
  }
  std::reverse(out.points.begin(), out.points.end());
  std::reverse(out.cells.begin(), out.cells.end());
  return out;
}

}  // namespace amr::planning::detail
