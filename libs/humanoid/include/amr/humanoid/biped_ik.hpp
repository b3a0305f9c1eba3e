#pragma once
// Kinematic control of a 12-DoF biped on a floating base (URDF read with urdfdom, kinematics with KDL):
// joint trajectories that realise the CoM and swing-foot trajectories of a gait.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "amr/humanoid/gait.hpp"

namespace amr::humanoid {

class BipedModel {
 public:
  /// Reads the URDF; it needs a root link with two chains ending in links named `l_sole` and `r_sole`,
  /// 12 revolute joints in all. Throws BadInput naming the file.
  explicit BipedModel(const std::filesystem::path& urdf);
  ~BipedModel();
  BipedModel(BipedModel&&) noexcept;

  const std::vector<std::string>& jointNames() const { return names_; }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  double mass() const { return mass_; }

  struct Pose {
    Eigen::Vector3d com;
    Eigen::Isometry3d left, right;  ///< sole frames in the world
  };
  /// Forward kinematics: base (pelvis) at `base` with yaw `baseYaw` (level), joints q in jointNames() order.
  Pose fk(const Eigen::Vector3d& base, double baseYaw, const Eigen::VectorXd& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> names_;
  std::vector<double> lower_, upper_;
  double mass_ = 0;
};

struct IkSample {
  double t = 0;
  Eigen::Vector3d base;
  double baseYaw = 0;
  Eigen::VectorXd q;
  double comError = 0, footError = 0;  ///< residuals after the iterations (m; orientation in rad * 1 m)
};

struct IkResult {
  std::vector<IkSample> samples;
  double maxComError = 0, maxFootError = 0;
  int limitClamps = 0;  ///< samples where a joint was held at a limit
  double meanIterations = 0;
};

/// Closed-loop inverse kinematics at every gait sample: tasks CoM (x, y, h) and both sole poses (feet
/// flat at the plan's yaw), the pelvis level at the body's heading; damped least squares
/// dq = J' (J J' + lambda^2 I)^-1 e from the previous sample's posture until |e| < 1e-7, joints clamped
/// to their limits.
IkResult solveIk(const BipedModel& model, const FootstepPlan& plan, const GaitResult& gait, double lambda = 1e-4);

}  // namespace amr::humanoid
