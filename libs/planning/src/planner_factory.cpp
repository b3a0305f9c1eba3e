// Planner registry: method name -> help, parameters and factory (the one list amr-plan and the
// benchmarks read).
#include <sstream>

#include "amr/core/error.hpp"
#include "amr/planning/astar.hpp"
#include "amr/planning/potential_field.hpp"
#include "amr/planning/prm.hpp"
#include "amr/planning/quadtree.hpp"
#include "amr/planning/retraction.hpp"
#include "amr/planning/rrt.hpp"
#include "amr/planning/rrt_unicycle.hpp"
#include "amr/planning/trapezoidal_decomposition.hpp"

namespace amr::planning {

namespace {
const PlannerParam kStep{"step", 0.5, "rrt, birrt: step delta (m)"};
const PlannerParam kGoalTolerance{"goal-tolerance", 0.3, "rrt-unicycle, apf, vortex: goal region radius (m)"};
const std::vector<PlannerParam> kFieldParams = {
    {"attractive", 2, "apf, apf-bestfirst, vortex: 0 paraboloidal, 1 conical, 2 combined"},
    {"k-att", 1.0, "potential fields: attractive gain k_a"},
    {"rho", 1.0, "potential fields: combined attractive switches to the cone beyond rho (m)"},
    {"k-rep", 0.05, "potential fields: repulsive gain k_r"},
    {"gamma", 2.0, "potential fields: repulsive exponent gamma"},
    {"eta0", 1.0, "potential fields: repulsive influence distance eta_0 (m)"},
    {"goal-fade", 1.0, "potential fields: the repulsion fades to 0 within this distance of the goal (m; Ge & Cui 2000; 0 = off)"},
    {"motion", 0, "apf, vortex: the force is 0 velocity (gradient method), 1 acceleration, 2 force on a point mass"},
    {"dt", 0.05, "apf, vortex: integration step (s)"},
    {"mass", 1.0, "apf, vortex: point mass for --motion 2 (kg)"},
    {"damping", 2.0, "apf, vortex: damping b for --motion 1 and 2"},
    {"max-speed", 1.0, "apf, vortex: speed limit (m/s)"},
    kGoalTolerance,
    {"vortex-clockwise", 0, "vortex: 0 rotate the clearance gradient counter-clockwise, 1 clockwise"}};
std::unique_ptr<Planner> makeField(FieldMethod m, const PlannerParams& p) {
  PotentialOptions o;
  const int a = int(p.at("attractive")), mo = int(p.at("motion"));
  if (a < 0 || a > 2) throw BadInput("--attractive must be 0, 1 or 2");
  if (mo < 0 || mo > 2) throw BadInput("--motion must be 0, 1 or 2");
  o.attractive = Attractive(a);
  o.motion = Motion(mo);
  o.kAtt = p.at("k-att");
  o.rho = p.at("rho");
  o.kRep = p.at("k-rep");
  o.gamma = p.at("gamma");
  o.eta0 = p.at("eta0");
  o.goalFade = p.at("goal-fade");
  if (!(o.goalFade >= 0)) throw BadInput("--goal-fade must be >= 0");
  o.dt = p.at("dt");
  o.mass = p.at("mass");
  o.damping = p.at("damping");
  o.maxSpeed = p.at("max-speed");
  o.goalTolerance = p.at("goal-tolerance");
  o.vortexDirection = p.at("vortex-clockwise") > 0 ? -1 : 1;
  return makePotentialFieldPlanner(m, o);
}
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
        kGoalTolerance,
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
      {"apf", "artificial potential field, gradient motion (exit 3 in a local minimum, its position reported)",
       kFieldParams, [](const PlannerParams& p) { return makeField(FieldMethod::Gradient, p); }},
      {"apf-bestfirst", "best-first search on the potential grid", kFieldParams,
       [](const PlannerParams& p) { return makeField(FieldMethod::BestFirst, p); }},
      {"navfn", "numerical navigation function (wavefront from the goal), steepest descent", {},
       [](const PlannerParams&) { return makePotentialFieldPlanner(FieldMethod::NavigationFunction, {}); }},
      {"vortex", "potential field that, at a detected local minimum, follows the vortex field (clearance gradient rotated 90 deg) around the obstacle", kFieldParams,
       [](const PlannerParams& p) { return makeField(FieldMethod::Vortex, p); }},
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
