#pragma once
// Artificial potential fields and their workarounds for local minima (see potential_field.cpp).
#include <memory>

#include "amr/planning/planner.hpp"

namespace amr::planning {

enum class Attractive { Paraboloidal = 0, Conical = 1, Combined = 2 };
enum class Motion { Velocity = 0, Acceleration = 1, Force = 2 };
enum class FieldMethod { Gradient, BestFirst, NavigationFunction, Vortex };

struct PotentialOptions {
  Attractive attractive = Attractive::Combined;
  double kAtt = 1.0;        ///< k_a (1/s for the paraboloid, m/s for the cone)
  double rho = 1.0;         ///< combined: paraboloid inside rho (m), cone beyond, k_b = rho k_a
  double kRep = 0.05;       ///< k_r
  double gamma = 2.0;       ///< gamma of the repulsive potential
  double eta0 = 1.0;        ///< influence distance eta_0 (m)
  Motion motion = Motion::Velocity;
  double dt = 0.05;         ///< integration step (s)
  double mass = 1.0;        ///< Force motion: point mass (kg)
  double damping = 2.0;     ///< Acceleration / Force motion: viscous damping b (1/s, kg/s)
  double maxSpeed = 1.0;    ///< speed limit (m/s)
  double goalTolerance = 0.3;  ///< reached within this distance (m)
  double vortexDirection = 1;  ///< vortex: the gradient rotated +90 degrees (+1) or -90 degrees (-1)
};

/// Total force (m/s in velocity motion) at grid point g: attractive to `goal` plus repulsive from the nearest
/// C-obstacle through the distance transform; `vortex` adds the repulsive force rotated by 90 degrees.
/// Total force (m/s in velocity motion) at grid point g: attractive to `goal` plus repulsive from the nearest
/// C-obstacle through the distance transform.
Point potentialForce(const CSpace& cs, const PotentialOptions& o, const Point& g, const Point& goal);
/// Total potential at grid point g (infinite in C-obstacles).
double potentialValue(const CSpace& cs, const PotentialOptions& o, const Point& g, const Point& goal);
/// Numerical navigation function: the 8-connected path cost (cells) to `goalCell` of every cell (INFINITY when
/// unreachable).
std::vector<double> navigationFunction(const CSpace& cs, int goalCell);

std::unique_ptr<Planner> makePotentialFieldPlanner(FieldMethod m, const PotentialOptions& o);

}  // namespace amr::planning
