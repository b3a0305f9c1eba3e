// Collision-free tours for simulation: A* (Hart, Nilsson, Raphael 1968; the project's one graph search,
// amr/core/graph_search.hpp) on the 8-connected grid of
// cells whose clearance (exact EDT, Felzenszwalb & Huttenlocher 2012) exceeds the wanted margin,
// each move costing length * (1 + w / clearance) to keep to the middle of corridors; the path is
// followed by a pure-pursuit unicycle (Coulter 1992: curvature 2 sin(alpha) / L).
#include <algorithm>
#include <cmath>

#include "amr/core/error.hpp"
#include "amr/core/graph_search.hpp"
#include "amr/core/random.hpp"
#include "amr/io/simulator.hpp"
#include "amr/maps/distance_transform.hpp"

namespace amr::io {

namespace {

struct Planner {
  const maps::OccupancyGrid& g;
  std::vector<float> clear;  // metres
  std::vector<uint8_t> ok;
  int w, h;

  std::vector<int> astar(int from, int to) const {
    const int tc = to % w, tr = to / w;
    auto heur = [&](int i) {
      const double dx = std::abs(i % w - tc), dy = std::abs(i / w - tr);
      return (std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy)) * g.resolution();
    };
    auto neighbours = [&](int i, auto&& relax) {
      const int c = i % w, r = i / w;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          if (!dr && !dc) continue;
          const int nc = c + dc, nr = r + dr;
          if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
          const int j = nr * w + nc;
          if (!ok[size_t(j)]) continue;
          const double len = (dr && dc ? std::sqrt(2.0) : 1.0) * g.resolution();
          relax(j, len * (1.0 + 0.5 / std::max(0.05f, clear[size_t(j)])), j);
        }
    };
    const SearchResult r = graphSearch(size_t(w) * size_t(h), {{from, 0.0}}, neighbours, heur,
                                       [to](int v) { return v == to; });
    return r.found() ? r.pathTo(to) : std::vector<int>{};
  }
};

}  // namespace

std::vector<Pose2> generateTour(const maps::OccupancyGrid& grid, size_t steps, Rng& rng, const TourOptions& opt) {
  Planner p{grid, {}, {}, grid.width(), grid.height()};
  const auto df = maps::euclideanDistanceTransform(maps::obstacleMask(grid, true), p.w, p.h);
  const size_t n = grid.size();
  p.clear.resize(n);
  float best = 0;
  int start = -1;
  for (size_t i = 0; i < n; ++i) {
    // Distance between cell centres, minus half a cell to the obstacle's edge; cells beyond
    // the grid border count as unknown (blocking), so clamp by the distance to the border.
    const int c = int(i % size_t(p.w)), r = int(i / size_t(p.w));
    const float border = float(std::min(std::min(c, p.w - 1 - c), std::min(r, p.h - 1 - r)) + 0.5);
    const float d = std::min(df.dist[i] - 0.5f, border) * float(grid.resolution());
    p.clear[i] = grid.isFree(c, r) ? std::max(0.0f, d) : 0.0f;
    if (p.clear[i] > best) {
      best = p.clear[i];
      start = int(i);
    }
  }
  if (start < 0) throw BadInput("map has no free space to drive in");
  const double margin = std::min(opt.clearance, 0.6 * double(best));
  p.ok.assign(n, 0);
  for (size_t i = 0; i < n; ++i) p.ok[i] = p.clear[i] >= margin ? 1 : 0;
  // Cells reachable from the start.
  std::vector<int> reach;
  {
    std::vector<uint8_t> seen(n, 0);
    std::vector<int> stack{start};
    seen[size_t(start)] = 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      reach.push_back(i);
      const int c = i % p.w, r = i / p.w;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int nc = c + dc, nr = r + dr;
          if (nc < 0 || nr < 0 || nc >= p.w || nr >= p.h) continue;
          const size_t j = size_t(nr) * size_t(p.w) + size_t(nc);
          if (p.ok[j] && !seen[j]) {
            seen[j] = 1;
            stack.push_back(int(j));
          }
        }
    }
    std::sort(reach.begin(), reach.end());
  }
  auto centre = [&](int i, double& x, double& y) { grid.cellCenter(i % p.w, i / p.w, x, y); };

  std::vector<Pose2> poses;
  Pose2 pose;
  centre(start, pose.x, pose.y);
  pose.yaw = rng.uniform(-kPi, kPi);
  poses.push_back(pose);
  const double lookahead = std::max(2.0 * grid.resolution(), std::min(0.5, margin));
  std::vector<std::pair<double, double>> path;
  size_t progress = 0;
  int current = start, failures = 0;
  while (poses.size() < steps + 1) {
    if (progress + 1 >= path.size()) {
      // A new goal at least a few metres away when the map allows.
      int goal = reach[size_t(rng.uniform() * double(reach.size())) % reach.size()];
      for (int k = 0; k < 20; ++k) {
        double gx, gy;
        centre(goal, gx, gy);
        if (std::hypot(gx - pose.x, gy - pose.y) > 3.0) break;
        goal = reach[size_t(rng.uniform() * double(reach.size())) % reach.size()];
      }
      const auto cells = p.astar(current, goal);
      if (cells.size() < 2) {
        if (++failures > 50) throw BadInput("map: cannot find a tour through the free space");
        continue;
      }
      path.clear();
      for (int c : cells) {
        double x, y;
        centre(c, x, y);
        path.push_back({x, y});
      }
      progress = 0;
      current = goal;
    }
    // Pure pursuit: the first path point at least `lookahead` ahead of the robot.
    while (progress + 1 < path.size() &&
           std::hypot(path[progress].first - pose.x, path[progress].second - pose.y) < lookahead)
      ++progress;
    const double tx = path[progress].first, ty = path[progress].second;
    const double alpha = wrapAngle(std::atan2(ty - pose.y, tx - pose.x) - pose.yaw);
    const double L = std::max(1e-6, std::hypot(tx - pose.x, ty - pose.y));
    double v = opt.speed * std::max(0.0, std::cos(alpha));
    if (std::abs(alpha) > kPi / 3) v = 0;  // turn on the spot
    double omega = v > 0 ? 2.0 * v * std::sin(alpha) / L : (alpha > 0 ? 1 : -1) * opt.maxTurnRate;
    omega = std::clamp(omega, -opt.maxTurnRate, opt.maxTurnRate);
    // Exact unicycle integration over dt (arc of a circle).
    const double dth = omega * opt.dt;
    Pose2 d;
    if (std::abs(dth) < 1e-9) {
      d = {v * opt.dt, 0, 0};
    } else {
      const double rad = v / omega;
      d = {rad * std::sin(dth), rad * (1 - std::cos(dth)), dth};
    }
    pose = pose.compose(d);
    poses.push_back(pose);
  }
  return poses;
}

}  // namespace amr::io
