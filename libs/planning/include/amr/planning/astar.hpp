#pragma once
// A* on the 8-connected C-space grid, octile costs, no corner cutting (the reference planner).
#include <utility>
#include <vector>

#include "amr/planning/planner.hpp"

namespace amr::planning {

struct GridPath {
  bool found = false;
  double cost = 0;                          ///< octile length in cells
  std::vector<std::pair<int, int>> cells;   ///< (col, row) from start to goal
};

/// The moves of the 8-connected grid from cell index `u`: relax(v, cost, -1) for each free neighbour, cost 1
/// or sqrt(2); a diagonal move needs both orthogonal neighbours free (no corner cutting).
template <class Relax>
void forEachGridMove(const CSpace& cs, int u, Relax&& relax) {
  static const int dc[8] = {1, 0, -1, 0, 1, -1, -1, 1};
  static const int dr[8] = {0, 1, 0, -1, 1, 1, -1, -1};
  const int uc = u % cs.width, ur = u / cs.width;
  for (int k = 0; k < 8; ++k) {
    const int vc = uc + dc[k], vr = ur + dr[k];
    if (!cs.isFree(vc, vr)) continue;
    if (k >= 4 && (!cs.isFree(uc + dc[k], ur) || !cs.isFree(uc, ur + dr[k]))) continue;
    relax(int(cs.idx(vc, vr)), k >= 4 ? 1.4142135623730951 : 1.0, -1);
  }
}

/// Optimal 8-connected path between two cells; `expanded` (optional) receives the number of expansions.
GridPath astarGrid(const CSpace& cs, int sc, int sr, int gc, int gr, size_t* expanded = nullptr);

std::unique_ptr<Planner> makeAStarPlanner();

}  // namespace amr::planning
