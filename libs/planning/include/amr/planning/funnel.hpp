#pragma once
// The funnel algorithm ("string pulling"): the shortest path through a sequence of portals.
#include <vector>

#include "amr/planning/planner.hpp"

namespace amr::planning {

/// The shortest path from `start` to `goal` that crosses the segments (left[i], right[i]) in order, "left" and
/// "right" as seen travelling through each: the funnel algorithm (Lee & Preparata, "Euclidean shortest paths in
/// the presence of rectilinear barriers", Networks 14, 1984; Hershberger & Snoeyink 1994), O(n) but for its
/// restarts. In a channel of convex cells joined by those portals it is the shortest path inside the channel.
Polyline funnelPath(const Point& start, const Point& goal, const std::vector<Point>& left, const std::vector<Point>& right);

}  // namespace amr::planning
