#pragma once
// Path smoothing by shortcutting (see shortcut.cpp).
#include <cstdint>

#include "amr/planning/planner.hpp"

namespace amr::planning {

/// A collision-free path no longer than `path` with the same end points: greedy vertex shortcuts, then
/// `randomTries` seeded random shortcuts between points anywhere on the path. `path` must be collision-free.
Polyline shortcutPath(const CSpace& cs, const Polyline& path, uint64_t seed, int randomTries = 200);

}  // namespace amr::planning
