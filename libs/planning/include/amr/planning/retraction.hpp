#pragma once
// Retraction onto the generalized Voronoi diagram (GVD) of C_free, raster and exact variants.
#include <cstdint>
#include <vector>

#include "amr/planning/planner.hpp"

namespace amr::planning {

/// A GVD as a graph: nodes at junctions and ends, arcs as polylines with their clearance.
struct GvdGraph {
  struct Arc {
    int a = -1, b = -1;           ///< node ids
    Polyline points;              ///< grid coordinates, from node a to node b
    std::vector<float> clearance; ///< clearance (cells) at each point
    double length = 0;
  };
  std::vector<Point> nodes;
  std::vector<Arc> arcs;
  /// Number of connected components of the graph.
  int components() const;
};

/// Raster GVD of the C-space (see retraction.cpp): clearance by exact EDT, medial cells by feature-transform
/// discontinuities, a topology-preserving skeleton (distance-ordered homotopic thinning) joining them.
struct RasterGvd {
  int width = 0, height = 0;
  std::vector<float> dist;          ///< C-space clearance (cells, EDT to C-obstacles and the map border)
  std::vector<uint8_t> medial;      ///< 1 = medial (feature-discontinuity) cell
  std::vector<uint8_t> skeleton;    ///< 1 = GVD cell
  std::vector<int32_t> nodeOf;      ///< node id of a GVD cell that is a node, else -1
  std::vector<int32_t> arcOf;       ///< arc id of a GVD cell inside an arc, else -1
  std::vector<int32_t> posInArc;    ///< index in arcCells[arcOf]
  std::vector<std::vector<int32_t>> arcCells;  ///< raster arcs as cell indices (node cell .. node cell)
  GvdGraph graph;
};

/// Builds the raster GVD of the free cells of `cs`.
RasterGvd buildRasterGvd(const CSpace& cs);

std::unique_ptr<Planner> makeRetractionPlanner();
std::unique_ptr<Planner> makeExactRetractionPlanner();

/// Exact GVD of the boundary segments of C_free traced from the grid (Boost.Polygon segment Voronoi),
/// restricted to C_free and to edges of clearance >= `minClearance` cells.
GvdGraph buildExactGvd(const CSpace& cs, double minClearance = 0.5);

}  // namespace amr::planning
