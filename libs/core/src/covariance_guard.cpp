#include "amr/core/covariance_guard.hpp"

#include "amr/core/run_log.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>

namespace amr {

bool isSymmetricPsd(const Eigen::MatrixXd& P, double tol) {
  if (P.rows() != P.cols() || !P.allFinite()) return false;
  if (P.size() == 0) return true;
  const double scale = std::max(P.cwiseAbs().maxCoeff(), 1e-300);
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > tol * scale) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (P + P.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff() >= -tol * scale;
}

namespace {
/// Necessary conditions of PSD that cost O(n^2): non-negative diagonal, every 2x2 principal minor >= 0.
bool passesCheapPsdTest(const Eigen::Ref<Eigen::MatrixXd>& P) {
  const Eigen::Index n = P.rows();
  if ((P.diagonal().array() < 0).any()) return false;
  for (Eigen::Index j = 0; j < n; ++j) {  // down the columns of the lower triangle (P is column-major)
    const double pjj = P(j, j) * (1 + 1e-9);
    for (Eigen::Index i = j + 1; i < n; ++i)
      if (P(i, j) * P(i, j) > P(i, i) * pjj + 1e-300) return false;
  }
  return true;
}
}  // namespace

void symmetrize(Eigen::Ref<Eigen::MatrixXd> P) {
  constexpr Eigen::Index T = 32;
  const Eigen::Index n = P.rows();
  for (Eigen::Index j = 0; j < n; j += T)
    for (Eigen::Index i = j; i < n; i += T) {
      const Eigen::Index h = std::min(T, n - i), w = std::min(T, n - j);
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, T, T> B =  // on the stack
          0.5 * (P.block(i, j, h, w) + P.block(j, i, w, h).transpose());
      P.block(i, j, h, w) = B;
      P.block(j, i, w, h) = B.transpose();
    }
}

bool CovarianceGuard::check(Eigen::Ref<Eigen::MatrixXd> P, [[maybe_unused]] const char* where) {
  ++checks;
  if (!admit(P, P.allFinite(), where)) return false;
  symmetrize(P);  // exact symmetry (the updates leave rounding-level asymmetry)
  if (!passesCheapPsdTest(P)) repair(P);
  return true;
}

bool CovarianceGuard::checkLower(Eigen::Ref<Eigen::MatrixXd> P, [[maybe_unused]] const char* where) {
  ++checks;
  constexpr Eigen::Index T = 32;
  const Eigen::Index n = P.rows();
  const Eigen::VectorXd d = P.diagonal();
  // One pass by tiles over the lower triangle: finite (a sum of x * 0 is 0 unless some x is NaN or inf), the
  // largest P_ij^2 - P_ii P_jj (the 2x2 principal minors), and copied into the upper triangle.
  double nonFiniteSum = (d.array() * 0).sum(), worstMinor = 0;
  for (Eigen::Index j = 0; j < n; j += T)
    for (Eigen::Index i = j; i < n; i += T) {
      const Eigen::Index h = std::min(T, n - i), w = std::min(T, n - j);
      for (Eigen::Index b = 0; b < w; ++b) {
        const Eigen::Index a0 = i == j ? b + 1 : 0;  // strictly below the diagonal
        if (a0 >= h) continue;
        const auto v = P.col(j + b).segment(i + a0, h - a0).array();
        nonFiniteSum += (v * 0).sum();
        worstMinor = std::max(worstMinor, (v.square() - d.segment(i + a0, h - a0).array() * (d(j + b) * (1 + 1e-9))).maxCoeff());
        if (i == j) P.row(j + b).segment(i + a0, h - a0) = v.matrix().transpose();
      }
      if (i != j) P.block(j, i, w, h) = P.block(i, j, h, w).transpose();
    }
  const bool finite = nonFiniteSum == 0, psd = (d.array() >= 0).all() && worstMinor <= 1e-300;
  if (!admit(P, finite, where)) return false;
  if (!psd) repair(P);
  return true;
}

bool CovarianceGuard::admit([[maybe_unused]] const Eigen::Ref<Eigen::MatrixXd>& P, bool finite, [[maybe_unused]] const char* where) {
  if (!finite) {
    ++nonFinite;
    assert(!"covariance is not finite" && where);
    return false;
  }
#ifndef NDEBUG
  if (!isSymmetricPsd(P)) std::fprintf(stderr, "covariance guard: %s left P asymmetric or indefinite\n", where);
  assert(isSymmetricPsd(P) && "covariance is not symmetric positive semidefinite");
#endif
  return true;
}

void CovarianceGuard::repair(Eigen::Ref<Eigen::MatrixXd> P) {
  ++repairs;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P);
  const Eigen::VectorXd lambda = es.eigenvalues().cwiseMax(floor);
  P = es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose();
  symmetrize(P);
}

void CovarianceGuard::report(RunLog& run) const {
  run.metrics()["covariance_checks"] = checks;
  run.metrics()["covariance_repairs"] = repairs;
  if (repairs > 0)
    run.warn("the covariance was indefinite after " + std::to_string(repairs) +
             " updates and was repaired (eigenvalues clipped)");
}

}  // namespace amr
