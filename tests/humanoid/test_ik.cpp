// Kinematic control on the bundled 12-DoF biped: forward kinematics (KDL) of the logged joints reproduces
// the logged CoM and soles to <= 1 mm at every sample, with every joint inside its URDF limits.
#include <gtest/gtest.h>

#include <cmath>

#include "amr/core/error.hpp"
#include "amr/humanoid/biped_ik.hpp"
#include "amr/humanoid/footstep_planner.hpp"
#include "amr/humanoid/gait_output.hpp"
#include "amr_test_util.hpp"
#include "gait_test_util.hpp"

using namespace amr;
using namespace amr::humanoid;

namespace {
const std::string kUrdf = std::string(AMR_SOURCE_DIR) + "/datasets/biped12.urdf";
}

TEST(BipedModel, ReadsTheBundledUrdf) {
  const BipedModel m(kUrdf);
  ASSERT_EQ(m.jointNames().size(), 12u);
  EXPECT_EQ(m.jointNames()[0], "l_hip_yaw");
  EXPECT_EQ(m.jointNames()[11], "r_ankle_roll");
  EXPECT_NEAR(m.mass(), 35 + 2 * (0.5 + 0.5 + 4 + 2.5 + 0.3 + 1.2), 1e-9);
  // Straight legs: soles 0.8 m under the hips, 0.1 m to each side.
  const auto p = m.fk({1, 2, 0.8}, 0, Eigen::VectorXd::Zero(12));
  EXPECT_NEAR(p.left.translation().x(), 1, 1e-12);
  EXPECT_NEAR(p.left.translation().y(), 2.1, 1e-12);
  EXPECT_NEAR(p.left.translation().z(), 0, 1e-12);
  EXPECT_NEAR(p.right.translation().y(), 1.9, 1e-12);
  EXPECT_THROW(BipedModel("/nonexistent.urdf"), BadInput);
}

TEST(ClosedLoopIk, ForwardKinematicsOfTheLoggedJointsReproducesTheGait) {
  const BipedModel model(kUrdf);
  const FootstepPlan plan = planToGoal({0, 0, 0}, {1.2, 0.8, kPi / 2}, GaitParams{});
  GaitOptions opt;
  opt.dt = 0.01;
  const GaitResult gait = runGait(plan, opt);
  const IkResult ik = solveIk(model, plan, gait);
  const auto dir = test::tempDir("ik");
  writeStepsCsv(plan, gait, dir / "steps.csv");
  writeJointsCsv(model, ik, dir / "joints.csv");
  auto steps = test::readCsvColumns((dir / "steps.csv").string());
  auto joints = test::readCsvColumns((dir / "joints.csv").string());
  ASSERT_EQ(steps["t"].size(), joints["t"].size());
  double worstCom = 0, worstFoot = 0, worstYaw = 0;
  for (size_t k = 0; k < steps["t"].size(); ++k) {
    Eigen::VectorXd q(12);
    for (int j = 0; j < 12; ++j) {
      q(j) = joints[model.jointNames()[j]][k];
      ASSERT_GE(q(j), model.lower()[j]) << model.jointNames()[j] << " t=" << steps["t"][k];
      ASSERT_LE(q(j), model.upper()[j]) << model.jointNames()[j] << " t=" << steps["t"][k];
    }
    const auto p = model.fk({joints["base_x"][k], joints["base_y"][k], joints["base_z"][k]}, joints["base_yaw"][k], q);
    worstCom = std::max(worstCom, (p.com - Eigen::Vector3d(steps["com_x"][k], steps["com_y"][k], steps["com_z"][k])).norm());
    for (const char* f : {"lfoot", "rfoot"}) {
      const std::string s(f);
      const Eigen::Isometry3d& T = s == "lfoot" ? p.left : p.right;
      worstFoot = std::max(worstFoot, (T.translation() - Eigen::Vector3d(steps[s + "_x"][k], steps[s + "_y"][k],
                                                                         steps[s + "_z"][k])).norm());
      const double yaw = std::atan2(T.linear()(1, 0), T.linear()(0, 0));
      worstYaw = std::max(worstYaw, std::abs(wrapAngle(yaw - steps[s + "_yaw"][k])));
      EXPECT_NEAR(T.linear()(2, 2), 1.0, 1e-6);  // flat
    }
  }
  EXPECT_LE(worstCom, 1e-3);
  EXPECT_LE(worstFoot, 1e-3);
  EXPECT_LE(worstYaw, 1e-3);
  EXPECT_EQ(ik.limitClamps, 0);
}
