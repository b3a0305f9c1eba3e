// Rapidly-exploring random trees: RRT (S. LaValle, "Rapidly-exploring random trees: a new tool for path
// planning", TR 98-11, Iowa State, 1998: q_new = q_near + min(delta, |q_rand - q_near|) u, goal bias) and
// the bidirectional RRT-Connect (J. Kuffner, S. LaValle, "RRT-Connect: an efficient approach to
// single-query path planning", ICRA 2000: one tree extends towards q_rand, the other connects to that
// q_new; the trees swap roles every iteration). Segments are checked through the C-space distance
// transform (CSpace::segmentFreeFast); a connect step first tries the whole segment, which the clearance
// makes cheap in open space.
#include "amr/planning/rrt.hpp"

#include <algorithm>

#include "sampling.hpp"

namespace amr::planning {

namespace {

using detail::BudgetClock;
using detail::FreeSampler;
using detail::PointIndex;

struct Tree {
  PointIndex pts;
  std::vector<int> parent;
  void clear() {
    pts.clear();
    parent.clear();
  }
  int add(const Point& p, int par) {
    parent.push_back(par);
    return pts.add(p);
  }
  Polyline pathFromRoot(int v) const {
    Polyline p;
    for (; v != -1; v = parent[size_t(v)]) p.push_back(pts[size_t(v)]);
    std::reverse(p.begin(), p.end());
    return p;
  }
  void draw(std::vector<Polyline>& out) const {
    for (size_t i = 1; i < parent.size(); ++i) out.push_back({pts[size_t(parent[i])], pts[i]});
  }
};

Point steer(const Point& from, const Point& to, double step) {
  const double d = dist(from, to);
  if (d <= step) return to;
  return {from.x + (to.x - from.x) * step / d, from.y + (to.y - from.y) * step / d};
}

class RrtPlanner : public detail::SamplingPlanner {
 public:
  RrtPlanner(double stepM, double goalBias, bool bidirectional)
      : stepM_(stepM), goalBias_(goalBias), bi_(bidirectional) {}
  std::string name() const override { return bi_ ? "birrt" : "rrt"; }
  using Planner::solve;
  Plan solve(const Query& q, const SolveOptions& given) override {
    const auto t0 = std::chrono::steady_clock::now();
    const SolveOptions opt = budget(given);
    Plan plan;
    a_.clear();
    b_.clear();
    Random rng(opt.seed);
    BudgetClock clock(opt);
    a_.add(q.start, -1);
    if (bi_) b_.add(q.goal, -1);
    if (cs_->segmentFreeFast(q.start, q.goal)) {
      plan.found = true;
      plan.waypoints = {q.start, q.goal};
    }
    const size_t it = bi_ ? growConnect(q, rng, clock, plan) : growRrt(q, rng, clock, plan);
    plan.stats = {{"iterations", it}, {"nodes", a_.parent.size() + b_.parent.size()}, {"seed", opt.seed}};
    if (!plan.found)
      plan.reason = std::string(bi_ ? "the trees did not connect" : "no path") + " within the budget (" +
                    std::to_string(it) + " iterations)";
    plan.timeMs = msSince(t0);
    return plan;
  }
  void describe(Plan& plan) const override {
    for (const Tree* t : {&a_, &b_})
      if (t) t->draw(plan.tree);
  }

 private:
  double step() const { return std::max(stepM_ / cs_->resolution, 1e-3); }

  /// Returns the iterations used.
  size_t growRrt(const Query& q, Random& rng, const BudgetClock& clock, Plan& plan) {
    const CSpace& cs = *cs_;
    const double delta = step();
    size_t it = 0;
    for (; !plan.found && !clock.exhausted(it); ++it) {
      const Point rand = rng.uniform() < goalBias_ ? q.goal : sampler_->sample(rng);
      const int near = a_.pts.nearest(rand);
      const Point qn = steer(a_.pts[size_t(near)], rand, delta);
      if (!cs.segmentFreeFast(a_.pts[size_t(near)], qn)) continue;
      const int v = a_.add(qn, near);
      if (dist(qn, q.goal) <= delta && cs.segmentFreeFast(qn, q.goal)) {
        plan.found = true;
        plan.waypoints = a_.pathFromRoot(v);
        if (dist(plan.waypoints.back(), q.goal) > 0) plan.waypoints.push_back(q.goal);
      }
    }
    return it;
  }

  /// Extends `t` from its nearest node towards `target` by one step; -1 when trapped.
  int extend(Tree& t, const Point& target, double delta) {
    const int near = t.pts.nearest(target);
    const Point qn = steer(t.pts[size_t(near)], target, delta);
    if (!cs_->segmentFreeFast(t.pts[size_t(near)], qn)) return -1;
    return t.add(qn, near);
  }
  /// Connects `t` to `target`: the whole segment when free, else steps of delta until trapped.
  /// Returns the node at `target`, or -1.
  int connect(Tree& t, const Point& target, double delta) {
    const int near = t.pts.nearest(target);
    if (cs_->segmentFreeFast(t.pts[size_t(near)], target)) return t.add(target, near);
    int v = near;
    for (;;) {
      const Point from = t.pts[size_t(v)];
      const Point qn = steer(from, target, delta);
      if (!cs_->segmentFreeFast(from, qn)) return -1;
      v = t.add(qn, v);
      if (dist(qn, target) < 1e-12) return v;
    }
  }

  size_t growConnect(const Query&, Random& rng, const BudgetClock& clock, Plan& plan) {
    const double delta = step();
    size_t it = 0;
    Tree* ta = &a_;
    Tree* tb = &b_;
    for (; !plan.found && !clock.exhausted(it); ++it) {
      const Point rand = sampler_->sample(rng);
      const int vn = extend(*ta, rand, delta);
      if (vn >= 0) {
        const Point qn = ta->pts[size_t(vn)];
        const int vc = connect(*tb, qn, delta);
        if (vc >= 0) {
          Polyline pa = ta->pathFromRoot(vn), pb = tb->pathFromRoot(vc);
          if (ta != &a_) std::swap(pa, pb);  // pa from the start tree, pb from the goal tree
          pb.pop_back();                     // q_new is in both
          pa.insert(pa.end(), pb.rbegin(), pb.rend());
          plan.found = true;
          plan.waypoints = std::move(pa);
        }
      }
      std::swap(ta, tb);
    }
    return it;
  }

  double stepM_, goalBias_;
  bool bi_;
  Tree a_, b_;
};

}  // namespace

std::unique_ptr<Planner> makeRrtPlanner(double stepMetres, double goalBias) {
  return std::make_unique<RrtPlanner>(stepMetres, goalBias, false);
}
std::unique_ptr<Planner> makeBiRrtPlanner(double stepMetres) {
  return std::make_unique<RrtPlanner>(stepMetres, 0, true);
}

}  // namespace amr::planning
