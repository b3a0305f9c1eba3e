// Exact GVD of C_free from polygons (retraction-exact): the boundary of the free cells is traced into
// polygons (traceFreeBoundary: exact cell edges, integer coordinates), and the Voronoi diagram of those
// segments is built with Boost.Polygon (S. Fortune's sweep for segment sites, "A sweepline algorithm for
// Voronoi diagrams", Algorithmica 2, 1987, as implemented in boost::polygon::voronoi). Kept are the primary
// edges lying in C_free whose clearance (distance to their sites) stays >= `minClearance` cells; chains
// of degree-2 vertices become one arc, so nodes sit at junctions and ends. Parabolic edges (point-segment)
// are sampled. Retraction r(q): steepest ascent of the raster C-space clearance until the first cell from
// which a straight collision-free segment reaches the GVD (its nearest point on a nearby arc).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <unordered_map>
#include <queue>

#include <boost/polygon/point_data.hpp>
#include <boost/polygon/segment_data.hpp>
#include <boost/polygon/voronoi.hpp>

#include "amr/maps/distance_transform.hpp"
#include "amr/core/graph_search.hpp"
#include "amr/planning/retraction.hpp"
#include "amr/planning/trapezoidal_decomposition.hpp"

namespace bp = boost::polygon;

namespace amr::planning {

namespace {

using ISeg = bp::segment_data<int>;
using IPt = bp::point_data<int>;

double pointSegDist(const Point& p, const Point& a, const Point& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, L2 = dx * dx + dy * dy;
  double t = L2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / L2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
}
Point projectOnSeg(const Point& p, const Point& a, const Point& b, double* tOut = nullptr) {
  const double dx = b.x - a.x, dy = b.y - a.y, L2 = dx * dx + dy * dy;
  double t = L2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / L2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  if (tOut) *tOut = t;
  return {a.x + t * dx, a.y + t * dy};
}

struct Site {
  bool isPoint;
  Point a, b;  ///< the point (a) or the segment (a, b)
  double dist(const Point& p) const { return isPoint ? planning::dist(p, a) : pointSegDist(p, a, b); }
};

}  // namespace

GvdGraph buildExactGvd(const CSpace& cs, double minClearance) {
  const Loops loops = traceFreeBoundary(cs);
  std::vector<ISeg> segs;
  for (const auto& l : loops)
    for (size_t i = 0; i < l.size(); ++i) {
      const Point& a = l[i];
      const Point& b = l[(i + 1) % l.size()];
      segs.emplace_back(IPt(int(a.x), int(a.y)), IPt(int(b.x), int(b.y)));
    }
  bp::voronoi_diagram<double> vd;
  bp::construct_voronoi(segs.begin(), segs.end(), &vd);
  auto siteOf = [&](const bp::voronoi_cell<double>& c) {
    const ISeg& s = segs[c.source_index()];
    const Point p0{double(bp::low(s).x()), double(bp::low(s).y())}, p1{double(bp::high(s).x()), double(bp::high(s).y())};
    if (c.contains_point()) {
      const bool start = c.source_category() == bp::SOURCE_CATEGORY_SEGMENT_START_POINT;
      return Site{true, start ? p0 : p1, {}};
    }
    return Site{false, p0, p1};
  };
  // Kept edges as sampled polylines between Voronoi vertices.
  struct KEdge {
    int v0, v1;
    Polyline pts;
  };
  std::vector<KEdge> kept;
  std::unordered_map<const bp::voronoi_vertex<double>*, int> vid;
  std::vector<Point> vpos;
  auto vertexId = [&](const bp::voronoi_vertex<double>* v) {
    auto it = vid.find(v);
    if (it != vid.end()) return it->second;
    const int id = int(vpos.size());
    vid.emplace(v, id);
    vpos.push_back({v->x(), v->y()});
    return id;
  };
  for (const auto& e : vd.edges()) {
    if (!e.is_primary() || !e.is_finite()) continue;
    if (&e > e.twin()) continue;  // each edge once
    const Point p0{e.vertex0()->x(), e.vertex0()->y()}, p1{e.vertex1()->x(), e.vertex1()->y()};
    const Site s1 = siteOf(*e.cell()), s2 = siteOf(*e.twin()->cell());
    Polyline pts{p0};
    if (e.is_curved()) {
      // Parabola with focus at the point site and directrix the segment site's line: sample by the
      // coordinate u along the directrix, h(u) = ((u - u_f)^2 + h_f^2) / (2 h_f).
      const Site& P = s1.isPoint ? s1 : s2;
      const Site& S = s1.isPoint ? s2 : s1;
      const double dx = S.b.x - S.a.x, dy = S.b.y - S.a.y, L = std::hypot(dx, dy);
      const double ux = dx / L, uy = dy / L, nx = -uy, ny = ux;
      auto toLocal = [&](const Point& p, double& u, double& h) {
        u = (p.x - S.a.x) * ux + (p.y - S.a.y) * uy;
        h = (p.x - S.a.x) * nx + (p.y - S.a.y) * ny;
      };
      double uf, hf, u0, h0, u1, h1;
      toLocal(P.a, uf, hf);
      toLocal(p0, u0, h0);
      toLocal(p1, u1, h1);
      const int n = std::max(2, int(std::ceil(std::abs(u1 - u0))));
      if (std::abs(hf) > 1e-12)
        for (int k = 1; k < n; ++k) {
          const double u = u0 + (u1 - u0) * k / n;
          const double h = ((u - uf) * (u - uf) + hf * hf) / (2 * hf);
          pts.push_back({S.a.x + u * ux + h * nx, S.a.y + u * uy + h * ny});
        }
    }
    pts.push_back(p1);
    // Keep the parts in C_free, clear enough and collision-free on the grid: the whole sampled edge, or its
    // longest valid piece from either end (spurs into corners and niches are clipped, not dropped).
    auto segOk = [&](const Point& a, const Point& b) {
      if (!cs.pointFree(a) || !cs.pointFree(b)) return false;
      double cl;
      if (s1.isPoint) cl = pointSegDist(s1.a, a, b);
      else if (s2.isPoint) cl = pointSegDist(s2.a, a, b);
      else  // segment-segment distance of non-crossing segments
        cl = std::min({pointSegDist(a, s1.a, s1.b), pointSegDist(b, s1.a, s1.b), pointSegDist(s1.a, a, b),
                       pointSegDist(s1.b, a, b)});
      // Chords of parabolic edges come slightly closer to their focus than the edge: 0.1 cell of slack.
      return cl >= minClearance - 0.1 && cs.segmentFree(a, b);
    };
    auto validPrefix = [&](const Polyline& poly) {  // longest valid prefix (possibly ending inside a segment)
      Polyline out{poly[0]};
      for (size_t i = 0; i + 1 < poly.size(); ++i) {
        if (segOk(poly[i], poly[i + 1])) {
          out.push_back(poly[i + 1]);
          continue;
        }
        double lo = 0, hi = 1;
        for (int it = 0; it < 30; ++it) {
          const double m = (lo + hi) / 2;
          if (segOk(poly[i], {poly[i].x + m * (poly[i + 1].x - poly[i].x), poly[i].y + m * (poly[i + 1].y - poly[i].y)}))
            lo = m;
          else
            hi = m;
        }
        if (lo > 1e-6) out.push_back({poly[i].x + lo * (poly[i + 1].x - poly[i].x), poly[i].y + lo * (poly[i + 1].y - poly[i].y)});
        return std::make_pair(out, false);
      }
      return std::make_pair(out, true);
    };
    auto [pre, whole] = validPrefix(pts);
    if (whole) {
      kept.push_back({vertexId(e.vertex0()), vertexId(e.vertex1()), std::move(pts)});
      continue;
    }
    if (pre.size() >= 2 && pathLength(pre) > 1e-6) {
      const int end = int(vpos.size());
      vpos.push_back(pre.back());
      kept.push_back({vertexId(e.vertex0()), end, pre});
    }
    Polyline rev(pts.rbegin(), pts.rend());
    auto [suf, whole2] = validPrefix(rev);
    (void)whole2;
    if (suf.size() >= 2 && pathLength(suf) > 1e-6) {
      const int end = int(vpos.size());
      vpos.push_back(suf.back());
      kept.push_back({vertexId(e.vertex1()), end, suf});
    }
  }
  // Merge chains of degree-2 vertices into arcs.
  std::vector<std::vector<int>> inc(vpos.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    inc[size_t(kept[i].v0)].push_back(int(i));
    inc[size_t(kept[i].v1)].push_back(int(i));
  }
  GvdGraph g;
  std::vector<int> node(vpos.size(), -1);
  auto nodeOf = [&](int v) {
    if (node[size_t(v)] < 0) {
      node[size_t(v)] = int(g.nodes.size());
      g.nodes.push_back(vpos[size_t(v)]);
    }
    return node[size_t(v)];
  };
  std::vector<char> used(kept.size(), 0);
  auto clearanceAt = [&](const Point& p) { return float(cs.clearanceAt(p)); };
  auto walkFrom = [&](int v, int e0) {
    GvdGraph::Arc arc;
    arc.a = nodeOf(v);
    int cur = v, e = e0;
    arc.points.push_back(vpos[size_t(v)]);
    while (true) {
      used[size_t(e)] = 1;
      const KEdge& k = kept[size_t(e)];
      const bool fwd = k.v0 == cur;
      if (fwd) arc.points.insert(arc.points.end(), k.pts.begin() + 1, k.pts.end());
      else arc.points.insert(arc.points.end(), k.pts.rbegin() + 1, k.pts.rend());
      cur = fwd ? k.v1 : k.v0;
      if (inc[size_t(cur)].size() != 2 || node[size_t(cur)] >= 0) break;
      const int next = inc[size_t(cur)][0] == e ? inc[size_t(cur)][1] : inc[size_t(cur)][0];
      if (used[size_t(next)]) break;
      e = next;
    }
    arc.b = nodeOf(cur);
    for (const auto& p : arc.points) arc.clearance.push_back(clearanceAt(p));
    arc.length = pathLength(arc.points);
    g.arcs.push_back(std::move(arc));
  };
  for (size_t v = 0; v < vpos.size(); ++v)
    if (inc[v].size() != 2 && !inc[v].empty())
      for (int e : inc[v])
        if (!used[size_t(e)]) walkFrom(int(v), e);
  for (size_t e = 0; e < kept.size(); ++e)  // cycles of degree-2 vertices
    if (!used[e]) walkFrom(kept[e].v0, int(e));
  return g;
}

namespace {

class ExactRetractionPlanner : public Planner {
 public:
  std::string name() const override { return "retraction-exact"; }
  void setup(const CSpace& cs) override {
    cs_ = &cs;
    const auto t0 = std::chrono::steady_clock::now();
    g_ = buildExactGvd(cs, 0.5);
    buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // C-space clearance (padded so the border is an obstacle) for the ascent.
    const int W = cs.width, H = cs.height, PW = W + 2, PH = H + 2;
    std::vector<uint8_t> seed(size_t(PW) * PH, 1);
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c) seed[size_t(r + 1) * PW + c + 1] = cs.freeMask[cs.idx(c, r)] ? 0 : 1;
    const maps::DistanceField df = maps::euclideanDistanceTransform(seed, PW, PH, false);
    dist_.resize(size_t(W) * H);
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c) dist_[cs.idx(c, r)] = df.dist[size_t(r + 1) * PW + c + 1];
    // Raster index of the arcs' segments: cells within one cell of a segment -> (arc, segment).
    near_.assign(size_t(W) * H, {});
    for (size_t a = 0; a < g_.arcs.size(); ++a) {
      const auto& pts = g_.arcs[a].points;
      for (size_t i = 0; i + 1 < pts.size(); ++i) {
        const int n = std::max(1, int(std::ceil(dist(pts[i], pts[i + 1]) * 2)));
        for (int k = 0; k <= n; ++k) {
          const double t = double(k) / n;
          const int c = int(std::floor(pts[i].x + t * (pts[i + 1].x - pts[i].x)));
          const int r = int(std::floor(pts[i].y + t * (pts[i + 1].y - pts[i].y)));
          for (int dr = -1; dr <= 1; ++dr)
            for (int dc = -1; dc <= 1; ++dc)
              if (cs.inside(c + dc, r + dr)) {
                auto& v = near_[cs.idx(c + dc, r + dr)];
                const std::pair<int, int> key{int(a), int(i)};
                if (std::find(v.begin(), v.end(), key) == v.end()) v.push_back(key);
              }
        }
      }
    }
    adj_.assign(g_.nodes.size(), {});
    for (size_t i = 0; i < g_.arcs.size(); ++i) {
      adj_[size_t(g_.arcs[i].a)].push_back({g_.arcs[i].b, int(i)});
      adj_[size_t(g_.arcs[i].b)].push_back({g_.arcs[i].a, int(i)});
    }
  }
  nlohmann::json setupStats() const override {
    return {{"gvd_build_ms", buildMs_}, {"gvd_nodes", g_.nodes.size()}, {"gvd_arcs", g_.arcs.size()},
            {"gvd_components", g_.components()}};
  }
  void describe(Plan& plan) const override {
    for (const auto& a : g_.arcs) plan.roadmap.push_back(a.points);
  }

  struct Hit {
    Polyline path;  ///< from q to the GVD point
    int arc = -1, seg = -1;
    Point at;
  };
  /// r(q): ascent of the clearance, then BFS, until a cell that sees a nearby arc point.
  Hit retract(const Point& q) const {
    const CSpace& cs = *cs_;
    const int W = cs.width;
    Hit h;
    h.path.push_back(q);
    auto trySee = [&](int32_t cell, const Point& from) {
      double best = INFINITY;
      for (const auto& [a, i] : near_[size_t(cell)]) {
        const auto& pts = g_.arcs[size_t(a)].points;
        const Point x = projectOnSeg(from, pts[size_t(i)], pts[size_t(i) + 1]);
        const double d = dist(from, x);
        if (d < best && cs.segmentFree(from, x)) {
          best = d;
          h.arc = a;
          h.seg = i;
          h.at = x;
        }
      }
      return std::isfinite(best);
    };
    int32_t cur = int32_t(std::floor(q.y)) * W + int32_t(std::floor(q.x));
    if (trySee(cur, q)) {
      h.path.push_back(h.at);
      return h;
    }
    static const int dc[8] = {1, 1, 0, -1, -1, -1, 0, 1}, dr[8] = {0, 1, 1, 1, 0, -1, -1, -1};
    while (true) {
      const int c = cur % W, r = cur / W;
      int32_t best = -1;
      float bd = dist_[size_t(cur)];
      for (int k = 0; k < 8; ++k) {
        const int cc = c + dc[k], rr = r + dr[k];
        if (!cs.isFree(cc, rr)) continue;
        if ((k & 1) && (!cs.isFree(cc, r) || !cs.isFree(c, rr))) continue;
        if (dist_[cs.idx(cc, rr)] > bd) {
          bd = dist_[cs.idx(cc, rr)];
          best = rr * W + cc;
        }
      }
      if (best < 0) break;
      cur = best;
      h.path.push_back({cur % W + 0.5, cur / W + 0.5});
      if (trySee(cur, h.path.back())) {
        h.path.push_back(h.at);
        return h;
      }
    }
    // Plateau: breadth-first over free cells (4-connected) to the first cell that sees the GVD.
    std::vector<int32_t> par(cs.freeMask.size(), -2);
    std::deque<int32_t> bfs{cur};
    par[size_t(cur)] = -1;
    while (!bfs.empty()) {
      const int32_t u = bfs.front();
      bfs.pop_front();
      if (u != cur && trySee(u, {u % W + 0.5, u / W + 0.5})) {
        std::vector<Point> tail;
        for (int32_t v = u; v != cur; v = par[size_t(v)]) tail.push_back({v % W + 0.5, v / W + 0.5});
        h.path.insert(h.path.end(), tail.rbegin(), tail.rend());
        h.path.push_back(h.at);
        return h;
      }
      for (int k = 0; k < 8; k += 2) {
        const int cc = u % W + dc[k], rr = u / W + dr[k];
        if (!cs.isFree(cc, rr) || par[cs.idx(cc, rr)] != -2) continue;
        par[cs.idx(cc, rr)] = u;
        bfs.push_back(int32_t(cs.idx(cc, rr)));
      }
    }
    h.arc = -1;
    return h;
  }

  using Planner::solve;
  Plan solve(const Query& q, const SolveOptions& /*opt*/) override {
    const auto t0 = std::chrono::steady_clock::now();
    Plan plan;
    auto done = [&] {
      plan.timeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      return plan;
    };
    if (std::floor(q.start.x) == std::floor(q.goal.x) && std::floor(q.start.y) == std::floor(q.goal.y)) {
      plan.found = true;
      plan.waypoints = {q.start, q.goal};
      return done();
    }
    const Hit hs = retract(q.start), hg = retract(q.goal);
    if (hs.arc < 0 || hg.arc < 0) {
      plan.reason = "no GVD arc reachable from the " + std::string(hs.arc < 0 ? "start" : "goal");
      return done();
    }
    // Pieces of the hit arcs from the hit point to each end.
    auto toA = [&](const Hit& h) {
      const auto& pts = g_.arcs[size_t(h.arc)].points;
      Polyline p{h.at};
      for (int i = h.seg; i >= 0; --i) p.push_back(pts[size_t(i)]);
      return p;
    };
    auto toB = [&](const Hit& h) {
      const auto& pts = g_.arcs[size_t(h.arc)].points;
      Polyline p{h.at};
      for (size_t i = size_t(h.seg) + 1; i < pts.size(); ++i) p.push_back(pts[i]);
      return p;
    };
    const Polyline sA = toA(hs), sB = toB(hs), gA = toA(hg), gB = toB(hg);
    const GvdGraph::Arc& as = g_.arcs[size_t(hs.arc)];
    const GvdGraph::Arc& ag = g_.arcs[size_t(hg.arc)];
    // Direct along the same arc.
    double best = INFINITY;
    Polyline bestMid;
    if (hs.arc == hg.arc) {
      const double ps = pathLength(sA), pg = pathLength(gA);  // positions along the arc from its start
      Polyline mid{hs.at};
      if (hs.seg < hg.seg || (hs.seg == hg.seg && ps <= pg)) {
        for (int i = hs.seg + 1; i <= hg.seg; ++i) mid.push_back(as.points[size_t(i)]);
      } else {
        for (int i = hs.seg; i > hg.seg; --i) mid.push_back(as.points[size_t(i)]);
      }
      mid.push_back(hg.at);
      best = pathLength(mid);
      bestMid = mid;
    }
    const size_t N = g_.nodes.size();
    const double costA = pathLength(sA), costB = pathLength(sB);
    const SearchResult sr = graphSearch(N, {{as.a, costA}, {as.b, costB}}, [&](int u, auto&& relax) {
      for (const auto& [v, arc] : adj_[size_t(u)]) relax(v, g_.arcs[size_t(arc)].length, arc);
    });
    const std::vector<double>& d = sr.cost;
    const double cA = d[size_t(ag.a)] + pathLength(gA), cB = d[size_t(ag.b)] + pathLength(gB);
    int endSide = -1;
    if (cA < best) {
      best = cA;
      endSide = 0;
    }
    if (cB < best) {
      best = cB;
      endSide = 1;
    }
    if (!std::isfinite(best)) {
      plan.reason = "start and goal retract onto different components of the exact GVD";
      return done();
    }
    Polyline mid;
    if (endSide < 0) {
      mid = bestMid;
    } else {
      int v = endSide == 0 ? ag.a : ag.b;
      std::vector<Polyline> pieces;
      while (sr.parent[size_t(v)] >= 0) {
        const auto& arc = g_.arcs[size_t(sr.via[size_t(v)])];
        Polyline p = arc.points;
        if (!(arc.a == sr.parent[size_t(v)] && arc.b == v)) std::reverse(p.begin(), p.end());
        pieces.push_back(std::move(p));
        v = sr.parent[size_t(v)];
      }
      // The search was seeded at both ends of the start's arc; v is the one the path leaves from.
      const bool fromA = v == as.a && (as.a != as.b || costA <= costB);
      mid = fromA ? sA : sB;
      for (auto it = pieces.rbegin(); it != pieces.rend(); ++it) mid.insert(mid.end(), it->begin(), it->end());
      const Polyline& ge = endSide == 0 ? gA : gB;
      mid.insert(mid.end(), ge.rbegin(), ge.rend());
    }
    Polyline p = hs.path;
    p.insert(p.end(), mid.begin(), mid.end());
    p.insert(p.end(), hg.path.rbegin(), hg.path.rend());
    Polyline clean;
    for (const auto& x : p)
      if (clean.empty() || dist(clean.back(), x) > 1e-12) clean.push_back(x);
    plan.found = true;
    plan.waypoints = removeCollinear(clean);
    return done();
  }

 private:
  const CSpace* cs_ = nullptr;
  GvdGraph g_;
  std::vector<float> dist_;
  std::vector<std::vector<std::pair<int, int>>> near_;
  std::vector<std::vector<std::pair<int, int>>> adj_;
  double buildMs_ = 0;
};

}  // namespace

std::unique_ptr<Planner> makeExactRetractionPlanner() { return std::make_unique<ExactRetractionPlanner>(); }

}  // namespace amr::planning
