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
  /// Goals near obstacles (Ge & Cui, "New potential functions for mobile robot path planning", IEEE TRA 16(5),
  /// 2000): within this distance (m) of the goal the repulsion fades to 0 at the goal, U_r f(rho_g) with
  /// f = 1 - (1 - (rho_g / d)^2)^2 (f ~ 2 (rho_g / d)^2 near the goal, Ge & Cui's n = 2; f = 1 and f' = 0 from d
  /// on), so the goal is the potential's global minimum even within eta_0 of an obstacle. 0 = Khatib's field.
  double goalFade = 1.0;
  Motion motion = Motion::Velocity;
  double dt = 0.05;         ///< integration step (s)
  double mass = 1.0;        ///< Force motion: point mass (kg)
  double damping = 2.0;     ///< Acceleration / Force motion: viscous damping b (1/s, kg/s)
  double maxSpeed = 1.0;    ///< speed limit (m/s)
  double goalTolerance = 0.3;  ///< reached within this distance (m)
  double vortexDirection = 1;  ///< vortex: the gradient rotated +90 degrees (+1) or -90 degrees (-1)
};

/// The obstacles of the repulsive potential: the 8-connected components of the C-obstacles (non-free cells),
/// each with the exact EDT of its workspace obstacle cells on its bounding box grown by eta_0 + the robot radius
/// (so the field is exact wherever that component is within eta_0), plus the map border as one more obstacle.
class ObstacleComponents {
 public:
  ObstacleComponents() = default;
  ObstacleComponents(const CSpace& cs, double eta0);
  size_t size() const { return comps_.size(); }  ///< number of C-obstacle components (the border not counted)
  int labelAt(int c, int r) const { return label_[size_t(r) * size_t(w_) + size_t(c)]; }  ///< -1 on free cells
  /// Sum over the components (and the border) within eta_0 of g of the repulsive potential
  /// k_r / gamma (1/eta_i - 1/eta_0)^gamma, eta_i the clearance (m) of the robot centre from component i; adds the
  /// repulsive force (minus the gradient) to *force when given.
  double repulsion(const CSpace& cs, const PotentialOptions& o, const Point& g, Point* force) const;
  /// Clearance (m) of grid point g from component i (bilinear in its distance field; INFINITY outside its box,
  /// which holds every point within eta_0 of it). Build with the eta_0 of the options passed to repulsion().
  double clearanceFrom(const CSpace& cs, size_t i, const Point& g, Point* grad = nullptr) const;

 private:
  struct Component {
    int x0, y0, w, h;         ///< box in cells
    std::vector<float> dist;  ///< EDT (cells) of the component's workspace obstacle cells on the box
  };
  static constexpr int kBlock = 16;
  int w_ = 0, bw_ = 0;
  std::vector<int32_t> label_;
  std::vector<Component> comps_;
  std::vector<std::vector<int32_t>> blocks_;  ///< components whose box meets each kBlock x kBlock block
};

/// Total force (m/s in velocity motion) at grid point g: attractive to `goal` plus the repulsion of every
/// obstacle component within eta_0 (gradients of the interpolated per-component distance transforms).
Point potentialForce(const CSpace& cs, const ObstacleComponents& obs, const PotentialOptions& o, const Point& g,
                     const Point& goal);
/// Total potential at grid point g (infinite in C-obstacles).
double potentialValue(const CSpace& cs, const ObstacleComponents& obs, const PotentialOptions& o, const Point& g,
                      const Point& goal);
/// Numerical navigation function: the 8-connected path cost (cells) to `goalCell` of every cell (INFINITY when
/// unreachable).
std::vector<double> navigationFunction(const CSpace& cs, int goalCell);

std::unique_ptr<Planner> makePotentialFieldPlanner(FieldMethod m, const PotentialOptions& o);

}  // namespace amr::planning
