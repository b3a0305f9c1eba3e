#pragma once
// RRT for a unicycle with motion primitives (see rrt_unicycle.cpp).
#include <memory>

#include "amr/planning/planner.hpp"

namespace amr::planning {

struct UnicycleOptions {
  double speed = 0.5;              ///< v_bar (m/s)
  double turnRate = 1.0;           ///< omega_bar (rad/s); must be > 0
  double duration = 1.0;           ///< Delta (s)
  double goalTolerance = 0.3;      ///< goal region: distance (m) ...
  double headingTolerance = 3.2;   ///< ... and heading difference (rad); >= pi: any heading
  double goalBias = 0.05;
};

/// The arc of control `u` from pose (p, theta): its start and 8 points along it (grid coordinates; the
/// control's speed in cells/s).
Polyline integrate(const Point& p, double theta, const Control& u);

/// Throws BadInput when the primitives cannot turn (turnRate 0) or a value is not positive.
std::unique_ptr<Planner> makeUnicycleRrtPlanner(const UnicycleOptions& o);

}  // namespace amr::planning
