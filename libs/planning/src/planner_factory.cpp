// Planner registry: method names -> planners.
#include "amr/core/error.hpp"
#include "amr/planning/astar.hpp"
#include "amr/planning/quadtree.hpp"
#include "amr/planning/retraction.hpp"
#include "amr/planning/trapezoidal_decomposition.hpp"

namespace amr::planning {

std::vector<std::string> plannerNames() { return {"astar", "retraction", "retraction-exact", "trapezoid", "quadtree"}; }

std::unique_ptr<Planner> makePlanner(const std::string& method, const PlannerOptions& opt) {
  if (method == "astar") return makeAStarPlanner();
  if (method == "retraction") return makeRetractionPlanner();
  if (method == "retraction-exact") return makeExactRetractionPlanner();
  if (method == "trapezoid") return makeTrapezoidPlanner();
  if (method == "quadtree") return makeQuadtreePlanner(opt.minCellMetres);
  throw BadInput("--method: unknown planner '" + method +
                 "' (expected astar, retraction, retraction-exact, trapezoid or quadtree)");
}

}  // namespace amr::planning
