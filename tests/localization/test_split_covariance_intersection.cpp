// Split covariance intersection (split_covariance_intersection.hpp): without correlated parts it is the Kalman
// fusion; with errors the two estimates share, the fused covariance still bounds the fused error (Monte Carlo,
// seeded), where the Kalman fusion that treats them as independent is over-confident.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "amr/localization/split_covariance_intersection.hpp"

using namespace amr::localization;

namespace {
Eigen::Matrix3d spd(double a, double b, double c, double r) {  // a small SPD matrix with correlation r
  Eigen::Matrix3d M;
  M << a * a, r * a * b, 0, r * a * b, b * b, r * b * c, 0, r * b * c, c * c;
  return M;
}
}  // namespace

TEST(SplitCovarianceIntersection, WithoutCorrelatedPartsItIsTheKalmanFusion) {
  ScanInformation s;
  s.G = spd(3, 2, 1, 0.3).inverse() * 4;
  s.Bind = spd(1, 1.5, 0.7, -0.2);
  s.score = {0.3, -0.1, 0.05};
  const Eigen::Matrix3d Pind = spd(0.2, 0.3, 0.1, 0.4);
  const Eigen::Vector3d dPrior(0.05, 0.02, -0.01);
  const SplitFusion f = splitCovarianceIntersection(Pind, Eigen::Matrix3d::Zero(), dPrior, s);
  ASSERT_TRUE(f.ok);
  const Eigen::Matrix3d Y2 = s.G * s.Bind.inverse() * s.G;
  const Eigen::Matrix3d P = (Pind.inverse() + Y2).inverse();
  EXPECT_LT((f.P - P).norm(), 1e-9 * P.norm());
  EXPECT_LT((f.dx - P * (Pind.inverse() * dPrior + s.G * s.Bind.inverse() * s.score)).norm(), 1e-9);
  EXPECT_LT(f.Pdep.norm(), 1e-9 * P.norm());
}

TEST(SplitCovarianceIntersection, BoundsTheErrorTheTwoEstimatesShare) {
  // Truth 0. Prior error a + u, scan-only estimate's error b + T u (u shared: the same map error seen twice),
  // cov(a) = Pind, cov(u) = Pdep, scan-only covariance G^-1 (Bind + Bdep) G^-1 with Bdep = G T Pdep T^T G.
  const Eigen::Matrix3d Pind = spd(0.05, 0.05, 0.02, 0.1), Pdep = spd(0.1, 0.08, 0.03, 0.3);
  const Eigen::Matrix3d T = Eigen::Vector3d(0.9, 1.1, 0.8).asDiagonal();
  ScanInformation s;
  s.G = spd(1, 1.2, 0.5, 0.2).inverse();
  const Eigen::Matrix3d Cind = spd(0.04, 0.06, 0.02, -0.1);  // the scan-only estimate's independent covariance
  s.Bind = s.G * Cind * s.G;
  s.Bdep = s.G * T * Pdep * T.transpose() * s.G;
  const Eigen::Matrix3d La = Pind.llt().matrixL(), Lu = Pdep.llt().matrixL(), Lb = Cind.llt().matrixL();
  std::mt19937 rng(11);
  std::normal_distribution<double> n01;
  const auto gauss = [&] { return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)); };
  double nees = 0, neesKalman = 0;
  const int N = 4000;
  const Eigen::Matrix3d Pk = (Pind + Pdep).inverse() + s.G * (s.Bind + s.Bdep).inverse() * s.G;  // information
  for (int k = 0; k < N; ++k) {
    const Eigen::Vector3d u = Lu * gauss();
    const Eigen::Vector3d prior = La * gauss() + u, scan = Lb * gauss() + T * u;
    s.score = s.G * scan;  // linearised at the truth (0): the scan-only estimate is G^-1 score
    const SplitFusion f = splitCovarianceIntersection(Pind, Pdep, prior, s);
    ASSERT_TRUE(f.ok);
    nees += f.dx.dot(f.P.inverse() * f.dx) / N;
    const Eigen::Vector3d xk = Pk.inverse() * ((Pind + Pdep).inverse() * prior + s.G * (s.Bind + s.Bdep).inverse() * s.score);
    neesKalman += xk.dot(Pk * xk) / N;
  }
  // Consistent: at most 3 (the bound is tight when the shared errors are nearly the same), within the sample mean's
  // spread (one sigma of it is 3 sqrt(2 / (3 N)) = 0.04).
  EXPECT_LT(nees, 3.12) << "the fused covariance bounds the error";
  EXPECT_GT(nees, 1.5) << "and not by much";
  EXPECT_GT(neesKalman, 3.5) << "the Kalman fusion counts the shared error twice";
}
