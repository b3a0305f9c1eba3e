// Artificial potential fields (O. Khatib, "Real-time obstacle avoidance for manipulators and mobile robots",
// IJRR 5(1), 1986; Latombe 1991 ch. 7; Siegwart, Nourbakhsh, Scaramuzza ch. 6):
//   attractive  paraboloid U_a = k_a rho^2 / 2, cone U_a = k_a rho, combined: paraboloid for rho <= rho_0, cone
//               with k_b = rho_0 k_a beyond (continuous force);
//   repulsive   U_r = sum_i k_r / gamma (1/eta_i - 1/eta_0)^gamma over the obstacle components i with eta_i <= eta_0
//               (eta_i: clearance of the robot from the i-th connected component of the C-obstacles, from that
//               component's own distance transform, bilinearly interpolated; the map border is one more obstacle),
//               F_r = sum_i k_r (1/eta_i - 1/eta_0)^(gamma-1) / eta_i^2 grad(eta_i);
//   near goals  the repulsion times f(rho_g) = 1 - (1 - (rho_g / d)^2)^2 within d of the goal (Ge & Cui, IEEE TRA
//               16(5), 2000: repulsion that vanishes at the goal, so an obstacle within eta_0 of the goal does not
//               hold the robot off it), F_r f - U_r f'(rho_g) (q - q_g) / rho_g;
//   motion      q' = F (gradient method), q'' = F - b q' (acceleration), m q'' = F - b q' (force, point mass);
//               a local minimum is detected when the robot moves less than 2 cells in 2 s of motion.
// Workarounds: best-first search on the potential grid (J. Barraquand, J.-C. Latombe, "Robot motion planning:
// a distributed representation approach", IJRR 10(6), 1991), the numerical navigation function (a wavefront
// from the goal: its only local minimum is the goal; Latombe ch. 7.4) descended from the start, and vortex
// fields (A. De Luca, G. Oriolo, "Local incremental planning for nonholonomic mobile robots", ICRA 1994: the
// repulsive gradient rotated by 90 degrees; here switched on when a local minimum is detected, with a spring on
// the clearance, so the robot slides around the obstacle until it is closer to the goal than at the minimum
// and the attraction points away from the obstacle, then descends again).
#include "amr/planning/potential_field.hpp"

#include <algorithm>
#include <array>
#include <iomanip>
#include <sstream>

#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr/planning/astar.hpp"
#include "amr/core/graph_search.hpp"
#include "amr/maps/distance_transform.hpp"

namespace amr::planning {

namespace {
/// Clearance of the robot's centre from the C-obstacles (m) and its gradient: the workspace EDT minus the
/// radius, or the distance to the map border when that is smaller (outside the map is not free either).
double eta(const CSpace& cs, const Point& g, Point* grad) {
  const double e = cs.clearanceSmooth(g) * cs.resolution - cs.robotRadius;
  const double b[4] = {g.x, cs.width - g.x, g.y, cs.height - g.y};
  const Point inward[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  const int k = int(std::min_element(b, b + 4) - b);
  if (b[k] * cs.resolution < e) {
    if (grad) *grad = inward[k];
    return b[k] * cs.resolution;
  }
  if (grad) *grad = cs.clearanceGradient(g);
  return e;
}
}  // namespace

ObstacleComponents::ObstacleComponents(const CSpace& cs, double eta0) {
  const int W = cs.width, H = cs.height;
  w_ = W;
  // 8-connected components of the non-free cells (flood fill with a stack).
  label_.assign(cs.freeMask.size(), -1);
  std::vector<int32_t> stack;
  std::vector<std::array<int, 4>> box;  // bounding box of the component's workspace obstacle cells
  for (int r0 = 0; r0 < H; ++r0)
    for (int c0 = 0; c0 < W; ++c0) {
      if (cs.freeMask[cs.idx(c0, r0)] || label_[cs.idx(c0, r0)] >= 0) continue;
      const int id = int(box.size());
      box.push_back({W, H, -1, -1});
      label_[cs.idx(c0, r0)] = id;
      stack.push_back(int32_t(cs.idx(c0, r0)));
      while (!stack.empty()) {
        const int32_t u = stack.back();
        stack.pop_back();
        const int c = u % W, r = u / W;
        if (cs.clearance[size_t(u)] == 0) {  // a workspace obstacle cell (EDT seed)
          auto& b = box.back();
          b = {std::min(b[0], c), std::min(b[1], r), std::max(b[2], c), std::max(b[3], r)};
        }
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int cc = c + dc, rr = r + dr;
            if (!cs.inside(cc, rr) || cs.freeMask[cs.idx(cc, rr)] || label_[cs.idx(cc, rr)] >= 0) continue;
            label_[cs.idx(cc, rr)] = id;
            stack.push_back(int32_t(cs.idx(cc, rr)));
          }
      }
    }
  // Each component's EDT on its box grown by the influence distance (+ 2 cells for the interpolation).
  const int margin = int(std::ceil((eta0 + cs.robotRadius) / cs.resolution)) + 2;
  bw_ = (W + kBlock - 1) / kBlock;
  blocks_.assign(size_t(bw_) * size_t((H + kBlock - 1) / kBlock), {});
  for (size_t i = 0; i < box.size(); ++i) {
    Component k;
    if (box[i][2] < 0) {  // no workspace obstacle cell (cannot happen: C-obstacles grow from them)
      comps_.push_back({0, 0, 0, 0, {}});
      continue;
    }
    k.x0 = std::max(box[i][0] - margin, 0);
    k.y0 = std::max(box[i][1] - margin, 0);
    k.w = std::min(box[i][2] + margin, W - 1) - k.x0 + 1;
    k.h = std::min(box[i][3] + margin, H - 1) - k.y0 + 1;
    std::vector<uint8_t> seed(size_t(k.w) * size_t(k.h), 0);
    for (int r = 0; r < k.h; ++r)
      for (int c = 0; c < k.w; ++c) {
        const size_t p = cs.idx(k.x0 + c, k.y0 + r);
        seed[size_t(r) * size_t(k.w) + size_t(c)] = label_[p] == int(i) && cs.clearance[p] == 0;
      }
    k.dist = maps::euclideanDistanceTransform(seed, k.w, k.h, false).dist;
    for (int by = k.y0 / kBlock; by <= (k.y0 + k.h - 1) / kBlock; ++by)
      for (int bx = k.x0 / kBlock; bx <= (k.x0 + k.w - 1) / kBlock; ++bx)
        blocks_[size_t(by) * size_t(bw_) + size_t(bx)].push_back(int32_t(i));
    comps_.push_back(std::move(k));
  }
}

double ObstacleComponents::clearanceFrom(const CSpace& cs, size_t i, const Point& g, Point* grad) const {
  const Component& k = comps_[i];
  const Point l{g.x - k.x0, g.y - k.y0};
  if (k.dist.empty() || l.x < 0 || l.y < 0 || l.x > k.w || l.y > k.h) return INFINITY;
  if (grad) *grad = bilinearGradient(k.dist, k.w, k.h, l);
  return bilinear(k.dist, k.w, k.h, l) * cs.resolution - cs.robotRadius;
}

double ObstacleComponents::repulsion(const CSpace& cs, const PotentialOptions& o, const Point& g, Point* force) const {
  double u = 0;
  auto add = [&](double e, const Point& grad) {
    e = std::max(e, 1e-3);
    if (!(e < o.eta0)) return;
    const double a = 1.0 / e - 1.0 / o.eta0;
    u += o.kRep / o.gamma * std::pow(a, o.gamma);
    if (force) {
      const double m = o.kRep * std::pow(a, o.gamma - 1) / (e * e);  // grad is in cells per cell = m per m
      force->x += m * grad.x;
      force->y += m * grad.y;
    }
  };
  const int bx = std::clamp(int(std::floor(g.x)), 0, w_ - 1) / kBlock;
  const int by = std::clamp(int(std::floor(g.y)), 0, cs.height - 1) / kBlock;
  for (const int32_t i : blocks_[size_t(by) * size_t(bw_) + size_t(bx)]) {
    Point grad{0, 0};
    const double e = clearanceFrom(cs, size_t(i), g, force ? &grad : nullptr);
    if (e < o.eta0) add(e, grad);
  }
  // The map border (outside the map is not free either).
  const double b[4] = {g.x, cs.width - g.x, g.y, cs.height - g.y};
  const Point inward[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  const int k = int(std::min_element(b, b + 4) - b);
  add(b[k] * cs.resolution, inward[k]);
  return u;
}

namespace {
/// Ge & Cui's goal factor f(rho) and its derivative (PotentialOptions::goalFade).
double goalFactor(const PotentialOptions& o, double rho, double* df) {
  if (df) *df = 0;
  if (!(o.goalFade > 0) || rho >= o.goalFade) return 1;
  const double s = rho / o.goalFade, v = 1 - s * s;
  if (df) *df = 4 * v * s / o.goalFade;
  return 1 - v * v;
}
}  // namespace

Point potentialForce(const CSpace& cs, const ObstacleComponents& obs, const PotentialOptions& o, const Point& g,
                     const Point& goal) {
  const double res = cs.resolution;
  const double dx = (g.x - goal.x) * res, dy = (g.y - goal.y) * res, rho = std::hypot(dx, dy);
  Point f{0, 0};
  if (rho > 1e-12) {
    double s;  // force = -s (q - q_g)
    switch (o.attractive) {
      case Attractive::Paraboloidal: s = o.kAtt; break;
      case Attractive::Conical: s = o.kAtt / rho; break;
      default: s = rho <= o.rho ? o.kAtt : o.rho * o.kAtt / rho; break;
    }
    f = {-s * dx, -s * dy};
  }
  if (o.kRep != 0) {
    Point fr{0, 0};
    const double ur = obs.repulsion(cs, o, g, &fr);
    double df;
    const double k = goalFactor(o, rho, &df);
    f.x += k * fr.x;
    f.y += k * fr.y;
    if (df != 0 && rho > 1e-12) {  // - U_r grad f
      f.x -= ur * df * dx / rho;
      f.y -= ur * df * dy / rho;
    }
  }
  return f;
}

double potentialValue(const CSpace& cs, const ObstacleComponents& obs, const PotentialOptions& o, const Point& g,
                      const Point& goal) {
  if (!cs.pointFree(g)) return INFINITY;
  const double rho = dist(g, goal) * cs.resolution;
  double u;
  switch (o.attractive) {
    case Attractive::Paraboloidal: u = 0.5 * o.kAtt * rho * rho; break;
    case Attractive::Conical: u = o.kAtt * rho; break;
    default: u = rho <= o.rho ? 0.5 * o.kAtt * rho * rho : o.rho * o.kAtt * rho - 0.5 * o.kAtt * o.rho * o.rho; break;
  }
  if (o.kRep != 0) u += goalFactor(o, rho, nullptr) * obs.repulsion(cs, o, g, nullptr);
  return u;
}

std::vector<double> navigationFunction(const CSpace& cs, int goalCell) {
  return graphSearch(cs.freeMask.size(), {{goalCell, 0.0}},
                     [&](int u, auto&& relax) { forEachGridMove(cs, u, relax); })
      .cost;
}

namespace {

class PotentialFieldPlanner : public Planner {
 public:
  PotentialFieldPlanner(FieldMethod m, const PotentialOptions& o) : m_(m), o_(o) {}
  std::string name() const override {
    switch (m_) {
      case FieldMethod::BestFirst: return "apf-bestfirst";
      case FieldMethod::NavigationFunction: return "navfn";
      case FieldMethod::Vortex: return "vortex";
      default: return "apf";
    }
  }
  void setup(const CSpace& cs) override {
    cs_ = &cs;
    const auto t0 = std::chrono::steady_clock::now();
    if (m_ != FieldMethod::NavigationFunction) obs_ = ObstacleComponents(cs, o_.eta0);
    componentsMs_ = msSince(t0);
  }
  nlohmann::json setupStats() const override {
    if (m_ == FieldMethod::NavigationFunction) return nlohmann::json::object();
    return {{"obstacle_components", obs_.size()}, {"components_ms", componentsMs_}};
  }
  using Planner::solve;
  Plan solve(const Query& q, const SolveOptions& opt) override {
    const auto t0 = std::chrono::steady_clock::now();
    Plan plan;
    if (m_ == FieldMethod::NavigationFunction) navfn(q, plan);
    else if (m_ == FieldMethod::BestFirst) bestFirst(q, plan);
    else descend(q, opt, plan);
    plan.timeMs = msSince(t0);
    return plan;
  }

 private:
  std::string where(const Point& g) const {
    const Point w = cs_->toWorld(g);
    std::ostringstream o;
    o << std::fixed << std::setprecision(3) << "(" << w.x << ", " << w.y << ") m";
    return o.str();
  }
  void heatOfPotential(const Query& q, Plan& plan) const {
    const CSpace& cs = *cs_;
    plan.heat.assign(cs.freeMask.size(), NAN);
    for (int r = 0; r < cs.height; ++r)
      for (int c = 0; c < cs.width; ++c)
        if (cs.isFree(c, r)) plan.heat[cs.idx(c, r)] = float(potentialValue(cs, obs_, o_, {c + 0.5, r + 0.5}, q.goal));
  }

  /// Motion in the force field until the goal tolerance, a local minimum, or the step budget.
  void descend(const Query& q, const SolveOptions& opt, Plan& plan) {
    const CSpace& cs = *cs_;
    const bool vortex = m_ == FieldMethod::Vortex;
    const double res = cs.resolution, tol = o_.goalTolerance / res;
    const size_t maxSteps = opt.maxIterations ? opt.maxIterations : 200000;
    const size_t window = size_t(std::ceil(2.0 / o_.dt));  // 2 s of motion
    Point p = q.start, v{0, 0};  // v in m/s
    plan.waypoints = {p};
    size_t k = 0;
    bool stuck = false, following = false;
    std::string fail;
    constexpr int kMaxEscapes = 20;
    int escapes = 0;
    double followEta = 0, leaveDist = 0;
    size_t lastSwitch = 0;
    PotentialOptions attractOnly = o_;
    attractOnly.kRep = 0;
    nlohmann::json minima = nlohmann::json::array();
    for (; k < maxSteps; ++k) {
      if (dist(p, q.goal) <= tol && cs.segmentFreeFast(p, q.goal)) {
        plan.waypoints.push_back(q.goal);
        plan.found = true;
        break;
      }
      Point f;
      if (following) {
        // Vortex field: the clearance gradient rotated by 90 degrees (slides along the obstacle) plus a spring
        // keeping the clearance at the value where the minimum was found.
        Point g;
        const double e = eta(cs, p, &g);
        const double gn = std::max(std::hypot(g.x, g.y), 1e-9);
        g = {g.x / gn, g.y / gn};
        const double keep = 4.0 * (followEta - e);
        f = {o_.maxSpeed * -o_.vortexDirection * g.y + keep * g.x, o_.maxSpeed * o_.vortexDirection * g.x + keep * g.y};
        // Leave when closer to the goal than at the minimum and the attraction points away from the obstacle.
        const Point fa = potentialForce(cs, obs_, attractOnly, p, q.goal);
        if (dist(p, q.goal) < leaveDist && fa.x * g.x + fa.y * g.y > 0) following = false, lastSwitch = plan.waypoints.size();
      } else {
        f = potentialForce(cs, obs_, o_, p, q.goal);
      }
      if (o_.motion == Motion::Velocity || following) {
        v = f;
      } else {
        const double m = o_.motion == Motion::Force ? o_.mass : 1.0;
        v.x += o_.dt * (f.x - o_.damping * v.x) / m;
        v.y += o_.dt * (f.y - o_.damping * v.y) / m;
      }
      const double sp = std::hypot(v.x, v.y);
      if (sp > o_.maxSpeed) v = {v.x * o_.maxSpeed / sp, v.y * o_.maxSpeed / sp};
      const Point n{p.x + o_.dt * v.x / res, p.y + o_.dt * v.y / res};
      if (!cs.segmentFreeFast(p, n)) {
        fail = "the motion would enter a C-obstacle at " + where(n);
        break;
      }
      p = n;
      plan.waypoints.push_back(p);
      const size_t sz = plan.waypoints.size();
      if (!following && sz > lastSwitch + window && dist(p, plan.waypoints[sz - 1 - window]) < 2.0) {
        if (!vortex || escapes >= kMaxEscapes) {
          stuck = true;
          break;
        }
        // Local minimum: follow the vortex field around the obstacle until the leave condition.
        ++escapes;
        following = true;
        followEta = std::max(eta(cs, p, nullptr), 0.5 * cs.resolution);
        leaveDist = dist(p, q.goal) - 1.0;
        const Point w = cs.toWorld(p);
        minima.push_back({w.x, w.y});
        lastSwitch = sz;
      }
    }
    plan.stats = {{"steps", k}, {"local_minimum", stuck}};
    if (vortex) plan.stats["vortex_escapes"] = escapes, plan.stats["minima_escaped"] = minima;
    if (!plan.found) {
      if (stuck) {
        const Point w = cs.toWorld(p);
        plan.stats["local_minimum_at"] = {w.x, w.y};
        plan.reason = "stuck in a local minimum of the potential at " + where(p) + " (" +
                      formatNumber(std::round(dist(p, q.goal) * res * 1000) / 1000) + " m from the goal)";
      } else {
        plan.reason = fail.empty() ? "the goal was not reached within " + std::to_string(maxSteps) + " steps" : fail;
      }
      plan.waypoints.clear();
    }
    heatOfPotential(q, plan);
  }

  /// Best-first search on the potential of the cell centres (the local minima are filled by the search).
  void bestFirst(const Query& q, Plan& plan) {
    const CSpace& cs = *cs_;
    const int s = int(cs.idx(int(q.start.x), int(q.start.y))), t = int(cs.idx(int(q.goal.x), int(q.goal.y)));
    std::vector<double> u(cs.freeMask.size(), INFINITY);
    auto U = [&](int v) {
      if (std::isinf(u[size_t(v)])) u[size_t(v)] = potentialValue(cs, obs_, o_, {v % cs.width + 0.5, v / cs.width + 0.5}, q.goal);
      return u[size_t(v)];
    };
    // Zero edge costs and the potential as the priority: expands the open cell of lowest potential.
    const SearchResult r = graphSearch(
        cs.freeMask.size(), {{s, 0.0}}, [&](int v, auto&& relax) { forEachGridMove(cs, v, [&](int w, double, int) { relax(w, 0.0, -1); }); },
        U, [t](int v) { return v == t; });
    plan.stats = {{"expanded", r.expanded}};
    heatOfPotential(q, plan);
    if (!r.found()) {
      plan.reason = "the goal cell is not reachable from the start cell";
      return;
    }
    cellPath(q, r.pathTo(t), plan);
  }

  void navfn(const Query& q, Plan& plan) {
    const CSpace& cs = *cs_;
    const int s = int(cs.idx(int(q.start.x), int(q.start.y))), t = int(cs.idx(int(q.goal.x), int(q.goal.y)));
    const std::vector<double> nf = navigationFunction(cs, t);
    plan.heat.assign(nf.begin(), nf.end());
    for (auto& h : plan.heat)
      if (std::isinf(h)) h = NAN;
    if (!std::isfinite(nf[size_t(s)])) {
      plan.reason = "the goal cell is not reachable from the start cell (navigation function infinite there)";
      return;
    }
    // Steepest descent: each cell but the goal has a neighbour of lower value.
    std::vector<int> cells{s};
    while (cells.back() != t) {
      int best = -1;
      double bv = nf[size_t(cells.back())];
      forEachGridMove(cs, cells.back(), [&](int w, double, int) {
        if (nf[size_t(w)] < bv) bv = nf[size_t(w)], best = w;
      });
      if (best < 0) throw std::logic_error("navigation function has a local minimum");
      cells.push_back(best);
    }
    plan.stats = {{"cells", cells.size()}, {"nf_start", nf[size_t(s)]}};
    cellPath(q, cells, plan);
  }

  void cellPath(const Query& q, const std::vector<int>& cells, Plan& plan) const {
    Polyline p{q.start};
    for (int v : cells) p.push_back({v % cs_->width + 0.5, v / cs_->width + 0.5});
    p.push_back(q.goal);
    plan.found = true;
    plan.waypoints = removeCollinear(p);
  }

  FieldMethod m_;
  PotentialOptions o_;
  const CSpace* cs_ = nullptr;
  ObstacleComponents obs_;
  double componentsMs_ = 0;
};

}  // namespace

std::unique_ptr<Planner> makePotentialFieldPlanner(FieldMethod m, const PotentialOptions& o) {
  if (!(o.dt > 0) || !(o.maxSpeed > 0) || !(o.eta0 > 0) || !(o.gamma >= 1) || !(o.mass > 0) || !(o.goalTolerance > 0))
    throw BadInput("potential field: --dt, --max-speed, --eta0, --mass and --goal-tolerance must be > 0, --gamma >= 1");
  return std::make_unique<PotentialFieldPlanner>(m, o);
}

}  // namespace amr::planning
