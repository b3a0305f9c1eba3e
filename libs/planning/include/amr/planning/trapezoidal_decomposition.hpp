#pragma once
// Exact cell decomposition of a polygonal free space into trapezoids (vertical decomposition).
#include <filesystem>
#include <vector>

#include "amr/planning/planner.hpp"

namespace amr::planning {

/// Closed boundary loops of a polygonal region, each oriented with the region on its LEFT
/// (outer boundaries counter-clockwise, holes clockwise). The last vertex is not repeated.
using Loops = std::vector<Polyline>;

/// Exact boundary of the free cells of the C-space (cell edges, collinear runs merged), traced so that cells
/// touching only at a corner stay apart (4-connectivity, as A* without corner cutting). Grid coordinates.
Loops traceFreeBoundary(const CSpace& cs);

struct Trapezoid {
  double x0 = 0, x1 = 0;      ///< vertical sides
  double yb0 = 0, yb1 = 0;    ///< bottom edge at x0 and x1
  double yt0 = 0, yt1 = 0;    ///< top edge at x0 and x1
  double area() const { return 0.5 * (x1 - x0) * ((yt0 - yb0) + (yt1 - yb1)); }
  bool contains(const Point& p, double eps = 1e-9) const;
  Polyline outline() const;
};

struct TrapezoidalDecomposition {
  std::vector<Trapezoid> cells;
  struct Adjacency {
    int a, b;     ///< cell ids (a left of b)
    double x, y0, y1;  ///< common boundary: the vertical segment x, [y0, y1]
  };
  std::vector<Adjacency> adjacency;
  size_t vertices = 0;  ///< input vertices
};

/// Sweep-line vertical decomposition (see trapezoidal_decomposition.cpp). Loops must be simple and
/// non-crossing (touching at vertices is allowed).
TrapezoidalDecomposition decomposeTrapezoids(const Loops& loops);

/// Polygon files (text): '#' comments, one "bounds XMIN YMIN XMAX YMAX" line and "polygon x,y x,y x,y ..."
/// lines (obstacles, metres). Throws BadInput (file:line) for syntax errors, polygons with fewer than 3
/// vertices, self-intersecting polygons, polygons crossing each other or leaving the bounds.
struct PolygonWorld {
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
  std::vector<Polyline> obstacles;
  /// Free-space loops (bounds CCW, obstacles CW).
  Loops freeLoops() const;
  /// Segment does not enter the interior of any obstacle and stays in the bounds.
  bool segmentFree(const Point& a, const Point& b) const;
  bool pointFree(const Point& p) const;
};
PolygonWorld readPolygonFile(const std::filesystem::path& file);
/// Rasterizes a polygon world (cell occupied when its centre is inside an obstacle).
maps::OccupancyGrid rasterize(const PolygonWorld& w, double resolution);
/// True if two non-adjacent edges of the polygon intersect (or adjacent ones overlap).
bool selfIntersects(const Polyline& polygon);

std::unique_ptr<Planner> makeTrapezoidPlanner();
/// Trapezoid planner on the exact polygons of `world` (kept by pointer) instead of the traced grid;
/// the path is checked against the polygons.
std::unique_ptr<Planner> makeTrapezoidPlanner(const PolygonWorld* world);

}  // namespace amr::planning
