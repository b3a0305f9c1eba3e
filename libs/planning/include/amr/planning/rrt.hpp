#pragma once
// Rapidly-exploring random trees in the plane: RRT with step delta and goal bias, and the bidirectional
// RRT-Connect (see rrt.cpp).
#include <memory>

#include "amr/planning/planner.hpp"

namespace amr::planning {

/// `stepMetres`: delta; `goalBias`: probability of sampling the goal.
std::unique_ptr<Planner> makeRrtPlanner(double stepMetres, double goalBias);
std::unique_ptr<Planner> makeBiRrtPlanner(double stepMetres);

}  // namespace amr::planning
