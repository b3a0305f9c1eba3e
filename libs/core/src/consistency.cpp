// NEES / NIS and chi-square bounds (Bar-Shalom, Li, Kirubarajan 2001, sec. 5.4.2: the average of N
// independent chi2(n) values times N is chi2(N n)). Quantiles from Boost.Math.
#include "amr/core/consistency.hpp"

#include <Eigen/Cholesky>
#include <boost/math/distributions/chi_squared.hpp>
#include <stdexcept>

namespace amr {

double chi2Quantile(double p, double dof) {
  if (!(dof > 0) || !(p > 0 && p < 1)) throw std::invalid_argument("chi2Quantile: need dof > 0 and 0 < p < 1");
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

std::pair<double, double> chi2Interval(double dof, double alpha) {
  return {chi2Quantile(alpha / 2, dof), chi2Quantile(1 - alpha / 2, dof)};
}

std::pair<double, double> averageNeesBand(double dof, size_t samples, double alpha) {
  if (samples == 0) throw std::invalid_argument("averageNeesBand: need samples > 0");
  const double n = double(samples);
  return {chi2Quantile(alpha / 2, n * dof) / n, chi2Quantile(1 - alpha / 2, n * dof) / n};
}

double nees(const Eigen::VectorXd& e, const Eigen::MatrixXd& P) {
  if (P.rows() != e.size() || P.cols() != e.size()) throw std::invalid_argument("nees: size mismatch");
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("nees: covariance not positive definite");
  return e.dot(llt.solve(e));
}

double poseNees(const Pose2& est, const Pose2& truth, const Eigen::Matrix3d& P) {
  return nees(poseError(est, truth), P);
}

ConsistencySummary summarizeConsistency(const std::vector<double>& values, double dof, double alpha) {
  ConsistencySummary s;
  s.samples = values.size();
  if (values.empty()) return s;
  const auto [lo, hi] = chi2Interval(dof, alpha);
  size_t inside = 0;
  for (double v : values) {
    s.meanValue += v;
    inside += (v >= lo && v <= hi);
  }
  s.meanValue /= double(values.size());
  std::tie(s.bandLo, s.bandHi) = averageNeesBand(dof, values.size(), alpha);
  s.averageInside = s.meanValue >= s.bandLo && s.meanValue <= s.bandHi;
  s.fractionInside = double(inside) / double(values.size());
  return s;
}

}  // namespace amr
