#pragma once
// Dense convex QP solver (Goldfarb-Idnani dual active set) for IS-MPC:
//   minimise 1/2 x'Hx + g'x  subject to  Aeq x = beq,  Ain x <= bin,   H symmetric positive definite.
// Debian 12 packages no C++ QP solver (no OSQP, qpOASES, quadprog++), hence this one (docs/humanoid.md).
#include <vector>

#include <Eigen/Core>

namespace amr::humanoid {

struct QpResult {
  bool feasible = false;
  Eigen::VectorXd x;
  double cost = 0;               ///< 1/2 x'Hx + g'x
  Eigen::VectorXd eqMultipliers;  ///< mu:     Hx + g + Aeq' mu + Ain' lambda = 0
  Eigen::VectorXd inMultipliers;  ///< lambda >= 0, zero for inactive rows
  std::vector<int> active;        ///< active inequality rows
  int iterations = 0;
};

class GoldfarbIdnaniQp {
 public:
  GoldfarbIdnaniQp() = default;
  explicit GoldfarbIdnaniQp(const Eigen::MatrixXd& H) { setHessian(H); }
  /// Factorises H once (Cholesky L L', J0 = L^-T); many solves may follow. Throws std::invalid_argument
  /// when H is not positive definite.
  void setHessian(const Eigen::MatrixXd& H);
  int size() const { return int(J0_.rows()); }
  /// Fixes the equality rows (full row rank) and factorises them once too; then solve(g, beq, Ain, bin)
  /// starts from the equality-constrained minimum with the factorisation already built.
  void setEqualities(const Eigen::MatrixXd& Aeq);
  QpResult solve(const Eigen::VectorXd& g, const Eigen::VectorXd& beq, const Eigen::MatrixXd& Ain,
                 const Eigen::VectorXd& bin, int maxIterations = 1000) const;
  /// Not thread-safe: the factorisation workspace is kept between solves (no allocation per solve).
  QpResult solve(const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
                 const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int maxIterations = 1000) const;

 private:
  Eigen::MatrixXd H_, J0_;
  QpResult run(const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
               const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int maxIterations, bool preset) const;
  Eigen::MatrixXd Aeq_, Je_, Re_, Hinv_, M_, S_;  // preset equalities: J, R after adding them; H^-1 Aeq', (Aeq M)^-1
  mutable Eigen::MatrixXd J_, R_;                // workspace
};

}  // namespace amr::humanoid
