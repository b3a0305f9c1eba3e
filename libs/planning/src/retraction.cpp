// Retraction onto the generalized Voronoi diagram (C. Ó'Dúnlaing, C. Yap, "A retraction method for planning
// the motion of a disc", J. Algorithms 6(1), 1985; H. Choset, J. Burdick, "Sensor-based exploration: the
// hierarchical generalized Voronoi graph", IJRR 19(2), 2000).
// Raster GVD: clearance d from the exact EDT (Felzenszwalb-Huttenlocher); a cell is *medial* when the nearest
// obstacle cells A, B of it and a 4-neighbour are more than 2 cells apart and their midpoint is clear
// (feature-transform discontinuity, pruned of the bisectors between bumps of one wall); the GVD is the distance-ordered homotopic thinning of
// C_free (J. Pudney, "Distance-ordered homotopic thinning", CVIU 72(3), 1998) anchored at the medial cells:
// simple cells (Yokoi connectivity number N4 = 1) are deleted in increasing d (one sequential pass in d order;
// a deletion re-examines the visited neighbours), so the result is thin, follows
// the ridges of d and has the topology (components, holes) of C_free under 4-connectivity.
// Planning: q -> r(q) by steepest ascent of d (8-neighbour moves, no corner cutting) until a GVD cell;
// Dijkstra over the arcs; the path is q_s -> r(q_s) -> arcs -> r(q_g) -> q_g.
#include <algorithm>
#include <cstring>
#include <chrono>
#include <ctime>
#include <cmath>
#include <deque>
#include <functional>
#include <numeric>
#include <queue>

#include "amr/maps/distance_transform.hpp"
#include "amr/core/graph_search.hpp"
#include "amr/planning/retraction.hpp"

namespace amr::planning {

int GvdGraph::components() const {
  std::vector<int> p(nodes.size());
  std::iota(p.begin(), p.end(), 0);
  std::function<int(int)> find = [&](int x) { return p[x] == x ? x : p[x] = find(p[x]); };
  for (const auto& a : arcs) p[find(a.a)] = find(a.b);
  int n = 0;
  for (size_t i = 0; i < p.size(); ++i) n += find(int(i)) == int(i);
  return n;
}

namespace {

// Neighbour bit k in the order E, NE, N, NW, W, SW, S, SE.
const int kDc[8] = {1, 1, 0, -1, -1, -1, 0, 1};
const int kDr[8] = {0, 1, 1, 1, 0, -1, -1, -1};

// Yokoi's 4-connectivity number: N4 = sum_{k in {0,2,4,6}} x_k - x_k x_{k+1} x_{k+2}.
struct SimpleLut {
  uint8_t simple[256];
  /// The same by 3x3 window in raster order: bit 3 r + c for row r (0 = below), column c (0 = west).
  uint8_t simple9[512];
  /// 8-neighbour mask (order E, NE, N, NW, W, SW, S, SE) of a 3x3 window.
  uint8_t mask9[512];
  SimpleLut() {
    for (int m = 0; m < 256; ++m) {
      auto x = [&](int k) { return (m >> (k & 7)) & 1; };
      int n4 = 0;
      for (int k = 0; k < 8; k += 2) n4 += x(k) - x(k) * x(k + 1) * x(k + 2);
      simple[m] = n4 == 1;
    }
    for (int w = 0; w < 512; ++w) {
      int m = 0;
      for (int k = 0; k < 8; ++k) m |= ((w >> (3 * (1 + kDr[k]) + 1 + kDc[k])) & 1) << k;
      mask9[w] = uint8_t(m);
      simple9[w] = simple[m];
    }
  }
};
const SimpleLut& lut() {
  static const SimpleLut l;
  return l;
}

}  // namespace

RasterGvd buildRasterGvd(const CSpace& cs) {
  RasterGvd g;
  const int W = cs.width, H = cs.height;
  g.width = W;
  g.height = H;
  const size_t n = size_t(W) * H;
  // EDT of the padded grid so that the map border is an obstacle too.
  const int PW = W + 2, PH = H + 2;
  std::vector<uint8_t> seed(size_t(PW) * PH, 1);
  // Row pointers in the per-cell loops: byte stores through vector indexing would alias everything and block
  // vectorization.
  for (int r = 0; r < H; ++r) {
    const uint8_t* f = cs.freeMask.data() + cs.idx(0, r);
    uint8_t* sd = seed.data() + size_t(r + 1) * PW + 1;
    for (int c = 0; c < W; ++c) sd[c] = uint8_t(f[c] ^ 1);  // freeMask is 0 / 1
  }
  maps::DistanceField df = maps::euclideanDistanceTransform(seed, PW, PH, true);
  seed = {};
  const std::vector<int32_t>& feat = df.nearest;  // padded layout
  const std::vector<uint8_t>& fr = cs.freeMask;
  // Thinning state in the padded layout (no bounds checks), one byte per cell: bit 0 foreground, bit 1 anchor
  // (medial), bit 2 visited — one cache line holds all three for a neighbourhood.
  constexpr uint8_t kFg = 1, kAnchor = 2, kVisited = 4;
  std::vector<uint8_t> fp(size_t(PW) * PH + 4, 0);  // + 4: the last window's 4-byte load
  g.dist.resize(n);
  int maxKey = 0;
  for (int r = 0; r < H; ++r) {
    const float* ds = df.dist.data() + size_t(r + 1) * PW + 1;
    const uint8_t* f = fr.data() + cs.idx(0, r);
    float* dd = g.dist.data() + cs.idx(0, r);
    uint8_t* o = fp.data() + size_t(r + 1) * PW + 1;
    float dmax = 0;
    for (int c = 0; c < W; ++c) {
      dd[c] = ds[c];
      o[c] = f[c];  // kFg
      dmax = std::max(dmax, f[c] ? ds[c] : 0.0f);
    }
    maxKey = std::max(maxKey, int(double(dmax) * dmax + 0.5));
  }
  // Medial cells: feature-transform discontinuities between 4-neighbours p, q with nearest obstacle cells
  // A, B more than 2 cells apart whose midpoint M is itself clear (d(M) >= max(1.5, |AB|/4)). The midpoint
  // test keeps corridors (M on the axis) and concave corners (d(M) = |AB| / 2 sqrt 2) and rejects the
  // bisectors between bumps of one wall (M on the wall).
  g.medial.assign(n, 0);
  auto farApart = [&](size_t p, size_t q) {  // padded indices
    const int fp0 = feat[p], fq = feat[q];
    if (fp0 == fq) return false;
    const int ax = fp0 % PW, ay = fp0 / PW, bx = fq % PW, by = fq / PW;
    const double d2 = double(ax - bx) * (ax - bx) + double(ay - by) * (ay - by);
    if (d2 <= 4.0) return false;
    const int mx = (ax + bx) / 2, my = (ay + by) / 2;
    const double dm = df.dist[size_t(my) * PW + mx];
    return dm >= 1.5 && dm * dm * 16.0 >= d2;
  };
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const size_t q = size_t(r + 1) * PW + c + 1;
      if (!fp[q]) continue;
      const size_t p = cs.idx(c, r);
      if (fp[q + 1] && farApart(q, q + 1)) g.medial[g.dist[p] >= g.dist[p + 1] ? p : p + 1] = 1;
      if (fp[q + PW] && farApart(q, q + PW)) g.medial[g.dist[p] >= g.dist[p + W] ? p : p + W] = 1;
    }
  // Distance-ordered homotopic thinning on integer d^2 levels.
  const long off[8] = {1, PW + 1, PW, PW - 1, -1, -PW - 1, -PW, -PW + 1};
  // Sequential DOHT: visit the free cells once in increasing d (counting sort; raster order within one
  // value, which keeps memory access local), delete a visited cell when simple; a deletion re-examines
  // the already visited, kept neighbours (a local stack) — they may have become simple.
  std::vector<int32_t> order;
  {
    auto key = [&](size_t q) { return int(double(df.dist[q]) * df.dist[q] + 0.5); };
    std::vector<int32_t> start(size_t(maxKey) + 2, 0);
    for (size_t q = 0; q < fp.size(); ++q)
      if (fp[q]) ++start[size_t(key(q)) + 1];
    for (int k = 0; k <= maxKey; ++k) start[size_t(k) + 1] += start[size_t(k)];
    order.resize(size_t(start[size_t(maxKey) + 1]));
    for (size_t q = 0; q < fp.size(); ++q)
      if (fp[q]) order[size_t(start[size_t(key(q))]++)] = int32_t(q);
  }
  df = {};
  for (int r = 0; r < H; ++r) {
    const uint8_t* m = g.medial.data() + cs.idx(0, r);
    uint8_t* f = fp.data() + size_t(r + 1) * PW + 1;
    for (int c = 0; c < W; ++c) f[c] = uint8_t(f[c] | (m[c] << 1));  // kAnchor
  }
  // 3x3 window of foreground bits from three 4-byte loads (bit 0 of bytes 0, 1, 2 -> bits 0, 1, 2).
  auto row3 = [&](long q) {
    uint32_t v;
    std::memcpy(&v, &fp[size_t(q - 1)], 4);
    v &= 0x010101u;
    return (v | v >> 7 | v >> 14) & 7u;
  };
  auto window = [&](long q) { return row3(q - PW) | row3(q) << 3 | row3(q + PW) << 6; };
  const SimpleLut& L = lut();
  auto mask = [&](long q) { return int(L.mask9[window(q)]); };
  std::vector<int32_t> stack;
  for (const int32_t q0 : order) {
    fp[size_t(q0)] |= kVisited;
    if (fp[size_t(q0)] & kAnchor) continue;
    stack.push_back(q0);
    while (!stack.empty()) {
      const long q = stack.back();
      stack.pop_back();
      const unsigned w9 = window(q);
      if (!(fp[size_t(q)] & kFg) || !L.simple9[w9]) continue;
      fp[size_t(q)] &= uint8_t(~kFg);
      for (unsigned m = L.mask9[w9]; m; m &= m - 1) {  // the foreground neighbours, in the order of off[]
        const long r = q + off[__builtin_ctz(m)];
        if ((fp[size_t(r)] & (kAnchor | kVisited)) == kVisited) stack.push_back(int32_t(r));
      }
    }
  }
  order = {};
  std::vector<uint8_t>& fg = g.skeleton;
  std::vector<long> rest;
  for (size_t p = 0; p < n; ++p)
    if (g.medial[p]) {
      const long q = long(p / size_t(W) + 1) * PW + long(p % size_t(W)) + 1;
      if (fp[size_t(q)] & kFg) rest.push_back(q);
    }
  for (bool changed = true; changed;) {
    changed = false;
    for (long q : rest) {
      if (!(fp[size_t(q)] & kFg)) continue;
      const int m = mask(q);
      const int n4 = (m & 1) + ((m >> 2) & 1) + ((m >> 4) & 1) + ((m >> 6) & 1);
      if (n4 >= 2 && L.simple[m]) {
        fp[size_t(q)] &= uint8_t(~kFg);
        changed = true;
      }
    }
  }
  fg.resize(n);
  for (int r = 0; r < H; ++r) {
    const uint8_t* f = fp.data() + size_t(r + 1) * PW + 1;
    uint8_t* o = fg.data() + cs.idx(0, r);
    for (int c = 0; c < W; ++c) o[c] = f[c] & kFg;
  }
  fp = {};
  // Graph: nodes = clusters of GVD cells whose 4-degree != 2; arcs = chains of degree-2 cells.
  auto deg = [&](int c, int r) {
    int d = 0;
    for (int k = 0; k < 8; k += 2) {
      const int cc = c + kDc[k], rr = r + kDr[k];
      d += cc >= 0 && rr >= 0 && cc < W && rr < H && fg[size_t(rr) * W + cc];
    }
    return d;
  };
  g.nodeOf.assign(n, -1);
  g.arcOf.assign(n, -1);
  g.posInArc.assign(n, -1);
  std::vector<int32_t> uf;  // union-find over node cells, by temporary index
  std::vector<int32_t> nodeCells;
  std::vector<int32_t> tmp(n, -1);
  std::function<int(int)> find = [&](int x) { return uf[size_t(x)] == x ? x : uf[size_t(x)] = find(uf[size_t(x)]); };
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const size_t p = cs.idx(c, r);
      if (!fg[p] || deg(c, r) == 2) continue;
      tmp[p] = int32_t(nodeCells.size());
      uf.push_back(int32_t(nodeCells.size()));
      nodeCells.push_back(int32_t(p));
      if (c > 0 && tmp[p - 1] >= 0) uf[size_t(find(tmp[p - 1]))] = find(tmp[p]);
      if (r > 0 && tmp[p - W] >= 0) uf[size_t(find(tmp[p - W]))] = find(tmp[p]);
    }
  std::vector<int32_t> rootNode(nodeCells.size(), -1);
  std::vector<double> bestD;
  for (size_t i = 0; i < nodeCells.size(); ++i) {
    const int root = find(int(i));
    if (rootNode[size_t(root)] < 0) {
      rootNode[size_t(root)] = int32_t(g.graph.nodes.size());
      g.graph.nodes.push_back({nodeCells[i] % W + 0.5, nodeCells[i] / W + 0.5});
      bestD.push_back(-1);
    }
    const int id = rootNode[size_t(root)];
    g.nodeOf[size_t(nodeCells[i])] = id;
    if (g.dist[size_t(nodeCells[i])] > bestD[size_t(id)]) {  // node drawn at its cell of largest clearance
      bestD[size_t(id)] = g.dist[size_t(nodeCells[i])];
      g.graph.nodes[size_t(id)] = {nodeCells[i] % W + 0.5, nodeCells[i] / W + 0.5};
    }
  }
  auto walk = [&](int32_t start) {
    const int sc = start % W, sr = start / W;
    for (int k = 0; k < 8; k += 2) {
      const int cc = sc + kDc[k], rr = sr + kDr[k];
      if (cc < 0 || rr < 0 || cc >= W || rr >= H) continue;
      const int32_t v = rr * W + cc;
      if (!fg[size_t(v)] || g.nodeOf[size_t(v)] >= 0 || g.arcOf[size_t(v)] >= 0) continue;
      const int aid = int(g.arcCells.size());
      std::vector<int32_t> chain{start, v};
      g.arcOf[size_t(v)] = aid;
      int32_t prev = start, c0 = v;
      while (true) {
        int32_t next = -1;
        const int c = c0 % W, r = c0 / W;
        for (int j = 0; j < 8; j += 2) {
          const int c2 = c + kDc[j], r2 = r + kDr[j];
          if (c2 < 0 || r2 < 0 || c2 >= W || r2 >= H) continue;
          const int32_t w = r2 * W + c2;
          if (w == prev || !fg[size_t(w)]) continue;
          next = w;
          break;
        }
        if (next < 0) break;  // cannot happen for a degree-2 cell
        chain.push_back(next);
        if (g.nodeOf[size_t(next)] >= 0) break;
        if (g.arcOf[size_t(next)] >= 0) break;  // closed loop back into itself
        g.arcOf[size_t(next)] = aid;
        prev = c0;
        c0 = next;
      }
      for (size_t i = 1; i + 1 < chain.size(); ++i) g.posInArc[size_t(chain[i])] = int32_t(i);
      g.arcCells.push_back(std::move(chain));
    }
  };
  for (int32_t p : nodeCells) walk(p);
  // Loops of degree-2 cells only (around an island): make one of their cells a node.
  for (size_t p = 0; p < n; ++p) {
    if (!fg[p] || g.nodeOf[p] >= 0 || g.arcOf[p] >= 0) continue;
    g.nodeOf[p] = int32_t(g.graph.nodes.size());
    g.graph.nodes.push_back({p % W + 0.5, double(p / W) + 0.5});
    walk(int32_t(p));
  }
  for (const auto& chain : g.arcCells) {
    GvdGraph::Arc a;
    a.a = g.nodeOf[size_t(chain.front())];
    a.b = g.nodeOf[size_t(chain.back())];
    if (a.b < 0) a.b = a.a;
    for (int32_t p : chain) {
      a.points.push_back({p % W + 0.5, p / W + 0.5});
      a.clearance.push_back(g.dist[size_t(p)]);
    }
    a.length = pathLength(a.points);
    g.graph.arcs.push_back(std::move(a));
  }
  return g;
}

namespace {

/// Cell chain -> polyline of cell centres; diagonal shortcuts of staircase corners where both
/// orthogonal cells are free; immediate back-and-forth removed.
Polyline cellsToPolyline(const CSpace& cs, const std::vector<int32_t>& cells) {
  const int W = cs.width;
  std::vector<int32_t> out;
  for (int32_t p : cells) {
    if (!out.empty() && out.back() == p) continue;
    if (out.size() >= 2 && out[out.size() - 2] == p) {
      out.pop_back();
      continue;
    }
    if (out.size() >= 2) {
      const int32_t a = out[out.size() - 2];
      const int ac = a % W, ar = a / W, pc = p % W, pr = p / W;
      if (std::abs(ac - pc) == 1 && std::abs(ar - pr) == 1 && cs.isFree(ac, pr) && cs.isFree(pc, ar)) {
        out.back() = p;
        continue;
      }
    }
    out.push_back(p);
  }
  Polyline pl;
  for (int32_t p : out) pl.push_back({p % W + 0.5, p / W + 0.5});
  return pl;
}

class RetractionPlanner : public Planner {
 public:
  std::string name() const override { return "retraction"; }
  void setup(const CSpace& cs) override {
    cs_ = &cs;
    auto cpuMs = [] {
      timespec t{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
      return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
    };
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpuMs();
    gvd_ = buildRasterGvd(cs);
    buildCpuMs_ = cpuMs() - c0;
    buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // Arc weights: length of the arc after staircase shortcuts.
    weight_.clear();
    for (const auto& ch : gvd_.arcCells) weight_.push_back(pathLength(cellsToPolyline(cs, ch)));
  }
  nlohmann::json setupStats() const override {
    size_t cells = 0, medial = 0;
    for (size_t i = 0; i < gvd_.skeleton.size(); ++i) {
      cells += gvd_.skeleton[i];
      medial += gvd_.medial[i];
    }
    return {{"gvd_build_ms", buildMs_}, {"gvd_build_cpu_ms", buildCpuMs_}, {"gvd_nodes", gvd_.graph.nodes.size()}, {"gvd_arcs", gvd_.graph.arcs.size()},
            {"gvd_cells", cells}, {"medial_cells", medial}, {"gvd_components", gvd_.graph.components()}};
  }

  void describe(Plan& plan) const override {
    for (const auto& a : gvd_.graph.arcs) plan.roadmap.push_back(a.points);
  }

  /// Steepest ascent of the clearance from cell s until a GVD cell (BFS to the nearest one on a plateau).
  std::vector<int32_t> retract(int32_t s, bool* usedBfs) const {
    const CSpace& cs = *cs_;
    const int W = cs.width;
    std::vector<int32_t> chain{s};
    int32_t cur = s;
    while (!gvd_.skeleton[size_t(cur)]) {
      const int c = cur % W, r = cur / W;
      int32_t best = -1;
      float bd = gvd_.dist[size_t(cur)];
      for (int k = 0; k < 8; ++k) {
        const int cc = c + kDc[k], rr = r + kDr[k];
        if (!cs.isFree(cc, rr)) continue;
        if ((k & 1) && (!cs.isFree(cc, r) || !cs.isFree(c, rr))) continue;
        const int32_t v = rr * W + cc;
        if (gvd_.dist[size_t(v)] > bd) {
          bd = gvd_.dist[size_t(v)];
          best = v;
        }
      }
      if (best < 0) {
        *usedBfs = true;
        std::vector<int32_t> par(cs.freeMask.size(), -2);
        std::deque<int32_t> q{cur};
        par[size_t(cur)] = -1;
        int32_t hit = -1;
        while (!q.empty() && hit < 0) {
          const int32_t u = q.front();
          q.pop_front();
          for (int k = 0; k < 8; k += 2) {
            const int cc = u % W + kDc[k], rr = u / W + kDr[k];
            if (!cs.isFree(cc, rr)) continue;
            const int32_t v = rr * W + cc;
            if (par[size_t(v)] != -2) continue;
            par[size_t(v)] = u;
            if (gvd_.skeleton[size_t(v)]) {
              hit = v;
              break;
            }
            q.push_back(v);
          }
        }
        if (hit < 0) return {};  // cannot happen: every free component keeps a GVD cell
        std::vector<int32_t> tail;
        for (int32_t v = hit; v != cur; v = par[size_t(v)]) tail.push_back(v);
        chain.insert(chain.end(), tail.rbegin(), tail.rend());
        break;
      }
      chain.push_back(best);
      cur = best;
    }
    return chain;
  }

  struct Attach {
    int node;
    double cost;
    std::vector<int32_t> cells;  ///< from the retraction cell to the node cell
  };
  std::vector<Attach> attachments(int32_t p) const {
    if (gvd_.nodeOf[size_t(p)] >= 0) return {{gvd_.nodeOf[size_t(p)], 0.0, {p}}};
    const int a = gvd_.arcOf[size_t(p)];
    const int i = gvd_.posInArc[size_t(p)];
    const auto& ch = gvd_.arcCells[size_t(a)];
    std::vector<int32_t> back(ch.rend() - i - 1, ch.rend()), fwd(ch.begin() + i, ch.end());
    const double wb = pathLength(cellsToPolyline(*cs_, back)), wf = pathLength(cellsToPolyline(*cs_, fwd));
    return {{gvd_.nodeOf[size_t(ch.front())], wb, back},
            {gvd_.nodeOf[size_t(ch.back())] >= 0 ? gvd_.nodeOf[size_t(ch.back())] : gvd_.nodeOf[size_t(ch.front())],
             wf, fwd}};
  }

  using Planner::solve;
  Plan solve(const Query& q, const SolveOptions& /*opt*/) override {
    const auto t0 = std::chrono::steady_clock::now();
    const CSpace& cs = *cs_;
    const int W = cs.width;
    Plan plan;
    const int32_t s = int32_t(std::floor(q.start.y)) * W + int32_t(std::floor(q.start.x));
    const int32_t t = int32_t(std::floor(q.goal.y)) * W + int32_t(std::floor(q.goal.x));
    bool bfsS = false, bfsG = false;
    const std::vector<int32_t> rs = retract(s, &bfsS), rg = retract(t, &bfsG);
    plan.stats["retraction_start_cells"] = rs.size();
    plan.stats["retraction_goal_cells"] = rg.size();
    plan.stats["retraction_plateau_bfs"] = bfsS || bfsG;
    std::vector<int32_t> cells;
    if (s == t) {
      cells = {s};
    } else {
      const std::vector<Attach> as = attachments(rs.back()), ag = attachments(rg.back());
      // Same arc: direct walk along it is a candidate.
      double bestDirect = INFINITY;
      std::vector<int32_t> direct;
      const int arcS = gvd_.arcOf[size_t(rs.back())], arcG = gvd_.arcOf[size_t(rg.back())];
      if (arcS >= 0 && arcS == arcG) {
        const auto& ch = gvd_.arcCells[size_t(arcS)];
        const int i = gvd_.posInArc[size_t(rs.back())], j = gvd_.posInArc[size_t(rg.back())];
        if (i <= j) direct.assign(ch.begin() + i, ch.begin() + j + 1);
        else direct.assign(ch.rbegin() + (int(ch.size()) - 1 - i), ch.rbegin() + (int(ch.size()) - j));
        bestDirect = pathLength(cellsToPolyline(cs, direct));
      } else if (rs.back() == rg.back()) {
        bestDirect = 0;
        direct = {rs.back()};
      }
      // Dijkstra over nodes from the start attachments.
      const size_t N = gvd_.graph.nodes.size();
      if (adj_.size() != N) buildAdjacency();
      std::vector<std::pair<int, double>> sources;
      for (const auto& a : as)
        if (a.node >= 0) sources.push_back({a.node, a.cost});
      const SearchResult sr = graphSearch(N, sources, [&](int u, auto&& relax) {
        for (const auto& [v, arc] : adj_[size_t(u)]) relax(v, weight_[size_t(arc)], arc);
      });
      double best = bestDirect;
      int bestG = -1;
      for (size_t k = 0; k < ag.size(); ++k)
        if (ag[k].node >= 0 && sr.cost[size_t(ag[k].node)] + ag[k].cost < best) {
          best = sr.cost[size_t(ag[k].node)] + ag[k].cost;
          bestG = int(k);
        }
      if (!std::isfinite(best)) {
        plan.reason = "start and goal retract onto different components of the GVD: they are in different "
                       "components of C_free";
        plan.timeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        return plan;
      }
      cells = rs;
      if (bestG < 0) {
        cells.insert(cells.end(), direct.begin(), direct.end());
      } else {
        // Walk back from the goal node to a start attachment.
        std::vector<std::vector<int32_t>> pieces;
        int v = ag[size_t(bestG)].node;
        while (sr.parent[size_t(v)] >= 0) {
          const int arc = sr.via[size_t(v)];
          const auto& ch = gvd_.arcCells[size_t(arc)];
          const int u = sr.parent[size_t(v)];
          std::vector<int32_t> piece(ch);
          // Orient the arc from u to v.
          const int na = gvd_.nodeOf[size_t(ch.front())];
          if (!(na == u && (gvd_.nodeOf[size_t(ch.back())] == v || gvd_.nodeOf[size_t(ch.back())] < 0))) {
            std::reverse(piece.begin(), piece.end());
          }
          pieces.push_back(std::move(piece));
          v = u;
        }
        // The cheapest start attachment at that source node (the one the search was seeded with).
        size_t k0 = as.size();
        for (size_t k = 0; k < as.size(); ++k)
          if (as[k].node == v && (k0 == as.size() || as[k].cost < as[k0].cost)) k0 = k;
        const auto& sa = as[k0].cells;
        cells.insert(cells.end(), sa.begin(), sa.end());
        for (auto it = pieces.rbegin(); it != pieces.rend(); ++it) cells.insert(cells.end(), it->begin(), it->end());
        const auto& ga = ag[size_t(bestG)].cells;
        cells.insert(cells.end(), ga.rbegin(), ga.rend());
      }
      cells.insert(cells.end(), rg.rbegin(), rg.rend());
    }
    Polyline p{q.start};
    const Polyline mid = cellsToPolyline(cs, cells);
    p.insert(p.end(), mid.begin(), mid.end());
    p.push_back(q.goal);
    plan.found = true;
    plan.waypoints = removeCollinear(p);
    plan.timeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  }

  const RasterGvd& gvd() const { return gvd_; }

 private:
  void buildAdjacency() {
    adj_.assign(gvd_.graph.nodes.size(), {});
    for (size_t i = 0; i < gvd_.graph.arcs.size(); ++i) {
      const auto& a = gvd_.graph.arcs[i];
      if (a.a < 0 || a.b < 0) continue;
      adj_[size_t(a.a)].push_back({a.b, int(i)});
      adj_[size_t(a.b)].push_back({a.a, int(i)});
    }
  }
  const CSpace* cs_ = nullptr;
  RasterGvd gvd_;
  std::vector<double> weight_;
  std::vector<std::vector<std::pair<int, int>>> adj_;
  double buildMs_ = 0, buildCpuMs_ = 0;  ///< wall and CPU (this thread) time of buildRasterGvd
};

}  // namespace

std::unique_ptr<Planner> makeRetractionPlanner() { return std::make_unique<RetractionPlanner>(); }

}  // namespace amr::planning
