#pragma once
// OMPL 1.5 (the peer of amr's sampling planners) on an amr C-space, shared by bench_planning_sampling and
// peer-ompl-planner. Same validity rule as amr: a state is valid when its C-space cell is free; OMPL checks
// motions by sampling every 0.5 cell (DiscreteMotionValidator). Range (step) 0.5 m for the trees, OMPL's
// default k = 10 neighbours for PRM, goal bias 0.05 for RRT, every planner stops at its first solution (PRM with
// an infinite cost threshold). Returned paths are re-checked with amr's exact segment rule (`correct`).
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "amr/core/random.hpp"
#include "amr/planning/astar.hpp"
#include "amr/planning/benchmark.hpp"

namespace amr::planning::bench {

constexpr double kOmplStepM = 0.5;

struct OmplRunner {
  const CSpace& cs;
  std::shared_ptr<ompl::base::RealVectorStateSpace> space;
  ompl::geometric::SimpleSetup ss;
  bool prm = false;
  explicit OmplRunner(const CSpace& c)
      : cs(c), space(std::make_shared<ompl::base::RealVectorStateSpace>(2)), ss(space) {
    namespace ob = ompl::base;
    ob::RealVectorBounds b(2);
    b.setLow(0, 0);
    b.setHigh(0, cs.width);
    b.setLow(1, 0);
    b.setHigh(1, cs.height);
    space->setBounds(b);
    space->setLongestValidSegmentFraction(0.5 / space->getMaximumExtent());  // motions checked every 0.5 cell
    ss.setStateValidityChecker([this](const ob::State* s) {
      const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
      return cs.pointFree({v->values[0], v->values[1]});
    });
    auto obj = std::make_shared<ob::PathLengthOptimizationObjective>(ss.getSpaceInformation());
    obj->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    ss.setOptimizationObjective(obj);
  }
  /// `name`: geometric_PRM, geometric_RRT or geometric_RRTConnect (or PRM, RRT, RRTConnect).
  void use(const std::string& name) {
    namespace og = ompl::geometric;
    const auto si = ss.getSpaceInformation();
    const double range = kOmplStepM / cs.resolution;
    const std::string n = name.rfind("geometric_", 0) == 0 ? name.substr(10) : name;
    prm = false;
    if (n == "RRT") {
      auto p = std::make_shared<og::RRT>(si);
      p->setRange(range);
      p->setGoalBias(0.05);
      ss.setPlanner(p);
    } else if (n == "RRTConnect") {
      auto p = std::make_shared<og::RRTConnect>(si);
      p->setRange(range);
      ss.setPlanner(p);
    } else if (n == "PRM") {
      ss.setPlanner(std::make_shared<og::PRM>(si));
      prm = true;
    } else {
      throw std::invalid_argument("OMPL planner '" + name + "' is not one of PRM, RRT, RRTConnect");
    }
    ss.setup();
  }
  /// One query; `keepRoadmap`: PRM keeps its roadmap from earlier queries (multi-query, as amr-plan bench's
  /// prm does); otherwise the planner starts empty.
  BenchRun run(const std::string& name, const BenchQuery& q, double timeLimitS, bool keepRoadmap = false) {
    namespace ob = ompl::base;
    BenchRun r;
    r.planner = name;
    r.query = q.id;
    if (keepRoadmap && prm) {
      ss.getPlanner()->clearQuery();
      ss.getProblemDefinition()->clearSolutionPaths();
    } else {
      ss.clear();
    }
    ob::ScopedState<> s(space), g(space);
    s[0] = q.start.x;
    s[1] = q.start.y;
    g[0] = q.goal.x;
    g[1] = q.goal.y;
    ss.setStartAndGoalStates(s, g, 1e-9);
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus st = ss.solve(timeLimitS);
    r.timeMs = msSince(t0);
    r.solved = st == ob::PlannerStatus::EXACT_SOLUTION;
    if (r.solved) {
      Polyline p;
      for (const auto* x : ss.getSolutionPath().getStates()) {
        const auto* v = x->as<ob::RealVectorStateSpace::StateType>();
        p.push_back({v->values[0], v->values[1]});
      }
      r.length = pathLength(p) * cs.resolution;
      r.clearance = minClearance(cs, p) * cs.resolution;
      r.segments = p.size() - 1;
      r.correct = firstCollision(cs, p) < 0;
    }
    return r;
  }
};

/// `n` random queries (grid coordinates) between free points of one connected component (A* decides).
inline std::vector<BenchQuery> randomQueries(const CSpace& cs, int n, uint64_t seed) {
  Random rng(seed);
  std::vector<BenchQuery> qs;
  while (int(qs.size()) < n) {
    auto pick = [&] {
      for (;;) {
        const Point p{rng.uniform(0, cs.width), rng.uniform(0, cs.height)};
        if (cs.pointFree(p)) return p;
      }
    };
    const Point s = pick(), g = pick();
    const GridPath gp = astarGrid(cs, int(s.x), int(s.y), int(g.x), int(g.y));
    if (gp.found) qs.push_back({int(qs.size()), s, g, NAN});
  }
  return qs;
}

}  // namespace amr::planning::bench
