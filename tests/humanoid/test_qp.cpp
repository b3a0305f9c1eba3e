// Goldfarb-Idnani QP solver against known optima and the KKT conditions of seeded random QPs.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>

#include "amr/humanoid/qp_solver.hpp"

using namespace amr::humanoid;

TEST(GoldfarbIdnani, NocedalWrightExample16_4) {
  // min (x1 - 1)^2 + (x2 - 2.5)^2 subject to five linear inequalities: optimum (1.4, 1.7), one active row.
  Eigen::MatrixXd H = 2 * Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd g(2);
  g << -2, -5;
  Eigen::MatrixXd A(5, 2);
  A << -1, 2, 1, 2, 1, -2, -1, 0, 0, -1;
  Eigen::VectorXd b(5);
  b << 2, 6, 2, 0, 0;
  const GoldfarbIdnaniQp qp(H);
  const QpResult r = qp.solve(g, Eigen::MatrixXd(0, 2), Eigen::VectorXd(0), A, b);
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.x(0), 1.4, 1e-12);
  EXPECT_NEAR(r.x(1), 1.7, 1e-12);
  ASSERT_EQ(r.active.size(), 1u);
  EXPECT_EQ(r.active[0], 0);
  EXPECT_NEAR(r.inMultipliers(0), 0.8, 1e-12);  // 2 (x - x*) = -lambda a: lambda = 0.8
  EXPECT_NEAR(r.cost + 1 + 6.25, 0.8, 1e-12);   // (0.4^2 + 0.8^2)
}

TEST(GoldfarbIdnani, ProjectionOntoABoxWithAnEquality) {
  // min |x - p|^2, x in [0, 1]^3, x1 + x2 + x3 = 1: the projection of p onto the probability simplex.
  Eigen::MatrixXd H = 2 * Eigen::MatrixXd::Identity(3, 3);
  Eigen::VectorXd p(3);
  p << 0.8, 0.5, -1;
  const Eigen::VectorXd g = -2 * p;
  Eigen::MatrixXd Aeq = Eigen::MatrixXd::Ones(1, 3);
  Eigen::VectorXd beq = Eigen::VectorXd::Ones(1);
  Eigen::MatrixXd A(6, 3);
  A << Eigen::MatrixXd::Identity(3, 3), -Eigen::MatrixXd::Identity(3, 3);
  Eigen::VectorXd b(6);
  b << 1, 1, 1, 0, 0, 0;
  const GoldfarbIdnaniQp qp(H);
  const QpResult r = qp.solve(g, Aeq, beq, A, b);
  ASSERT_TRUE(r.feasible);
  // Projection onto the simplex: x = max(p - tau, 0) with tau = 0.15 -> (0.65, 0.35, 0).
  EXPECT_NEAR(r.x(0), 0.65, 1e-12);
  EXPECT_NEAR(r.x(1), 0.35, 1e-12);
  EXPECT_NEAR(r.x(2), 0.0, 1e-12);
}

TEST(GoldfarbIdnani, ReportsInfeasibility) {
  const GoldfarbIdnaniQp qp(Eigen::MatrixXd::Identity(1, 1));
  Eigen::MatrixXd A(2, 1);
  A << 1, -1;
  Eigen::VectorXd b(2);
  b << 0, -1;  // x <= 0 and x >= 1
  EXPECT_FALSE(qp.solve(Eigen::VectorXd::Zero(1), Eigen::MatrixXd(0, 1), Eigen::VectorXd(0), A, b).feasible);
}

TEST(GoldfarbIdnani, RandomQpsSatisfyKkt) {
  std::mt19937 rng(12);
  std::normal_distribution<double> N(0, 1);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 5 + trial % 25, me = trial % 3, mi = 3 * n;
    Eigen::MatrixXd M(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) M(i, j) = N(rng);
    const Eigen::MatrixXd H = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd g(n), x0(n);
    for (int i = 0; i < n; ++i) {
      g(i) = 3 * N(rng);
      x0(i) = N(rng);
    }
    Eigen::MatrixXd Aeq(me, n), Ain(mi, n);
    for (int i = 0; i < me; ++i)
      for (int j = 0; j < n; ++j) Aeq(i, j) = N(rng);
    for (int i = 0; i < mi; ++i)
      for (int j = 0; j < n; ++j) Ain(i, j) = N(rng);
    // Feasible by construction: x0 satisfies everything (inequalities with slack in [0, 1)).
    const Eigen::VectorXd beq = Aeq * x0;
    Eigen::VectorXd bin = Ain * x0;
    for (int i = 0; i < mi; ++i) bin(i) += std::abs(N(rng)) * 0.5;
    GoldfarbIdnaniQp qp(H);
    const QpResult r = qp.solve(g, Aeq, beq, Ain, bin);
    ASSERT_TRUE(r.feasible) << trial;
    const double scale = 1 + g.norm();
    EXPECT_LT((H * r.x + g + Aeq.transpose() * r.eqMultipliers + Ain.transpose() * r.inMultipliers).norm(),
              1e-8 * scale) << trial;
    if (me) {
      EXPECT_LT((Aeq * r.x - beq).norm(), 1e-9 * scale) << trial;
    }
    const Eigen::VectorXd slack = bin - Ain * r.x;
    EXPECT_GT(slack.minCoeff(), -1e-9 * scale) << trial;
    EXPECT_GE(r.inMultipliers.minCoeff(), 0.0) << trial;
    EXPECT_LT(std::abs(slack.dot(r.inMultipliers)), 1e-8 * scale) << trial;
    // The preset-equality path gives the same optimum.
    if (me) {
      qp.setEqualities(Aeq);
      const QpResult r2 = qp.solve(g, beq, Ain, bin);
      ASSERT_TRUE(r2.feasible);
      EXPECT_LT((r2.x - r.x).norm(), 1e-8 * (1 + r.x.norm())) << trial;
    }
    // No feasible point beats it: objective at x0 is not lower.
    EXPECT_LE(r.cost, 0.5 * x0.dot(H * x0) + g.dot(x0) + 1e-9 * scale) << trial;
  }
}
