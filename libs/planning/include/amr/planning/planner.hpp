#pragma once
// Small OMPL-like planning interfaces: a configuration space (C-space grid of a disc robot),
// a query, a Plan (waypoints + statistics + what to draw), and a Planner that is set up once
// per C-space and then answers queries. Planners work in continuous *grid* coordinates
// (cell (c, r) spans [c, c+1) x [r, r+1), row 0 at the bottom); CSpace converts to metres.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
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
  std::vector<float> freeDist;     ///< C-space clearance: distance of each cell centre to the nearest non-free cell centre (cells)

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
  /// Same result as segmentFree, but strides through open space by the C-space clearance (sphere tracing:
  /// the disc of radius freeDist - sqrt(2) around a point holds no non-free square) and walks cells exactly
  /// only near C-obstacles. The checker of the sampling planners.
  bool segmentFreeFast(const Point& a, const Point& b) const;
  /// Workspace clearance in cells at a grid point (of the cell containing it).
  double clearanceAt(const Point& g) const;
  /// Workspace clearance bilinearly interpolated between cell centres (cells), and its gradient
  /// (bilinear interpolation of the central differences, so it is continuous).
  double clearanceSmooth(const Point& g) const;
  Point clearanceGradient(const Point& g) const;
};

/// A field of cell values (row-major, width x height) bilinearly interpolated between cell centres at grid
/// point g (clamped to the outermost centres), and its gradient (central differences, interpolated the same
/// way, so it is continuous).
double bilinear(const std::vector<float>& f, int width, int height, const Point& g);
Point bilinearGradient(const std::vector<float>& f, int width, int height, const Point& g);

/// Builds the C-space; `robotRadius` in metres.
CSpace buildCSpace(const maps::OccupancyGrid& map, double robotRadius, bool unknownFree);

struct Query {
  Point start, goal;  ///< grid coordinates
  double startHeading = 0, goalHeading = 0;  ///< rad (used by planners in R^2 x SO(2))
};

/// One motion primitive of a unicycle: forward speed v (cells/s), turn rate omega (rad/s) for `duration` s.
struct Control {
  double v = 0, omega = 0, duration = 0;
};

/// Budget and seed of one solve(): the planner stops at the first of the limits (0 = none).
struct SolveOptions {
  uint64_t seed = 1;
  double maxTimeMs = 0;
  size_t maxIterations = 0;
};

struct Plan {
  bool found = false;
  std::string reason;            ///< why no path (when !found)
  Polyline waypoints;            ///< grid coordinates
  Polyline rawWaypoints;         ///< the planner's path before --smooth (empty when not smoothed)
  std::vector<double> headings;  ///< heading at each waypoint (rad), when the planner plans in R^2 x SO(2)
  std::vector<Control> controls; ///< unicycle: controls[i] drives waypoints[i] -> waypoints[i+1]
  double timeMs = 0;             ///< query time (setup time is in stats)
  nlohmann::json stats = nlohmann::json::object();
  // What to draw (grid coordinates):
  std::vector<Polyline> roadmap;   ///< GVD arcs, connectivity-graph edges
  std::vector<Polyline> cells;     ///< cell outlines (closed polygons)
  std::vector<Polyline> channel;   ///< outlines of the cells of the channel
  std::vector<Polyline> tree;      ///< sampling planners: tree or roadmap edges
  std::vector<float> heat;         ///< potential fields: one value per cell (NaN = not drawn), shown as a heat map
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  /// Preprocessing for one C-space (roadmap, decomposition). Keeps a reference to `cs`.
  virtual void setup(const CSpace& cs) = 0;
  /// Answers one query (start and goal are free points of the C-space) with the seed and budget of `opt`.
  /// Fills found/reason.
  virtual Plan solve(const Query& q, const SolveOptions& opt) = 0;
  Plan solve(const Query& q) { return solve(q, SolveOptions{}); }
  /// Statistics of setup() (cells, arcs, build time).
  virtual nlohmann::json setupStats() const { return nlohmann::json::object(); }
  /// Fills what to draw of the planner's structure (roadmap arcs, cells) into `plan`.
  virtual void describe(Plan& /*plan*/) const {}
};

/// Parameter values of a planner by name (as on the command line, without "--"); missing = default.
using PlannerParams = std::map<std::string, double>;

struct PlannerParam {
  std::string name;   ///< command-line name, e.g. "step"
  double value;       ///< default
  std::string help;
};

/// One entry of the planner registry: its method name, one line of help, its parameters and factory.
struct PlannerInfo {
  std::string name;
  std::string help;
  std::vector<PlannerParam> params;
  std::function<std::unique_ptr<Planner>(const PlannerParams&)> make;  ///< gets every parameter (defaults filled)
};

/// Every planner of the library, in the order `amr-plan --help` lists them.
const std::vector<PlannerInfo>& plannerRegistry();
/// Throws BadInput naming the method and the known ones.
const PlannerInfo& plannerInfo(const std::string& method);
/// Builds the planner `method` with `params` (unknown parameter names of other planners are ignored).
std::unique_ptr<Planner> makePlanner(const std::string& method, const PlannerParams& params = {});
std::vector<std::string> plannerNames();

// Path helpers (grid coordinates).
double pathLength(const Polyline& p);
/// Index of the first segment in collision, or -1 when all segments are free.
int firstCollision(const CSpace& cs, const Polyline& p);
/// Minimum workspace clearance along the path (cells), sampled every 0.25 cell.
double minClearance(const CSpace& cs, const Polyline& p);
/// Drops vertices that are collinear with their neighbours (same direction).
Polyline removeCollinear(const Polyline& p);
/// Process-wide: keep freed memory mapped (glibc mallopt), so the full-grid buffers of C-space, distance
/// transforms and GVD reuse pages instead of faulting fresh ones (amr-plan calls it at start). With
/// hugeReserveBytes > 0 (once the map size is known: kHeapBytesPerCell per cell), the heap is first grown by that much
/// (at most 1 GB, virtual only) and advised for transparent huge pages (amr::adviseHugePages).
void keepFreedMemory(size_t hugeReserveBytes = 0);
/// Heap bytes per map cell that amr-plan reserves (C-space, distance transforms and the raster GVD fit).
constexpr size_t kHeapBytesPerCell = 80;
/// Milliseconds since `t0` (steady clock).
double msSince(const std::chrono::steady_clock::time_point& t0);

}  // namespace amr::planning
