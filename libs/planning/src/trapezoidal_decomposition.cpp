// Exact cell decomposition by vertical trapezoids (Latombe, "Robot Motion Planning", 1991, sec. 5.1;
// de Berg et al., "Computational Geometry", 3rd ed., ch. 6): a vertical line sweeps the v boundary vertices
// in x order (O(v log v) sort); the sweep status is the y-ordered set of the non-vertical edges it crosses,
// a balanced search tree with order statistics (O(log v) search, insert, erase and rank per vertex). At each event x the trapezoids whose vertical extent contains a vertex
// at x are closed and new ones opened; trapezoids closed and opened at the same x that share a boundary of
// positive length are adjacent (the connectivity graph). The channel from the start cell to the goal cell and
// the path through the midpoints of the common boundaries come from a Dijkstra over those midpoints.
#include "amr/planning/trapezoidal_decomposition.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ext/pb_ds/assoc_container.hpp>
#include <ext/pb_ds/tree_policy.hpp>
#include <unordered_map>

#include "portal_search.hpp"

namespace amr::planning {

bool Trapezoid::contains(const Point& p, double eps) const {
  if (p.x < x0 - eps || p.x > x1 + eps) return false;
  const double t = x1 > x0 ? (p.x - x0) / (x1 - x0) : 0.0;
  const double yb = yb0 + t * (yb1 - yb0), yt = yt0 + t * (yt1 - yt0);
  return p.y >= yb - eps && p.y <= yt + eps;
}

Polyline Trapezoid::outline() const { return {{x0, yb0}, {x1, yb1}, {x1, yt1}, {x0, yt0}, {x0, yb0}}; }

Loops traceFreeBoundary(const CSpace& cs) {
  const int W = cs.width, H = cs.height;
  auto fr = [&](int c, int r) { return cs.isFree(c, r); };
  // Unit boundary edges, free cell on the left. Vertex id = r * (W+1) + c.
  const int VW = W + 1;
  std::unordered_multimap<int64_t, int64_t> out;  // vertex -> next vertex
  out.reserve(size_t(W) * 4);
  auto add = [&](int c0, int r0, int c1, int r1) { out.emplace(int64_t(r0) * VW + c0, int64_t(r1) * VW + c1); };
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      if (!fr(c, r)) continue;
      if (!fr(c, r - 1)) add(c, r, c + 1, r);
      if (!fr(c + 1, r)) add(c + 1, r, c + 1, r + 1);
      if (!fr(c, r + 1)) add(c + 1, r + 1, c, r + 1);
      if (!fr(c - 1, r)) add(c, r + 1, c, r);
    }
  Loops loops;
  auto xy = [&](int64_t v) { return std::pair<int, int>{int(v % VW), int(v / VW)}; };
  while (!out.empty()) {
    auto it = out.begin();
    const int64_t first = it->first;
    int64_t prev = first, cur = it->second;
    out.erase(it);
    std::vector<int64_t> verts{first};
    while (cur != first || out.count(cur)) {
      if (cur == first) {
        // Pinch at the start vertex: continue only if the loop cannot close here with a left turn.
        break;
      }
      verts.push_back(cur);
      auto range = out.equal_range(cur);
      if (range.first == range.second) break;  // cannot happen on a consistent boundary
      auto best = range.first;
      if (std::next(range.first) != range.second) {
        // Pinch vertex: prefer the left turn (keeps diagonal-touching free cells apart).
        const auto [pc, pr] = xy(prev);
        const auto [cc, cr] = xy(cur);
        const int dx = cc - pc, dy = cr - pr;
        for (auto j = range.first; j != range.second; ++j) {
          const auto [nc, nr] = xy(j->second);
          const int ex = nc - cc, ey = nr - cr;
          if (dx * ey - dy * ex > 0) best = j;
        }
      }
      prev = cur;
      cur = best->second;
      out.erase(best);
    }
    // Merge collinear runs.
    Polyline loop;
    const size_t m = verts.size();
    for (size_t i = 0; i < m; ++i) {
      const auto [ac, ar] = xy(verts[(i + m - 1) % m]);
      const auto [bc, br] = xy(verts[i]);
      const auto [cc, cr] = xy(verts[(i + 1) % m]);
      if ((bc - ac) * (cr - br) - (br - ar) * (cc - bc) != 0) loop.push_back({double(bc), double(br)});
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

namespace {

struct Edge {
  Point p, q;        ///< p.x < q.x
  bool freeAbove;
  double yAt(double x) const {
    if (x <= p.x) return p.y;
    if (x >= q.x) return q.y;
    return p.y + (x - p.x) / (q.x - p.x) * (q.y - p.y);
  }
  double slope() const { return (q.y - p.y) / (q.x - p.x); }
};

// Order of the sweep status at the current sweep x. Edges never cross, so the order of the edges in
// the status does not change while the line moves. Ids < 0 are search keys at height `qy`:
// kBelow sorts just below qy (after every edge with y < qy), kAbove just above (after y <= qy).
constexpr int kBelow = -1, kAbove = -2;
struct SweepState {
  const std::vector<Edge>* edges = nullptr;
  double x = 0, qy = 0;
};
struct StatusLess {
  const SweepState* st;
  bool operator()(int a, int b) const {
    const auto& E = *st->edges;
    if (a < 0 || b < 0) {
      if (a < 0 && b < 0) return false;
      const bool keyFirst = a < 0;
      const int key = keyFirst ? a : b;
      const double ye = E[size_t(keyFirst ? b : a)].yAt(st->x);
      // edge < key ?
      const bool edgeLess = key == kBelow ? ye < st->qy : ye <= st->qy;
      return keyFirst ? !edgeLess : edgeLess;
    }
    const Edge& A = E[size_t(a)];
    const Edge& B = E[size_t(b)];
    const double ya = A.yAt(st->x), yb = B.yAt(st->x);
    if (std::abs(ya - yb) > 1e-9) return ya < yb;
    const double sa = A.slope(), sb = B.slope();
    if (std::abs(sa - sb) > 1e-12) return sa < sb;
    if (A.freeAbove != B.freeAbove) return !A.freeAbove && B.freeAbove;
    return a < b;
  }
};
using Status = __gnu_pbds::tree<int, __gnu_pbds::null_type, StatusLess, __gnu_pbds::rb_tree_tag,
                                __gnu_pbds::tree_order_statistics_node_update>;

}  // namespace

TrapezoidalDecomposition decomposeTrapezoids(const Loops& loops) {
  constexpr double eps = 1e-9;
  TrapezoidalDecomposition out;
  std::vector<Edge> edges;
  std::vector<Point> verts;
  for (const auto& loop : loops) {
    const size_t m = loop.size();
    for (size_t i = 0; i < m; ++i) {
      const Point& a = loop[i];
      const Point& b = loop[(i + 1) % m];
      verts.push_back(a);
      if (a.x == b.x) continue;  // vertical edges never enter the status
      if (a.x < b.x) edges.push_back({a, b, true});   // going +x with free on the left: free above
      else edges.push_back({b, a, false});
    }
  }
  out.vertices = verts.size();
  // Events: distinct x, with the vertices and the starting/ending edges at each.
  std::vector<size_t> byStart(edges.size());
  for (size_t i = 0; i < edges.size(); ++i) byStart[i] = i;
  std::sort(byStart.begin(), byStart.end(), [&](size_t a, size_t b) { return edges[a].p.x < edges[b].p.x; });
  std::sort(verts.begin(), verts.end(), [](const Point& a, const Point& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  SweepState sweep;
  sweep.edges = &edges;
  Status status(StatusLess{&sweep});  // edge ids ordered by y in the current slab
  auto at = [&](int i) { return *status.find_by_order(size_t(i)); };
  struct Open {
    double x0;
    int bottom, top, cell;
  };
  std::unordered_map<int, Open> open;  // key: bottom edge
  size_t vi = 0, si = 0;
  while (vi < verts.size()) {
    const double X = verts[vi].x;
    sweep.x = X;
    std::vector<double> ys;
    while (vi < verts.size() && verts[vi].x == X) ys.push_back(verts[vi++].y);
    auto below = [&](double y) {  // last index with yAt(X) < y - eps
      sweep.qy = y - eps;
      return int(status.order_of_key(kBelow)) - 1;
    };
    auto above = [&](double y) {  // first index with yAt(X) > y + eps
      sweep.qy = y + eps;
      return int(status.order_of_key(kAbove));
    };
    // Ranges of status positions touched by each vertex: (last edge below, first edge above).
    std::vector<std::pair<int, int>> ranges;
    for (double y : ys) ranges.push_back({below(y), above(y)});
    std::sort(ranges.begin(), ranges.end());
    std::vector<std::pair<int, int>> merged;
    for (const auto& r : ranges) {
      if (!merged.empty() && r.first < merged.back().second)
        merged.back().second = std::max(merged.back().second, r.second);
      else
        merged.push_back(r);
    }
    // Edges starting at X, each assigned to the merged range holding its left vertex.
    std::vector<std::vector<int>> starting(merged.size());
    while (si < byStart.size() && edges[byStart[si]].p.x == X) {
      const int e = int(byStart[si++]);
      const int lo = below(edges[size_t(e)].p.y);
      auto it = std::upper_bound(merged.begin(), merged.end(), lo,
                                 [](int v, const std::pair<int, int>& r) { return v < r.first; });
      --it;
      starting[size_t(it - merged.begin())].push_back(e);
    }
    // Right to left so splices do not shift the ranges still to be processed.
    for (int k = int(merged.size()) - 1; k >= 0; --k) {
      const int lo = merged[size_t(k)].first, hi = merged[size_t(k)].second;
      const int n = int(status.size());
      struct Side {
        int cell;
        double y0, y1;
      };
      std::vector<Side> closed, opened;
      // Close the open trapezoids of the intervals lo .. hi-1.
      for (int i = std::max(lo, 0); i < hi && i + 1 < n; ++i) {
        auto o = open.find(at(i));
        if (o == open.end()) continue;
        Trapezoid& t = out.cells[size_t(o->second.cell)];
        const Edge& eb = edges[size_t(o->second.bottom)];
        const Edge& et = edges[size_t(o->second.top)];
        t.x0 = o->second.x0;
        t.x1 = X;
        t.yb0 = eb.yAt(t.x0);
        t.yb1 = eb.yAt(X);
        t.yt0 = et.yAt(t.x0);
        t.yt1 = et.yAt(X);
        closed.push_back({o->second.cell, t.yb1, t.yt1});
        open.erase(o);
      }
      // New middle: the edges ending at X leave, the ones starting here enter (ordered just right of X;
      // edges passing through a vertex stay).
      // Erase by position, top down: edges meeting at a vertex tie at X, so a search by key could not tell
      // them apart.
      int kept = 0;
      for (int i = hi - 1; i > lo; --i) {
        const auto it = status.find_by_order(size_t(i));
        if (edges[size_t(*it)].q.x > X) ++kept;
        else status.erase(it);
      }
      for (int e : starting[size_t(k)]) status.insert(e);
      // Open trapezoids for the free intervals of the new range.
      const int newHi = lo + 1 + kept + int(starting[size_t(k)].size());
      const int n2 = int(status.size());
      for (int i = std::max(lo, 0); i < newHi && i + 1 < n2; ++i) {
        const int b = at(i), t = at(i + 1);
        if (!edges[size_t(b)].freeAbove || open.count(b)) continue;
        const int id = int(out.cells.size());
        out.cells.push_back({});
        open[b] = {X, b, t, id};
        opened.push_back({id, edges[size_t(b)].yAt(X), edges[size_t(t)].yAt(X)});
      }
      for (const auto& c : closed)
        for (const auto& o : opened) {
          const double y0 = std::max(c.y0, o.y0), y1 = std::min(c.y1, o.y1);
          if (y1 - y0 > eps) out.adjacency.push_back({c.cell, o.cell, X, y0, y1});
        }
    }
  }
  return out;
}

namespace {

class TrapezoidPlanner : public Planner {
 public:
  std::string name() const override { return "trapezoid"; }
  void setup(const CSpace& cs) override {
    cs_ = &cs;
    const auto t0 = std::chrono::steady_clock::now();
    const Loops loops = world_ ? world_->freeLoops() : traceFreeBoundary(cs);
    if (world_) {
      // The exact polygons are in metres: express them in grid coordinates.
      Loops g = loops;
      for (auto& l : g)
        for (auto& p : l) p = cs.toGrid(p);
      dec_ = decomposeTrapezoids(g);
    } else {
      dec_ = decomposeTrapezoids(loops);
    }
    loops_ = loops.size();
    centres_.clear();
    for (const auto& t : dec_.cells)
      centres_.push_back({(t.x0 + t.x1) / 2, (t.yb0 + t.yb1 + t.yt0 + t.yt1) / 4});
    portals_.clear();
    cellPortals_.assign(dec_.cells.size(), {});
    for (const auto& a : dec_.adjacency) {
      detail::Portal p;
      p.cellA = a.a;
      p.cellB = a.b;
      p.a = {a.x, a.y0};
      p.b = {a.x, a.y1};
      cellPortals_[size_t(a.a)].push_back(int(portals_.size()));
      cellPortals_[size_t(a.b)].push_back(int(portals_.size()));
      portals_.push_back(p);
    }
    buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  void usePolygons(const PolygonWorld* w) { world_ = w; }
  nlohmann::json setupStats() const override {
    double area = 0;
    for (const auto& t : dec_.cells) area += t.area();
    return {{"build_ms", buildMs_},       {"boundary_loops", loops_},       {"vertices", dec_.vertices},
            {"cells", dec_.cells.size()}, {"adjacencies", portals_.size()}, {"free_area_cells", area},
            {"exact_polygons", world_ != nullptr}};
  }
  void describe(Plan& plan) const override {
    for (const auto& t : dec_.cells) plan.cells.push_back(t.outline());
  }
  int locate(const Point& p) const {
    // Prefer a cell containing the point strictly inside; else within eps.
    int best = -1;
    for (size_t i = 0; i < dec_.cells.size(); ++i)
      if (dec_.cells[i].contains(p, 1e-9)) {
        best = int(i);
        if (dec_.cells[i].contains(p, -1e-9)) return best;
      }
    return best;
  }
  using Planner::solve;
  Plan solve(const Query& q, const SolveOptions& /*opt*/) override {
    const auto t0 = std::chrono::steady_clock::now();
    const CSpace& cs = *cs_;
    Plan plan;
    const int ls = locate(q.start), lg = locate(q.goal);
    if (ls < 0 || lg < 0) {
      plan.reason = std::string("the ") + (ls < 0 ? "start" : "goal") + " is in no trapezoid (not in C_free)";
    } else {
      // Exact polygons: free in the polygons, and on the grid that every planner's path is validated on.
      auto ok = [&](const Point& a, const Point& b) {
        return (!world_ || world_->segmentFree(cs.toWorld(a), cs.toWorld(b))) && cs.segmentFree(a, b);
      };
      auto pp = detail::searchPortals(portals_, cellPortals_, centres_, ls, lg, q.start, q.goal, ok, 3);
      if (!pp.found) {
        plan.reason = "no channel of trapezoids joins the start cell to the goal cell";
      } else {
        plan.found = true;
        plan.waypoints = removeCollinear(pp.points);
        for (int c : pp.cells) plan.channel.push_back(dec_.cells[size_t(c)].outline());
        plan.stats["channel_cells"] = pp.cells.size();
      }
    }
    plan.timeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  }

 private:
  const CSpace* cs_ = nullptr;
  const PolygonWorld* world_ = nullptr;
  TrapezoidalDecomposition dec_;
  std::vector<detail::Portal> portals_;
  std::vector<std::vector<int>> cellPortals_;
  std::vector<Point> centres_;  // a point inside each trapezoid (midline centre)
  size_t loops_ = 0;
  double buildMs_ = 0;
};

}  // namespace

std::unique_ptr<Planner> makeTrapezoidPlanner() { return std::make_unique<TrapezoidPlanner>(); }

std::unique_ptr<Planner> makeTrapezoidPlanner(const PolygonWorld* world) {
  auto p = std::make_unique<TrapezoidPlanner>();
  p->usePolygons(world);
  return p;
}

}  // namespace amr::planning
