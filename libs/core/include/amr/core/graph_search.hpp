#pragma once
// The project's one graph search: best-first search from one or several sources with costs, A* when
// a heuristic is given (P. Hart, N. Nilsson, B. Raphael, "A Formal Basis for the Heuristic
// Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2), 1968), Dijkstra when it is zero
// (E. Dijkstra, "A note on two problems in connexion with graphs", Numer. Math. 1, 1959). With a
// consistent heuristic the first expansion of a goal is optimal. Nodes are 0..n-1; the graph is
// implicit: `neighbours(u, relax)` calls `relax(v, w, edge)` for each edge u -> v of weight w >= 0
// (`edge` is any id the caller wants back, e.g. the arc or the cell it went through). Ties in f are broken
// by the smaller node id. In core so that every layer (io tours, planning) uses this one search.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <utility>
#include <vector>

namespace amr {

struct SearchResult {
  int goal = -1;                 ///< the goal node expanded first (-1: none reached)
  size_t expanded = 0;
  std::vector<double> cost;      ///< cost from the nearest source (INFINITY: not reached)
  std::vector<int32_t> parent;   ///< -1 at sources and unreached nodes
  std::vector<int32_t> via;      ///< the `edge` id that reached each node (-1 at sources)
  bool found() const { return goal >= 0; }
  bool reached(int v) const { return std::isfinite(cost[size_t(v)]); }
  /// Nodes from the source to `v` (v reached).
  std::vector<int> pathTo(int v) const {
    std::vector<int> p;
    for (int u = v; u != -1; u = parent[size_t(u)]) p.push_back(u);
    std::reverse(p.begin(), p.end());
    return p;
  }
  /// The source the path to `v` starts from.
  int rootOf(int v) const {
    while (parent[size_t(v)] != -1) v = parent[size_t(v)];
    return v;
  }
};

struct NoHeuristic {
  double operator()(int) const { return 0; }
};
struct NoGoal {
  bool operator()(int) const { return false; }
};

/// Searches from `sources` ((node, initial cost) pairs) until a node with isGoal(node) is expanded or
/// everything reachable is expanded. `heuristic(v)` must be consistent (0 gives Dijkstra).
template <class Neighbours, class Heuristic = NoHeuristic, class IsGoal = NoGoal>
SearchResult graphSearch(size_t n, const std::vector<std::pair<int, double>>& sources, Neighbours&& neighbours,
                         Heuristic heuristic = {}, IsGoal isGoal = {}) {
  SearchResult r;
  r.cost.assign(n, INFINITY);
  r.parent.assign(n, -1);
  r.via.assign(n, -1);
  using Item = std::pair<double, int>;  // f = g + h, node
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (const auto& [s, c] : sources)
    if (c < r.cost[size_t(s)]) {
      r.cost[size_t(s)] = c;
      open.push({c + heuristic(s), s});
    }
  std::vector<uint8_t> closed(n, 0);
  int u = -1;
  auto relax = [&](int v, double w, int edge) {
    if (closed[size_t(v)]) return;
    const double ng = r.cost[size_t(u)] + w;
    if (ng < r.cost[size_t(v)]) {
      r.cost[size_t(v)] = ng;
      r.parent[size_t(v)] = u;
      r.via[size_t(v)] = edge;
      open.push({ng + heuristic(v), v});
    }
  };
  while (!open.empty()) {
    u = open.top().second;
    open.pop();
    if (closed[size_t(u)]) continue;
    closed[size_t(u)] = 1;
    ++r.expanded;
    if (isGoal(u)) {
      r.goal = u;
      break;
    }
    neighbours(u, relax);
  }
  return r;
}

}  // namespace amr
