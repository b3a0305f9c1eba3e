#pragma once
// Approximate cell decomposition by a quadtree (free / occupied / mixed cells).
#include "amr/planning/planner.hpp"

namespace amr::planning {

struct QuadLeaf {
  int x = 0, y = 0, size = 0;  ///< grid cells: [x, x+size) x [y, y+size)
  enum Kind : uint8_t { Free, Occupied, Mixed } kind = Free;
};

struct Quadtree {
  int side = 0;                 ///< power of two >= max(width, height)
  int minCell = 1;              ///< smallest cell, in grid cells (power of two)
  std::vector<QuadLeaf> leaves;
  size_t freeLeaves = 0, mixedLeaves = 0, occupiedLeaves = 0;
  double freeArea = 0;          ///< cells covered by free leaves
};

/// Decomposes the C-space; cells outside the grid count as occupied; mixed cells are not split below `minCell`.
Quadtree buildQuadtree(const CSpace& cs, int minCell);

std::unique_ptr<Planner> makeQuadtreePlanner(double minCellMetres);

}  // namespace amr::planning
