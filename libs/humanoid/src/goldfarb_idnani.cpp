// Goldfarb-Idnani dual active-set method for strictly convex QPs: D. Goldfarb, A. Idnani, "A numerically
// stable dual method for solving strictly convex quadratic programs", Math. Programming 27 (1983) 1-33.
// Starts from the unconstrained minimum and adds violated constraints one at a time, keeping the
// factorisation J' N = [R; 0] (J = L^-T Q, H = L L') updated by Givens rotations; a constraint whose
// multiplier would turn negative is dropped (partial step). Equalities are added first and never dropped.
#include "amr/humanoid/qp_solver.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace amr::humanoid {

void GoldfarbIdnaniQp::setHessian(const Eigen::MatrixXd& H) {
  if (H.rows() != H.cols()) throw std::invalid_argument("QP: H is not square");
  Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("QP: H is not positive definite");
  H_ = H;
  const Eigen::MatrixXd L = llt.matrixL();
  J0_ = L.transpose().triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(H.rows(), H.cols()));
}

namespace {

// Rotates columns (a, b) of J: [Ja Jb] <- [c Ja + s Jb, -s Ja + c Jb].
inline void rotateColumns(Eigen::MatrixXd& J, int a, int b, double c, double s) {
  for (int i = 0; i < J.rows(); ++i) {
    const double u = J(i, a), v = J(i, b);
    J(i, a) = c * u + s * v;
    J(i, b) = -s * u + c * v;
  }
}

}  // namespace

void GoldfarbIdnaniQp::setEqualities(const Eigen::MatrixXd& Aeq) {
  if (Aeq.cols() != size()) throw std::invalid_argument("QP: Aeq has the wrong number of columns");
  Aeq_ = Aeq;
  Hinv_ = J0_ * J0_.transpose();
  M_ = Hinv_ * Aeq.transpose();
  S_ = Eigen::MatrixXd(Aeq * M_).inverse();
  // The factorisation after adding the equalities does not depend on g or beq: run it once.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(size());
  run(zero, Aeq, Eigen::VectorXd::Zero(Aeq.rows()), Eigen::MatrixXd(0, size()), Eigen::VectorXd(0), 1, false);
  Je_ = J_;
  Re_ = R_.topLeftCorner(Aeq.rows(), Aeq.rows());
}

QpResult GoldfarbIdnaniQp::solve(const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
                                 const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int maxIterations) const {
  return run(g, Aeq, beq, Ain, bin, maxIterations, false);
}

QpResult GoldfarbIdnaniQp::solve(const Eigen::VectorXd& g, const Eigen::VectorXd& beq, const Eigen::MatrixXd& Ain,
                                 const Eigen::VectorXd& bin, int maxIterations) const {
  if (Aeq_.rows() == 0 && beq.size() > 0) throw std::logic_error("QP: setEqualities() was not called");
  return run(g, Aeq_, beq, Ain, bin, maxIterations, true);
}

QpResult GoldfarbIdnaniQp::run(const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
                               const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int maxIterations,
                               bool preset) const {
  const int n = size(), me = int(Aeq.rows()), mi = int(Ain.rows());
  const double inf = std::numeric_limits<double>::infinity();
  QpResult res;
  Eigen::MatrixXd& J = J_;
  Eigen::MatrixXd& R = R_;
  J = preset ? Je_ : J0_;  // same size after the first solve: no allocation
  if (R.rows() != n) R.setZero(n, n);
  Eigen::VectorXd x(n);
  std::vector<int> act;   // active constraints: 0..me-1 equalities, me+i inequality row i
  std::vector<double> u;  // their multipliers (>= 0 for inequalities)
  std::vector<double> sign;
  int q = 0;
  Eigen::VectorXd d(n), z(n), r(n);

  // Constraint c in the "n'x >= b" form (equalities oriented so the step is positive).
  auto normal = [&](int c, double sg) -> Eigen::VectorXd {
    return c < me ? Eigen::VectorXd(sg * Aeq.row(c).transpose()) : Eigen::VectorXd(-Ain.row(c - me).transpose());
  };
  auto rhs = [&](int c, double sg) { return c < me ? sg * beq(c) : -bin(c - me); };

  auto addToFactorisation = [&]() {  // d = J' n_p already computed
    for (int j = n - 1; j > q; --j) {
      const double rho = std::hypot(d(j - 1), d(j));
      if (rho == 0) continue;
      const double c = d(j - 1) / rho, s = d(j) / rho;
      rotateColumns(J, j - 1, j, c, s);
      d(j - 1) = rho;
      d(j) = 0;
    }
    R.col(q).head(q + 1) = d.head(q + 1);
    R.col(q).tail(n - q - 1).setZero();
    ++q;
  };
  auto drop = [&](int k) {
    for (int j = k; j < q - 1; ++j) R.col(j).head(q) = R.col(j + 1).head(q);
    R.col(q - 1).setZero();
    for (int j = k; j < q - 1; ++j) {
      const double rho = std::hypot(R(j, j), R(j + 1, j));
      if (rho == 0) continue;
      const double c = R(j, j) / rho, s = R(j + 1, j) / rho;
      for (int l = j; l < q - 1; ++l) {
        const double a = R(j, l), b = R(j + 1, l);
        R(j, l) = c * a + s * b;
        R(j + 1, l) = -s * a + c * b;
      }
      rotateColumns(J, j, j + 1, c, s);
    }
    act.erase(act.begin() + k);
    u.erase(u.begin() + k);
    sign.erase(sign.begin() + k);
    --q;
  };
  auto directions = [&](const Eigen::VectorXd& np) {
    d.noalias() = J.transpose() * np;
    z.noalias() = J.rightCols(n - q) * d.tail(n - q);
    if (q > 0) r.head(q) = R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solve(d.head(q));
  };

  if (preset) {  // equality-constrained minimum, multipliers lambda: Hx + g = Aeq' lambda
    const Eigen::VectorXd hg = Hinv_ * g;
    const Eigen::VectorXd lambda = S_ * (beq + Aeq * hg);
    x = -hg + M_ * lambda;
    R.topLeftCorner(me, me) = Re_;
    for (int c = 0; c < me; ++c) {
      R.col(c).tail(n - c - 1).setZero();
      act.push_back(c);
      u.push_back(lambda(c));
      sign.push_back(1);
    }
    q = me;
  } else {
    x = -(J * (J.transpose() * g));
  }
  // Equalities: full steps only.
  for (int c = preset ? me : 0; c < me; ++c) {
    double sg = 1;
    if (Aeq.row(c).dot(x) - beq(c) > 0) sg = -1;
    const Eigen::VectorXd np = normal(c, sg);
    const double s = np.dot(x) - rhs(c, sg);
    directions(np);
    const double zn = z.dot(np);
    if (std::abs(zn) < 1e-14 * std::max(1.0, np.squaredNorm())) {
      if (std::abs(s) > 1e-9) return res;  // dependent and inconsistent equalities
      continue;
    }
    const double t = -s / zn;
    x += t * z;
    for (int j = 0; j < q; ++j) u[j] -= t * r(j);
    act.push_back(c);
    u.push_back(t);
    sign.push_back(sg);
    addToFactorisation();
  }

  std::vector<char> isActive(mi, 0);
  int it = 0;
  for (; it < maxIterations; ++it) {
    // Most violated inequality.
    int p = -1;
    double worst = 0;
    if (mi > 0) {
      const Eigen::VectorXd viol = Ain * x - bin;
      for (int i = 0; i < mi; ++i) {
        const double tol = 1e-10 * (1 + std::abs(bin(i)));
        if (!isActive[i] && viol(i) > tol && viol(i) > worst) {
          worst = viol(i);
          p = i;
        }
      }
    }
    if (p < 0) break;
    const Eigen::VectorXd np = normal(me + p, 1);
    double up = 0;
    for (; it < maxIterations; ++it) {
      directions(np);
      // Partial step: the first active inequality whose multiplier reaches zero.
      double t1 = inf;
      int k = -1;
      for (int j = 0; j < q; ++j)
        if (act[j] >= me && r(j) > 1e-14 && u[j] / r(j) < t1) {
          t1 = u[j] / r(j);
          k = j;
        }
      const double zn = z.dot(np);
      const double s = np.dot(x) - rhs(me + p, 1);
      const double t2 = zn > 1e-14 * np.squaredNorm() ? -s / zn : inf;
      const double t = std::min(t1, t2);
      if (t == inf) return res;  // infeasible
      if (t2 < inf) x += t * z;
      for (int j = 0; j < q; ++j) u[j] -= t * r(j);
      up += t;
      if (t == t2) {
        act.push_back(me + p);
        u.push_back(up);
        sign.push_back(1);
        isActive[p] = 1;
        addToFactorisation();
        break;
      }
      isActive[act[k] - me] = 0;
      drop(k);
    }
  }
  res.iterations = it;
  res.feasible = it < maxIterations;
  res.x = x;
  res.eqMultipliers = Eigen::VectorXd::Zero(me);
  res.inMultipliers = Eigen::VectorXd::Zero(mi);
  for (int j = 0; j < q; ++j) {
    if (act[j] < me) {
      res.eqMultipliers(act[j]) = -sign[j] * u[j];
    } else {
      res.inMultipliers(act[j] - me) = u[j];
      res.active.push_back(act[j] - me);
    }
  }
  // At the optimum x'Hx = -g'x - mu'beq - lambda'bin (stationarity and complementarity): no O(n^2) product.
  res.cost = 0.5 * (g.dot(x) - res.eqMultipliers.dot(beq) - res.inMultipliers.dot(bin));
  if (!res.feasible) res.cost = 0.5 * x.dot(H_ * x) + g.dot(x);
  return res;
}

}  // namespace amr::humanoid
