// NEES/NIS consistency tests: Bar-Shalom, Li, Kirubarajan (2001), sec. 5.4.2 (time-average NEES,
// n * avg ~ chi2(n * dim)). Quantiles from boost::math.
#include "amr/localization/consistency.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>

namespace amr::localization {

double chi2Quantile(double p, double dof) {
  if (dof <= 0) return std::numeric_limits<double>::quiet_NaN();
  boost::math::chi_squared d(dof);
  return boost::math::quantile(d, p);
}

double nees(const Pose2& truth, const Pose2& est, const Eigen::Matrix3d& P) {
  const Eigen::Vector3d e(truth.x - est.x, truth.y - est.y, wrapAngle(truth.yaw - est.yaw));
  return e.dot(P.ldlt().solve(e));
}

std::pair<double, double> averageChi2Band(size_t n, double dof, double conf) {
  if (n == 0) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double k = double(n) * dof;
  return {chi2Quantile((1 - conf) / 2, k) / double(n), chi2Quantile((1 + conf) / 2, k) / double(n)};
}

}  // namespace amr::localization
