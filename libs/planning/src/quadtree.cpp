// Approximate cell decomposition with a quadtree (Latombe, "Robot Motion Planning", 1991, ch. 6;
// H. Samet, "The quadtree and related hierarchical data structures", ACM Comput. Surv. 16(2), 1984).
// A cell is free if all its grid cells are free, occupied if none is, mixed otherwise; mixed cells are
// split until `minCell`, where they count as blocked (conservative). Free leaves sharing a boundary of
// positive length are adjacent; the channel and path go through the midpoints of the common boundaries.
// Cell classification is O(1) per cell with a summed-area table.
#include "amr/planning/quadtree.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "portal_search.hpp"

namespace amr::planning {

Quadtree buildQuadtree(const CSpace& cs, int minCell) {
  Quadtree qt;
  const int W = cs.width, H = cs.height;
  qt.side = 1;
  while (qt.side < std::max(W, H)) qt.side *= 2;
  qt.minCell = 1;
  while (qt.minCell * 2 <= std::max(1, minCell) && qt.minCell < qt.side) qt.minCell *= 2;
  std::vector<int64_t> sat(size_t(W + 1) * (H + 1), 0);
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c)
      sat[size_t(r + 1) * (W + 1) + c + 1] = sat[size_t(r) * (W + 1) + c + 1] + sat[size_t(r + 1) * (W + 1) + c] -
                                             sat[size_t(r) * (W + 1) + c] + cs.freeMask[cs.idx(c, r)];
  auto freeIn = [&](int x, int y, int s) -> int64_t {
    const int x0 = std::min(x, W), y0 = std::min(y, H), x1 = std::min(x + s, W), y1 = std::min(y + s, H);
    if (x1 <= x0 || y1 <= y0) return 0;
    return sat[size_t(y1) * (W + 1) + x1] - sat[size_t(y0) * (W + 1) + x1] - sat[size_t(y1) * (W + 1) + x0] +
           sat[size_t(y0) * (W + 1) + x0];
  };
  std::vector<QuadLeaf> stack{{0, 0, qt.side, QuadLeaf::Mixed}};
  while (!stack.empty()) {
    QuadLeaf q = stack.back();
    stack.pop_back();
    const int64_t f = freeIn(q.x, q.y, q.size);
    const int64_t area = int64_t(q.size) * q.size;
    if (f == area) {
      q.kind = QuadLeaf::Free;
      ++qt.freeLeaves;
      qt.freeArea += double(area);
    } else if (f == 0) {
      q.kind = QuadLeaf::Occupied;
      ++qt.occupiedLeaves;
      if (q.x >= W || q.y >= H) continue;  // wholly outside the map: not kept
    } else if (q.size <= qt.minCell) {
      q.kind = QuadLeaf::Mixed;
      ++qt.mixedLeaves;
    } else {
      const int h = q.size / 2;
      stack.push_back({q.x, q.y, h});
      stack.push_back({q.x + h, q.y, h});
      stack.push_back({q.x, q.y + h, h});
      stack.push_back({q.x + h, q.y + h, h});
      continue;
    }
    qt.leaves.push_back(q);
  }
  return qt;
}

namespace {

class QuadtreePlanner : public Planner {
 public:
  explicit QuadtreePlanner(double minCellMetres) : minCellMetres_(minCellMetres) {}
  std::string name() const override { return "quadtree"; }
  void setup(const CSpace& cs) override {
    cs_ = &cs;
    const auto t0 = std::chrono::steady_clock::now();
    const int minCell = std::max(1, int(std::lround(minCellMetres_ / cs.resolution)));
    qt_ = buildQuadtree(cs, minCell);
    // Free leaves only, with a raster of leaf ids for adjacency and point location.
    free_.clear();
    for (const auto& l : qt_.leaves)
      if (l.kind == QuadLeaf::Free) free_.push_back(l);
    const int W = cs.width, H = cs.height;
    leafOf_.assign(size_t(W) * H, -1);
    for (size_t i = 0; i < free_.size(); ++i) {
      const auto& l = free_[i];
      for (int r = l.y; r < std::min(l.y + l.size, H); ++r)
        std::fill(leafOf_.begin() + long(cs.idx(l.x, r)), leafOf_.begin() + long(cs.idx(std::min(l.x + l.size, W) - 1, r)) + 1,
                  int32_t(i));
    }
    portals_.clear();
    cellPortals_.assign(free_.size(), {});
    centres_.clear();
    for (const auto& l : free_) centres_.push_back({l.x + l.size / 2.0, l.y + l.size / 2.0});
    for (size_t i = 0; i < free_.size(); ++i) {
      const auto& l = free_[i];
      // Right side then top side; neighbour squares share one contiguous boundary each.
      for (int side = 0; side < 2; ++side) {
        const int X = l.x + l.size, Y = l.y + l.size;
        if ((side == 0 && X >= W) || (side == 1 && Y >= H)) continue;
        int k = 0;
        while (k < l.size) {
          const int c = side == 0 ? X : l.x + k, r = side == 0 ? l.y + k : Y;
          if (c >= W || r >= H) break;
          const int32_t nb = leafOf_[cs.idx(c, r)];
          int k1 = k + 1;
          while (k1 < l.size) {
            const int c2 = side == 0 ? X : l.x + k1, r2 = side == 0 ? l.y + k1 : Y;
            if (c2 >= W || r2 >= H || leafOf_[cs.idx(c2, r2)] != nb) break;
            ++k1;
          }
          if (nb >= 0) {
            detail::Portal p;
            p.cellA = int(i);
            p.cellB = nb;
            if (side == 0) {
              p.a = {double(X), double(l.y + k)};
              p.b = {double(X), double(l.y + k1)};
            } else {
              p.a = {double(l.x + k), double(Y)};
              p.b = {double(l.x + k1), double(Y)};
            }
            cellPortals_[i].push_back(int(portals_.size()));
            cellPortals_[size_t(nb)].push_back(int(portals_.size()));
            portals_.push_back(p);
          }
          k = k1;
        }
      }
    }
    buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  nlohmann::json setupStats() const override {
    return {{"build_ms", buildMs_},           {"min_cell_cells", qt_.minCell},
            {"free_cells", qt_.freeLeaves},   {"mixed_cells", qt_.mixedLeaves},
            {"occupied_cells", qt_.occupiedLeaves}, {"adjacencies", portals_.size()},
            {"free_area_cells", qt_.freeArea}};
  }
  void describe(Plan& plan) const override {
    for (const auto& l : qt_.leaves) {
      if (l.kind == QuadLeaf::Occupied) continue;
      plan.cells.push_back(square(l));
    }
  }
  static Polyline square(const QuadLeaf& l) {
    const double x0 = l.x, y0 = l.y, x1 = l.x + l.size, y1 = l.y + l.size;
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
  }
  using Planner::solve;
  Plan solve(const Query& q, const SolveOptions& /*opt*/) override {
    const auto t0 = std::chrono::steady_clock::now();
    const CSpace& cs = *cs_;
    Plan plan;
    auto leafAt = [&](const Point& p) {
      const int c = int(std::floor(p.x)), r = int(std::floor(p.y));
      return cs.inside(c, r) ? leafOf_[cs.idx(c, r)] : -1;
    };
    const int ls = leafAt(q.start), lg = leafAt(q.goal);
    if (ls < 0 || lg < 0) {
      plan.reason = std::string("the ") + (ls < 0 ? "start" : "goal") +
                    " lies in a mixed cell at the smallest cell size (--min-cell too coarse)";
    } else {
      auto pp = detail::searchPortals(portals_, cellPortals_, centres_, ls, lg, q.start, q.goal,
                                      [&](const Point& a, const Point& b) { return cs.segmentFree(a, b); });
      if (!pp.found) {
        plan.reason = "no channel of free quadtree cells joins the start cell to the goal cell";
      } else {
        plan.found = true;
        plan.waypoints = removeCollinear(pp.points);
        for (int c : pp.cells) plan.channel.push_back(square(free_[size_t(c)]));
        plan.stats["channel_cells"] = pp.cells.size();
      }
    }
    plan.timeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  }

 private:
  double minCellMetres_;
  const CSpace* cs_ = nullptr;
  Quadtree qt_;
  std::vector<QuadLeaf> free_;
  std::vector<int32_t> leafOf_;
  std::vector<detail::Portal> portals_;
  std::vector<std::vector<int>> cellPortals_;
  std::vector<Point> centres_;  // centre of each free leaf
  double buildMs_ = 0;
};

}  // namespace

std::unique_ptr<Planner> makeQuadtreePlanner(double minCellMetres) {
  return std::make_unique<QuadtreePlanner>(minCellMetres);
}

}  // namespace amr::planning
