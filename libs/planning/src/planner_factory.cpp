// Planner registry: method name -> help, parameters and factory (the one list amr-plan and the
// benchmarks read).
#include <sstream>

#include "amr/core/error.hpp"
#include "amr/planning/astar.hpp"
#include "amr/planning/prm.hpp"
#include "amr/planning/quadtree.hpp"
#include "amr/planning/retraction.hpp"
#include "amr/planning/rrt.hpp"
#include "amr/planning/rrt_unicycle.hpp"
#include "amr/planning/trapezoidal_decomposition.hpp"

namespace amr::planning {

namespace {
const PlannerParam kStep{"step", 0.5, "rrt, birrt: step delta (m)"};
const PlannerParam kGoalBias{"goal-bias", 0.05, "rrt, rrt-unicycle: probability of sampling the goal"};
}

const std::vector<PlannerInfo>& plannerRegistry() {
  static const std::vector<PlannerInfo> reg = {
      {"astar", "A* on the 8-connected grid (optimal, no corner cutting)", {},
       [](const PlannerParams&) { return makeAStarPlanner(); }},
      {"retraction", "retraction onto the raster GVD (maximum clearance)", {},
       [](const PlannerParams&) { return makeRetractionPlanner(); }},
      {"retraction-exact", "retraction onto the exact segment Voronoi diagram of the obstacle outlines", {},
       [](const PlannerParams&) { return makeExactRetractionPlanner(); }},
      {"trapezoid", "trapezoidal cell decomposition, path through portal midpoints", {},
       [](const PlannerParams&) { return makeTrapezoidPlanner(); }},
      {"quadtree", "quadtree approximate cell decomposition",
       {{"min-cell", 0, "quadtree: smallest cell size (m); 0 = one grid cell"}},
       [](const PlannerParams& p) { return makeQuadtreePlanner(p.at("min-cell")); }},
      {"prm", "probabilistic roadmap (k nearest, multi-query with --roadmap)",
       {{"k", 10, "prm: neighbours tried per node"},
        {"nodes", 1000, "prm: nodes of the learning phase (at most)"},
        {"components", 1, "prm: stop learning when the roadmap has at most this many components"},
        {"max-nodes", 20000, "prm: grow the roadmap up to this many nodes when a query fails"}},
       [](const PlannerParams& p) -> std::unique_ptr<Planner> {
         PrmOptions o;
         o.k = size_t(p.at("k"));
         o.nodes = size_t(p.at("nodes"));
         o.components = size_t(p.at("components"));
         o.maxNodes = size_t(p.at("max-nodes"));
         return makePrmPlanner(o);
       }},
      {"rrt", "rapidly-exploring random tree (step delta, goal bias)",
       {kStep, kGoalBias},
       [](const PlannerParams& p) { return makeRrtPlanner(p.at("step"), p.at("goal-bias")); }},
      {"birrt", "bidirectional RRT (RRT-Connect: alternate extend and connect)", {kStep},
       [](const PlannerParams& p) { return makeBiRrtPlanner(p.at("step")); }},
      {"rrt-unicycle", "RRT for a unicycle: primitives v, omega in {-w, 0, w} for a duration; goal pose tolerance",
       {{"speed", 0.5, "rrt-unicycle: forward speed v (m/s)"},
        {"turn-rate", 1.0, "rrt-unicycle: turn rate omega (rad/s), > 0"},
        {"duration", 1.0, "rrt-unicycle: duration Delta of a primitive (s)"},
        {"goal-tolerance", 0.3, "rrt-unicycle: goal region radius (m)"},
        {"heading-tolerance", 3.2, "rrt-unicycle: goal heading tolerance (rad; >= pi: any)"},
        kGoalBias},
       [](const PlannerParams& p) {
         UnicycleOptions o;
         o.speed = p.at("speed");
         o.turnRate = p.at("turn-rate");
         o.duration = p.at("duration");
         o.goalTolerance = p.at("goal-tolerance");
         o.headingTolerance = p.at("heading-tolerance");
         o.goalBias = p.at("goal-bias");
         return makeUnicycleRrtPlanner(o);
       }},
  };
  return reg;
}

std::vector<std::string> plannerNames() {
  std::vector<std::string> out;
  for (const auto& i : plannerRegistry()) out.push_back(i.name);
  return out;
}

const PlannerInfo& plannerInfo(const std::string& method) {
  for (const auto& i : plannerRegistry())
    if (i.name == method) return i;
  std::ostringstream known;
  for (const auto& n : plannerNames()) known << (known.tellp() > 0 ? ", " : "") << n;
  throw BadInput("--method: unknown planner '" + method + "' (expected one of " + known.str() + ")");
}

std::unique_ptr<Planner> makePlanner(const std::string& method, const PlannerParams& params) {
  const PlannerInfo& info = plannerInfo(method);
  PlannerParams full;
  for (const auto& p : info.params) {
    const auto it = params.find(p.name);
    const double v = it != params.end() ? it->second : p.value;
    if (!std::isfinite(v) || v < 0) throw BadInput("--" + p.name + " must be a number >= 0");
    full[p.name] = v;
  }
  return info.make(full);
}

}  // namespace amr::planning
