#pragma once
// Numerical guard for filter covariances: after an update P must be finite, symmetric and positive
// semidefinite. Debug builds check it fully (eigenvalues) and stop at the first violation (assert); release
// builds symmetrise P, test the O(n^2) necessary conditions (diagonal >= 0, 2x2 principal minors >= 0) and,
// where they fail, repair P by clipping its eigenvalues to a floor (the nearest PSD matrix in the Frobenius
// norm, Higham 1988), counting the repair so the app can report it in run.json.
#include <Eigen/Core>
#include <string>

namespace amr {

class RunLog;

struct CovarianceGuard {
  long checks = 0;
  long repairs = 0;     ///< asymmetric or indefinite matrices repaired
  long nonFinite = 0;   ///< matrices with NaN/inf entries (not repairable: the caller must reject the update)
  double floor = 1e-12; ///< smallest eigenvalue kept after a repair

  /// Checks (and in release repairs) P in place. Returns false when P is not finite: the state must not
  /// take such an update. `where` names the update in the debug assertion message.
  bool check(Eigen::Ref<Eigen::MatrixXd> P, const char* where);
  /// As check() for an update that wrote only the lower triangle of P: the upper one is mirrored from it (exact
  /// symmetry without averaging) in the same pass over P that tests it.
  bool checkLower(Eigen::Ref<Eigen::MatrixXd> P, const char* where);
  /// run.json metrics covariance_checks / covariance_repairs, and a warning when a repair happened.
  void report(RunLog& run) const;

 private:
  /// false (counted) when P is not finite; in debug builds asserts P symmetric PSD.
  bool admit(const Eigen::Ref<Eigen::MatrixXd>& P, bool finite, const char* where);
  void repair(Eigen::Ref<Eigen::MatrixXd> P);  ///< eigenvalues clipped to floor, counted
};

/// P = (P + P^T) / 2 in place, by 32 x 32 tiles (a column-major transpose walk is cache-hostile for large n).
void symmetrize(Eigen::Ref<Eigen::MatrixXd> P);

/// True when P is finite, symmetric to a relative `tol` and its smallest eigenvalue >= -tol * max|P|.
bool isSymmetricPsd(const Eigen::MatrixXd& P, double tol = 1e-9);

}  // namespace amr
