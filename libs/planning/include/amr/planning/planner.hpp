#pragma once
// Small OMPL-like planning interfaces: a configuration space (C-space grid of a disc robot),
// a query, a Plan (waypoints + statistics + what to draw), and a Planner that is set up once
// per C-space and then answers queries. Planners work in continuous *grid* coordinates
// (cell (c, r) spans [c, c+1) x [r, r+1), row 0 at the bottom); CSpace converts to metres.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "amr/maps/occupancy_grid.hpp"

namespace amr::planning {

struct Point {
  double x = 0, y = 0;
};
inline double dist(const Point& a, const Point& b) { return std::hypot(a.x - b.x, a.y - b.y); }
using Polyline = std::vector<Point>;

/// C-space of a disc robot on a grid: a cell is free when the robot centred at the cell centre does not
/// touch an obstacle (amr::maps::inflate). Unknown cells are obstacles unless `unknownFree`.
struct CSpace {
  maps::OccupancyGrid map;      ///< the input map (workspace)
  int width = 0, height = 0;
  double resolution = 1;
  double robotRadius = 0;
  std::vector<uint8_t> freeMask;   ///< 1 = free in C-space
  std::vector<float> clearance;    ///< workspace clearance of each cell centre in cells (EDT to obstacles)

  bool inside(int c, int r) const { return c >= 0 && r >= 0 && c < width && r < height; }
  size_t idx(int c, int r) const { return size_t(r) * size_t(width) + size_t(c); }
  bool isFree(int c, int r) const { return inside(c, r) && freeMask[idx(c, r)] != 0; }
  /// A free point (grid coordinates): the closed cell containing it is free.
  bool pointFree(const Point& g) const;
  Point toGrid(const Point& world) const;
  Point toWorld(const Point& grid) const;
  /// Collision check of a segment (grid coordinates): free iff every cell whose *closed* square the closed
  /// segment meets is free (touching an obstacle corner counts as collision: no corner cutting).
  bool segmentFree(const Point& a, const Point& b) const;
  /// Workspace clearance in cells at a grid point (of the cell containing it).
  double clearanceAt(const Point& g) const;
};

/// Builds the C-space; `robotRadius` in metres.
CSpace buildCSpace(const maps::OccupancyGrid& map, double robotRadius, bool unknownFree);

struct Query {
  Point start, goal;  ///< grid coordinates
};

struct Plan {
  bool found = false;
  std::string reason;            ///< why no path (when !found)
  Polyline waypoints;            ///< grid coordinates
  double timeMs = 0;             ///< query time (setup time is in stats)
  nlohmann::json stats = nlohmann::json::object();
  // What to draw (grid coordinates):
  std::vector<Polyline> roadmap;   ///< GVD arcs, connectivity-graph edges
  std::vector<Polyline> cells;     ///< cell outlines (closed polygons)
  std::vector<Polyline> channel;   ///< outlines of the cells of the channel
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  /// Preprocessing for one C-space (roadmap, decomposition). Keeps a reference to `cs`.
  virtual void setup(const CSpace& cs) = 0;
  /// Answers one query (start and goal are free points of the C-space). Fills found/reason.
  virtual Plan solve(const Query& q) = 0;
  /// Statistics of setup() (cells, arcs, build time).
  virtual nlohmann::json setupStats() const { return nlohmann::json::object(); }
  /// Fills what to draw of the planner's structure (roadmap arcs, cells) into `plan`.
  virtual void describe(Plan& /*plan*/) const {}
};

struct PlannerOptions {
  double minCellMetres = 0;   ///< quadtree: smallest cell (0 = one grid cell)
  bool smooth = false;        ///< reserved
};

/// "astar" | "retraction" | "retraction-exact" | "trapezoid" | "quadtree"; throws BadInput otherwise.
std::unique_ptr<Planner> makePlanner(const std::string& method, const PlannerOptions& opt = {});
std::vector<std::string> plannerNames();

// Path helpers (grid coordinates).
double pathLength(const Polyline& p);
/// Index of the first segment in collision, or -1 when all segments are free.
int firstCollision(const CSpace& cs, const Polyline& p);
/// Minimum workspace clearance along the path (cells), sampled every 0.25 cell.
double minClearance(const CSpace& cs, const Polyline& p);
/// Drops vertices that are collinear with their neighbours (same direction).
Polyline removeCollinear(const Polyline& p);

}  // namespace amr::planning
