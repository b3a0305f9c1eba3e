#pragma once
// Footstep plans from a goal pose, along a planned path (amr-plan's plan.json) or from a file.
#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "amr/humanoid/footstep_plan.hpp"

namespace amr::humanoid {

/// Body poses along a polyline: steps of at most stepLength in arc length, the heading following the
/// chord over `lookahead`, at most maxRotation per step (shorter steps while the path turns, in-place
/// turns at the end to `goalYaw` when given). The first pose is the start with `startYaw`.
std::vector<Pose2> bodyPosesAlong(const std::vector<Eigen::Vector2d>& path, double startYaw, const double* goalYaw,
                                  const GaitParams& p);

/// The plan that walks through body poses (first = start, feet side by side at stepWidth; the first swing
/// foot is on the side of the first turn; the last step brings the feet side by side again).
FootstepPlan planThroughPoses(const std::vector<Pose2>& poses, const GaitParams& p, const std::string& source);

/// From `start` to `goal`: a straight line when the goal lies ahead along the start heading, otherwise a
/// cubic Hermite curve leaving along the start heading and arriving along the goal heading; when that curve
/// turns too tightly for the feet, turn in place, walk straight, turn in place.
FootstepPlan planToGoal(const Pose2& start, const Pose2& goal, const GaitParams& p);

/// The waypoints of amr-plan's plan.json (docs/formats.md); throws BadInput (file, field) when the plan
/// was not found or has fewer than two distinct points.
std::vector<Eigen::Vector2d> readPlanJson(const std::filesystem::path& file);
FootstepPlan planAlongPath(const std::vector<Eigen::Vector2d>& path, const GaitParams& p, const std::string& source);

/// A footstep file: CSV with a header naming at least t_start,foot,x,y,yaw (foot L/R or left/right);
/// the first row of each foot with t_start = 0 is its initial stance, every later row a step landing at
/// t_start (footsteps.csv written by amr-gait reads back). Throws BadInput naming the file and line.
FootstepPlan readFootstepsCsv(const std::filesystem::path& file, const GaitParams& p);

}  // namespace amr::humanoid
