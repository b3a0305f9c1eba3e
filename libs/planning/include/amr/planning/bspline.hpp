#pragma once
// Cubic B-spline fit of a path kept collision-free (see bspline.cpp).
#include "amr/planning/planner.hpp"

namespace amr::planning {

struct SplineFit {
  Polyline path;                  ///< the curve sampled (>= 8 per span, ~4 per cell), every segment collision-free
  bool fitted = false;            ///< false: a corner could not be rounded within the refinements (path = input)
  int refinements = 0;            ///< rounds of tightening the corners of colliding spans
  double maxCurvature = 0;        ///< max |kappa| of the curve (1/cell; from the spline's derivatives, 4x the samples)
};

/// Uniform cubic B-spline with the vertices of `path` as control points (end points tripled, so the curve
/// starts and ends there, tangent to the first and last segment). Spans whose samples collide get their corners
/// tightened: control points inserted on both legs of each corner at a fraction t = 1/2, 1/4, ... of the leg (the
/// curve then hugs the corner, still C2 with finite curvature); after `maxLevel` halvings the path is returned
/// unchanged (fitted = false). The control polygon keeps the length of `path`, and a B-spline is never longer
/// than its control polygon, so the result is never longer than `path`. `path` must be collision-free.
SplineFit fitBSpline(const CSpace& cs, const Polyline& path, int maxLevel = 8);

}  // namespace amr::planning
