#pragma once
// Footstep plans and their timeline: which foot stands where and when, the support polygon, the ZMP
// reference (at the stance foot centre in single support, moving between the feet in double support)
// and the swing-foot trajectories (docs/humanoid.md).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "amr/core/pose2.hpp"

namespace amr::humanoid {

enum class Foot { Left = 0, Right = 1 };
inline Foot other(Foot f) { return f == Foot::Left ? Foot::Right : Foot::Left; }
inline const char* footName(Foot f) { return f == Foot::Left ? "L" : "R"; }

/// Walking parameters (defaults: a 0.814 m CoM, HRP-2-sized feet).
struct GaitParams {
  double stepLength = 0.2;       ///< nominal step length L (m): average speed v = L / (ssTime + dsTime)
  double stepWidth = 0.2;        ///< lateral distance between the foot centres (m)
  double ssTime = 0.6;           ///< single-support duration (s)
  double dsTime = 0.2;           ///< double-support duration (s)
  double initTime = 1.6;         ///< initial double support (s); the ZMP leaves the mid-point in its last dsTime
  double endTime = 1.6;          ///< final double support after the last step (s)
  double footLength = 0.22;      ///< sole size for the support polygon (m)
  double footWidth = 0.12;
  double stepHeight = 0.05;      ///< swing-foot apex height (m)
  double maxStepLength = 0.3;    ///< limits of a step in the stance foot's frame
  double maxStepWidth = 0.4;
  double maxRotation = 0.35;     ///< rad per step
  double comHeight = 0.814;      ///< h (m); omega^2 = g / h
  double gravity = 9.81;
  double lookahead = 0.3;        ///< path heading = chord direction over this distance (m)
  double omega() const;
};

/// One placement of a foot: it stands at `pose` during [tStart, tEnd].
struct Footstep {
  Foot foot = Foot::Left;
  Pose2 pose;
  double tStart = 0, tEnd = 0;
};

/// A keyframe of the ZMP reference: the reference (and IS-MPC's constraint box centre and yaw) moves
/// linearly between consecutive keyframes.
struct ZmpKey {
  double t = 0, x = 0, y = 0, yaw = 0;
};

enum class Support { Double = 0, Left = 1, Right = 2 };

struct FootState {
  double x = 0, y = 0, z = 0, yaw = 0;
};

class FootstepPlan {
 public:
  FootstepPlan() = default;
  /// Builds the timeline from the initial stance (left, right) and a sequence of steps (foot, pose,
  /// touch-down time) that alternate feet. Each step lifts off ssTime before it lands; after a
  /// touch-down the feet share the load for dsTime. Throws BadInput (naming `source`) when the feet
  /// overlap, a step exceeds the limits or the times leave no single support.
  FootstepPlan(const GaitParams& p, const Pose2& left0, const Pose2& right0, const std::vector<Footstep>& steps,
               const std::string& source);

  const GaitParams& params() const { return p_; }
  const std::vector<Footstep>& placements() const { return placements_; }  ///< in touch-down order
  const std::vector<ZmpKey>& zmpKeys() const { return keys_; }
  double duration() const { return duration_; }
  size_t stepCount() const { return steps_; }

  /// ZMP reference (x, y) and the yaw of the box around it at time t (clamped to [0, duration]).
  ZmpKey zmpRef(double t) const;
  Support support(double t) const;
  /// Pose (and height) of a foot at t: standing or on its swing (quintic in the plane, zero velocity and
  /// acceleration at lift-off and touch-down; height 64 h tau^3 (1 - tau)^3).
  FootState foot(Foot f, double t) const;
  /// Corners of the support polygon at t (convex hull of the soles on the ground, counter-clockwise).
  std::vector<Eigen::Vector2d> supportPolygon(double t) const;
  /// Signed distance of (x, y) to the support polygon's border at t (> 0 inside).
  double margin(double t, double x, double y) const;
  /// Mean pose of the two feet at t (the body's heading).
  Pose2 body(double t) const;

 private:
  GaitParams p_;
  std::vector<Footstep> placements_;
  std::vector<ZmpKey> keys_;
  double duration_ = 0;
  size_t steps_ = 0;
};

/// Corners of a sole of the given size at `pose` (counter-clockwise).
std::array<Eigen::Vector2d, 4> soleCorners(const Pose2& pose, double length, double width);
/// Convex hull (counter-clockwise, Andrew's monotone chain).
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> pts);
/// Signed distance from q to the border of a convex counter-clockwise polygon (> 0 inside).
double signedDistance(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q);

}  // namespace amr::humanoid
