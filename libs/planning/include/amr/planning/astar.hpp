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

/// Optimal 8-connected path between two cells; `expanded` (optional) receives the number of expansions.
GridPath astarGrid(const CSpace& cs, int sc, int sr, int gc, int gr, size_t* expanded = nullptr);

std::unique_ptr<Planner> makeAStarPlanner();

}  // namespace amr::planning
