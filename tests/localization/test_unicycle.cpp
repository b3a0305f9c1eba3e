#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "amr/core/error.hpp"
#include "amr/localization/unicycle.hpp"

using namespace amr;
using namespace amr::localization;

namespace {
double poseErr(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y) + std::abs(wrapAngle(a.yaw - b.yaw)); }
}  // namespace

TEST(Unicycle, ExactReproducesOdometryIncrementOfAnArc) {
  // An arc of radius 2 m through 0.4 rad: the increment's end point in the robot frame.
  const double R = 2, dth = 0.4;
  const Pose2 inc{R * std::sin(dth), R * (1 - std::cos(dth)), dth};
  const Pose2 x0{1, -2, 0.7};
  const UnicycleControl u = controlFromOdometry(inc);
  EXPECT_NEAR(u.ds, R * dth, 1e-12);
  EXPECT_LT(poseErr(unicyclePredict(x0, u, Integration::Exact), x0.compose(inc)), 1e-12);
  // Backwards motion keeps its sign.
  const Pose2 back{-0.3, 0, 0};
  EXPECT_NEAR(controlFromOdometry(back).ds, -0.3, 1e-12);
  EXPECT_LT(poseErr(unicyclePredict(x0, controlFromOdometry(back), Integration::Exact), x0.compose(back)), 1e-12);
}

TEST(Unicycle, StraightLineLimitIsContinuous) {
  const Pose2 x0{0, 0, 0.3};
  for (Integration in : {Integration::Euler, Integration::RK2, Integration::Exact}) {
    const Pose2 a = unicyclePredict(x0, {1.0, 0.0}, in);
    const Pose2 b = unicyclePredict(x0, {1.0, 1e-9}, in);
    EXPECT_NEAR(a.x, std::cos(0.3), 1e-12);
    EXPECT_NEAR(a.y, std::sin(0.3), 1e-12);
    EXPECT_LT(poseErr(a, b), 1e-8);
    // Jacobians at dth = 0 equal the limit of those at tiny dth.
    Eigen::Matrix3d F0, F1;
    Eigen::Matrix<double, 3, 2> G0, G1;
    unicycleJacobians(x0, {1.0, 0.0}, in, F0, G0);
    unicycleJacobians(x0, {1.0, 1e-7}, in, F1, G1);
    EXPECT_LT((F0 - F1).norm(), 1e-6);
    EXPECT_LT((G0 - G1).norm(), 1e-6);
  }
}

TEST(Unicycle, DiscretisationOrder) {
  // One arc of ds = 1 m, dth = 0.5 integrated in n sub-steps: Euler error ~ 1/n, RK2 ~ 1/n^2.
  const Pose2 x0{0, 0, 0.2};
  const UnicycleControl u{1.0, 0.5};
  const Pose2 truth = unicyclePredict(x0, u, Integration::Exact);
  auto run = [&](Integration in, int n) {
    Pose2 x = x0;
    for (int i = 0; i < n; ++i) x = unicyclePredict(x, {u.ds / n, u.dtheta / n}, in);
    return poseErr(x, truth);
  };
  const double e1 = run(Integration::Euler, 10), e2 = run(Integration::Euler, 20);
  const double r1 = run(Integration::RK2, 10), r2 = run(Integration::RK2, 20);
  EXPECT_NEAR(e1 / e2, 2.0, 0.1);
  EXPECT_NEAR(r1 / r2, 4.0, 0.3);
  EXPECT_LT(r1, e1 / 10);
  EXPECT_LT(run(Integration::Exact, 7), 1e-12);
}

TEST(Unicycle, JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  for (Integration in : {Integration::Euler, Integration::RK2, Integration::Exact})
    for (int trial = 0; trial < 50; ++trial) {
      const Pose2 x{U(rng) * 5, U(rng) * 5, U(rng) * 3};
      const UnicycleControl u{U(rng), trial % 5 == 0 ? 1e-5 * U(rng) : U(rng)};
      Eigen::Matrix3d F;
      Eigen::Matrix<double, 3, 2> G;
      unicycleJacobians(x, u, in, F, G);
      const double h = 1e-6;
      for (int i = 0; i < 3; ++i) {
        Pose2 a = x, b = x;
        (i == 0 ? a.x : i == 1 ? a.y : a.yaw) += h;
        (i == 0 ? b.x : i == 1 ? b.y : b.yaw) -= h;
        const Pose2 fa = unicyclePredict(a, u, in), fb = unicyclePredict(b, u, in);
        EXPECT_NEAR((fa.x - fb.x) / (2 * h), F(0, i), 1e-6);
        EXPECT_NEAR((fa.y - fb.y) / (2 * h), F(1, i), 1e-6);
        EXPECT_NEAR(wrapAngle(fa.yaw - fb.yaw) / (2 * h), F(2, i), 1e-6);
      }
      for (int i = 0; i < 2; ++i) {
        UnicycleControl a = u, b = u;
        (i == 0 ? a.ds : a.dtheta) += h;
        (i == 0 ? b.ds : b.dtheta) -= h;
        const Pose2 fa = unicyclePredict(x, a, in), fb = unicyclePredict(x, b, in);
        EXPECT_NEAR((fa.x - fb.x) / (2 * h), G(0, i), 1e-6);
        EXPECT_NEAR((fa.y - fb.y) / (2 * h), G(1, i), 1e-6);
        EXPECT_NEAR(wrapAngle(fa.yaw - fb.yaw) / (2 * h), G(2, i), 1e-6);
      }
    }
}

TEST(Unicycle, CovarianceStaysSymmetricPositiveDefinite) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (Integration in : {Integration::Euler, Integration::RK2, Integration::Exact}) {
    Pose2 x;
    Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * 1e-4;
    MotionNoise n;
    for (int k = 0; k < 5000; ++k) {
      const UnicycleControl u{k % 100 < 10 ? 0.0 : 0.2 * U(rng), k % 7 == 0 ? 0.0 : 0.1 * U(rng)};
      P = unicycleCovariance(x, P, u, in, n);
      x = unicyclePredict(x, u, in);
      ASSERT_EQ(P, P.transpose());
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(P);
      ASSERT_GT(es.eigenvalues().minCoeff(), 0.0) << "step " << k;
    }
    // Uncertainty grows without measurements.
    EXPECT_GT(P(0, 0) + P(1, 1), 1e-2);
  }
}

TEST(Unicycle, ParseIntegration) {
  EXPECT_EQ(parseIntegration("rk2"), Integration::RK2);
  EXPECT_THROW(parseIntegration("rk4"), BadInput);
}
