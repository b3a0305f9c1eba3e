// A* on the 8-connected grid (P. Hart, N. Nilsson, B. Raphael, "A Formal Basis for the Heuristic
// Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2), 1968). Moves cost 1 (orthogonal) and
// sqrt(2) (diagonal); a diagonal move needs both orthogonal neighbours free (no corner cutting).
// Octile heuristic h = max(dx,dy) + (sqrt2 - 1) min(dx,dy): admissible and consistent, so the first
// expansion of the goal is optimal.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "amr/planning/astar.hpp"
#include "amr/core/graph_search.hpp"

namespace amr::planning {

namespace {
constexpr double kSqrt2 = 1.4142135623730951;
}

GridPath astarGrid(const CSpace& cs, int sc, int sr, int gc, int gr, size_t* expanded) {
  GridPath out;
  if (!cs.isFree(sc, sr) || !cs.isFree(gc, gr)) return out;
  const int W = cs.width;
  auto h = [&](int v) {
    const double dx = std::abs(v % W - gc), dy = std::abs(v / W - gr);
    return std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy);
  };
  auto neighbours = [&](int u, auto&& relax) { forEachGridMove(cs, u, relax); };
  const int t = int(cs.idx(gc, gr));
  const SearchResult r = graphSearch(cs.freeMask.size(), {{int(cs.idx(sc, sr)), 0.0}}, neighbours, h,
                                     [t](int v) { return v == t; });
  if (expanded) *expanded = r.expanded;
  if (!r.found()) return out;
  out.found = true;
  out.cost = r.cost[size_t(t)];
  for (int v : r.pathTo(t)) out.cells.push_back({v % W, v / W});
  return out;
}

namespace {
class AStarPlanner : public Planner {
 public:
  std::string name() const override { return "astar"; }
  void setup(const CSpace& cs) override { cs_ = &cs; }
  using Planner::solve;
  Plan solve(const Query& q, const SolveOptions& /*opt*/) override {
    const auto t0 = std::chrono::steady_clock::now();
    Plan plan;
    const int sc = int(std::floor(q.start.x)), sr = int(std::floor(q.start.y));
    const int gc = int(std::floor(q.goal.x)), gr = int(std::floor(q.goal.y));
    size_t expanded = 0;
    GridPath gp = astarGrid(*cs_, sc, sr, gc, gr, &expanded);
    plan.stats["expanded"] = expanded;
    if (!gp.found) {
      plan.reason = "the goal cell is not reachable from the start cell (8-connected, no corner cutting)";
    } else {
      plan.found = true;
      Polyline p{q.start};
      for (const auto& [c, r] : gp.cells) p.push_back({c + 0.5, r + 0.5});
      p.push_back(q.goal);
      plan.waypoints = removeCollinear(p);
      plan.stats["grid_cost"] = gp.cost;
    }
    plan.timeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  }

 private:
  const CSpace* cs_ = nullptr;
};
}  // namespace

std::unique_ptr<Planner> makeAStarPlanner() { return std::make_unique<AStarPlanner>(); }

}  // namespace amr::planning
