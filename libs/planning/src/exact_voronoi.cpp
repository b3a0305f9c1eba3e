#include "amr/core/error.hpp"
#include "amr/planning/retraction.hpp"
namespace amr::planning {
std::unique_ptr<Planner> makeExactRetractionPlanner() { throw BadInput("retraction-exact: not built yet"); }
GvdGraph buildExactGvd(const CSpace&, double) { return {}; }
}  // namespace amr::planning
