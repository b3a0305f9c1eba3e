// RRT for a unicycle in R^2 x SO(2) with motion primitives (S. LaValle, J. Kuffner, "Randomized
// kinodynamic planning", IJRR 20(5), 2001): from the node nearest to q_rand (position, k-d tree) the three
// primitives v = v_bar, omega in {-omega_bar, 0, omega_bar} are integrated exactly for Delta,
//   theta' = theta + omega Delta,
//   x' = x + v/omega (sin theta' - sin theta),  y' = y - v/omega (cos theta' - cos theta)   (omega != 0),
// and the collision-free one ending closest to q_rand is added. The goal region is a pose tolerance
// (distance and heading). Each primitive is emitted as kSamples chords of its arc (sagitta < 0.03 cell at
// the defaults), so the polyline checked for collisions follows the arc the robot drives.
#include "amr/planning/rrt_unicycle.hpp"

#include <algorithm>

#include "amr/core/error.hpp"
#include "sampling.hpp"

namespace amr::planning {

namespace {

using detail::BudgetClock;
using detail::FreeSampler;
using detail::PointIndex;

constexpr int kSamples = 8;

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

class UnicycleRrt : public detail::SamplingPlanner {
 public:
  explicit UnicycleRrt(const UnicycleOptions& o) : o_(o) {}
  std::string name() const override { return "rrt-unicycle"; }
  using Planner::solve;
  Plan solve(const Query& q, const SolveOptions& given) override {
    const auto t0 = std::chrono::steady_clock::now();
    const SolveOptions opt = budget(given);
    const CSpace& cs = *cs_;
    const double v = o_.speed / cs.resolution, tol = o_.goalTolerance / cs.resolution;
    Random rng(opt.seed);
    BudgetClock clock(opt);
    pts_.clear();
    nodes_.clear();
    add({q.start, q.startHeading, -1, {}});
    Plan plan;
    size_t it = 0;
    int reached = inGoal(0, q, tol) ? 0 : -1;
    for (; reached < 0 && !clock.exhausted(it); ++it) {
      const Point rand = rng.uniform() < o_.goalBias ? q.goal : sampler_->sample(rng);
      const int near = pts_.nearest(rand);
      double best = INFINITY;
      Node bestNode;
      for (double w : {-o_.turnRate, 0.0, o_.turnRate}) {
        const Control u{v, w, o_.duration};
        Polyline arc = integrate(nodes_[size_t(near)].p, nodes_[size_t(near)].theta, u);
        const double d = dist(arc.back(), rand);
        if (d >= best || firstCollision(cs, arc) >= 0) continue;
        best = d;
        bestNode = {arc.back(), wrap(nodes_[size_t(near)].theta + w * o_.duration), near, u};
      }
      if (!std::isfinite(best)) continue;
      const int id = add(bestNode);
      if (inGoal(id, q, tol)) reached = id;
    }
    if (reached >= 0) {
      std::vector<int> chain;
      for (int n = reached; n != -1; n = nodes_[size_t(n)].parent) chain.push_back(n);
      std::reverse(chain.begin(), chain.end());
      plan.found = true;
      plan.waypoints = {q.start};
      plan.headings = {q.startHeading};
      for (size_t i = 1; i < chain.size(); ++i) {
        const Node& a = nodes_[size_t(chain[i - 1])];
        const Node& b = nodes_[size_t(chain[i])];
        plan.controls.push_back(b.u);
        const Polyline arc = integrate(a.p, a.theta, b.u);
        for (int k = 1; k <= kSamples; ++k) {
          plan.waypoints.push_back(arc[size_t(k)]);
          plan.headings.push_back(wrap(a.theta + b.u.omega * b.u.duration * k / kSamples));
        }
      }
    } else {
      plan.reason = "no primitive sequence reached the goal tolerance within the budget (" + std::to_string(it) +
                    " iterations)";
    }
    plan.stats = {{"iterations", it}, {"nodes", nodes_.size()}, {"seed", opt.seed}, {"primitives", plan.controls.size()},
                  {"waypoints_per_control", kSamples}};
    plan.timeMs = msSince(t0);
    return plan;
  }
  void describe(Plan& plan) const override {
    for (size_t i = 1; i < nodes_.size(); ++i)
      plan.tree.push_back(integrate(nodes_[size_t(nodes_[i].parent)].p, nodes_[size_t(nodes_[i].parent)].theta, nodes_[i].u));
  }

 private:
  struct Node {
    Point p;
    double theta = 0;
    int parent = -1;
    Control u;
  };
  int add(const Node& n) {
    nodes_.push_back(n);
    return pts_.add(n.p);
  }
  bool inGoal(int id, const Query& q, double tol) const {
    const Node& n = nodes_[size_t(id)];
    return dist(n.p, q.goal) <= tol && std::abs(wrap(n.theta - q.goalHeading)) <= o_.headingTolerance;
  }

  PointIndex pts_;
  std::vector<Node> nodes_;
  UnicycleOptions o_;
};

}  // namespace

Polyline integrate(const Point& p, double theta, const Control& u) {
  Polyline out{p};
  for (int k = 1; k <= kSamples; ++k) {
    const double t = u.duration * k / kSamples, th = theta + u.omega * t;
    if (std::abs(u.omega) < 1e-12)
      out.push_back({p.x + u.v * t * std::cos(theta), p.y + u.v * t * std::sin(theta)});
    else
      out.push_back({p.x + u.v / u.omega * (std::sin(th) - std::sin(theta)),
                     p.y - u.v / u.omega * (std::cos(th) - std::cos(theta))});
  }
  return out;
}

std::unique_ptr<Planner> makeUnicycleRrtPlanner(const UnicycleOptions& o) {
  if (!(o.turnRate > 0)) throw BadInput("--turn-rate must be > 0: primitives with omega = 0 cannot turn");
  if (!(o.speed > 0)) throw BadInput("--speed must be > 0");
  if (!(o.duration > 0)) throw BadInput("--duration must be > 0");
  if (!(o.goalTolerance > 0)) throw BadInput("--goal-tolerance must be > 0");
  return std::make_unique<UnicycleRrt>(o);
}

}  // namespace amr::planning
