// amr/core/consistency: chi-square quantiles, NEES / NIS and the bands of their averages.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>
#include <stdexcept>

#include "amr/core/consistency.hpp"

using namespace amr;

TEST(Consistency, ChiSquareGoldenValues) {
  EXPECT_NEAR(chi2Quantile(0.99, 1), 6.634896601, 1e-6);
  EXPECT_NEAR(chi2Quantile(0.975, 3), 9.348403604, 1e-6);
  EXPECT_NEAR(chi2Quantile(0.95, 2), 5.991464547, 1e-6);
  const auto b = averageNeesBand(3, 100, 0.05);
  EXPECT_NEAR(b.first, chi2Quantile(0.025, 300) / 100, 1e-12);
  EXPECT_LT(b.first, 3.0);
  EXPECT_GT(b.second, 3.0);
  Eigen::Matrix3d P = Eigen::Vector3d(0.04, 0.01, 0.0025).asDiagonal();
  EXPECT_NEAR(poseNees(Pose2{}, Pose2{0.2, 0.1, 0.05}, P), 1 + 1 + 1, 1e-12);
}

TEST(Consistency, ChiSquareQuantilesAndBands) {
  EXPECT_NEAR(amr::chi2Quantile(0.95, 1), 3.841458820694124, 1e-9);
  EXPECT_NEAR(amr::chi2Quantile(0.975, 2), 7.377758908227871, 1e-9);
  EXPECT_NEAR(amr::chi2Quantile(0.025, 3), 0.2157952826238981, 1e-9);
  // Bar-Shalom's example: 50 runs, 2-D state -> band [1.5, 2.6] for the average NEES.
  const auto [lo, hi] = amr::averageNeesBand(2, 50);
  EXPECT_NEAR(lo, 1.5, 0.05);
  EXPECT_NEAR(hi, 2.6, 0.05);
  // A consistent estimator: errors drawn from the stated covariance.
  std::mt19937 gen(11);
  std::normal_distribution<double> normal;
  Eigen::Matrix3d P;
  P << 0.04, 0.01, 0, 0.01, 0.09, 0.002, 0, 0.002, 0.01;
  const Eigen::Matrix3d L = P.llt().matrixL();
  std::vector<double> v, vBad;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d z(normal(gen), normal(gen), normal(gen));
    const Eigen::Vector3d e = L * z;
    v.push_back(amr::poseNees({e.x(), e.y(), e.z()}, {0, 0, 0}, P));
    vBad.push_back(amr::nees(Eigen::VectorXd(e), Eigen::MatrixXd(P / 4)));  // overconfident
  }
  const auto s = amr::summarizeConsistency(v, 3);
  EXPECT_TRUE(s.averageInside) << s.meanValue << " not in [" << s.bandLo << ", " << s.bandHi << "]";
  EXPECT_NEAR(s.fractionInside, 0.95, 0.02);
  EXPECT_FALSE(amr::summarizeConsistency(vBad, 3).averageInside);
  EXPECT_THROW(amr::nees(Eigen::Vector2d(1, 1), Eigen::Matrix2d::Zero()), std::invalid_argument);
}

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "amr/core/covariance_guard.hpp"

TEST(CovarianceGuard, KeepsAValidCovarianceAndRepairsAnIndefiniteOne) {
  amr::CovarianceGuard guard;
  Eigen::MatrixXd P(2, 2);
  P << 2.0, 0.5, 0.5 + 1e-14, 1.0;
  ASSERT_TRUE(guard.check(P, "valid"));
  EXPECT_EQ(P(0, 1), P(1, 0));
  EXPECT_EQ(guard.repairs, 0);
#ifdef NDEBUG
  // |P01|^2 > P00 P11: indefinite (eigenvalues 3.56, -0.56); the repair clips to the floor.
  Eigen::MatrixXd Q(2, 2);
  Q << 1.0, 2.0, 2.0, 1.5;
  ASSERT_TRUE(guard.check(Q, "indefinite"));
  EXPECT_EQ(guard.repairs, 1);
  EXPECT_TRUE(amr::isSymmetricPsd(Q));
  // The repaired matrix is the nearest PSD one: its positive eigenpair is kept.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Q);
  EXPECT_NEAR(es.eigenvalues()(1), 1.25 + std::sqrt(0.0625 + 4.0), 1e-9);
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(2, 2);
  N(0, 1) = std::nan("");
  EXPECT_FALSE(guard.check(N, "nan"));
  EXPECT_EQ(guard.nonFinite, 1);
#endif
}

TEST(CovarianceGuard, CheckLowerMirrorsTheLowerTriangleAndTestsIt) {
  amr::CovarianceGuard guard;
  // A 70 x 70 SPD matrix (partial 32 x 32 tiles at the edge), seeded; its upper triangle overwritten.
  std::srand(7);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(70, 70);
  const Eigen::MatrixXd S0 = B * B.transpose() + Eigen::MatrixXd::Identity(70, 70);
  const Eigen::MatrixXd S = 0.5 * (S0 + S0.transpose());  // exactly symmetric
  Eigen::MatrixXd P = S;
  P.triangularView<Eigen::StrictlyUpper>().setConstant(-5.0);
  ASSERT_TRUE(guard.checkLower(P, "spd"));
  EXPECT_EQ(P, S);  // exactly: mirrored, not averaged
  EXPECT_EQ(guard.repairs, 0);
  EXPECT_EQ(guard.checks, 1);
#ifdef NDEBUG
  Eigen::MatrixXd Q = S;
  Q(50, 3) = 2.0 * std::sqrt(S(50, 50) * S(3, 3));  // a 2x2 principal minor < 0: indefinite
  ASSERT_TRUE(guard.checkLower(Q, "indefinite"));
  EXPECT_EQ(guard.repairs, 1);
  EXPECT_TRUE(amr::isSymmetricPsd(Q));
  Eigen::MatrixXd N = S;
  N(69, 40) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(guard.checkLower(N, "inf"));
  EXPECT_EQ(guard.nonFinite, 1);
#endif
}
