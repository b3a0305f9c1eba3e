#pragma once
// A path through the common boundaries ("portals") of convex cells: the connectivity graph of a cell decomposition
// searched with Dijkstra (nodes: points of the portals, start, goal) for a channel, then the shortest path through
// that channel's portals (the funnel algorithm).
#include <functional>
#include <vector>

#include "amr/planning/planner.hpp"

namespace amr::planning::detail {

struct Portal {
  int cellA = -1, cellB = -1;
  Point a, b;  ///< endpoints of the common boundary
  Point mid() const { return {(a.x + b.x) / 2, (a.y + b.y) / 2}; }
};

struct PortalPath {
  bool found = false;
  Polyline points;             ///< the shortest path through the channel's portals (funnel), start to goal
  Polyline searchPoints;       ///< start, the portal points (and cell centres) Dijkstra chose, goal
  std::vector<int> cells;      ///< the channel: cells from the start cell to the goal cell
};

/// `cellPortals[c]` lists the portals of cell c. Segments inside a cell are accepted if `segmentOk`; the funnel's
/// path is kept if each of its segments passes it, else the points Dijkstra chose are. `portalPoints` 1: Dijkstra
/// runs over the portals' midpoints; 3: also over their two ends drawn in, so that the channel chosen is that of a
/// near-shortest path rather than of the midpoints' zig-zag (thin trapezoids; ~9 x the edges per cell).
/// Two portals on the same side of a convex cell (e.g. both on its left wall) are joined through
/// `cellCentre[c]` when the straight segment between them runs along the cell's border and fails.
PortalPath searchPortals(const std::vector<Portal>& portals, const std::vector<std::vector<int>>& cellPortals,
                         const std::vector<Point>& cellCentre, int startCell, int goalCell, const Point& start,
                         const Point& goal, const std::function<bool(const Point&, const Point&)>& segmentOk,
                         int portalPoints = 1);

}  // namespace amr::planning::detail
