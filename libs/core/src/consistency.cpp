// NEES / NIS and chi-square bounds (Bar-Shalom, Li, Kirubarajan 2001, sec. 5.4.2: the average of N
// independent chi2(n) values times N is chi2(N n)). Quantiles from Boost.Math.
#include "amr/core/consistency.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace amr {

double chi2Quantile(double p, double dof) {
  if (!(dof > 0) || !(p > 0 && p < 1)) throw std::invalid_argument("chi2Quantile: need dof > 0 and 0 < p < 1");
  const auto compute = [&] { return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p); };
  // Memoised for whole dof up to 4096 and a few probabilities: the filters ask for the same quantiles at every
  // update (a scan's gate and NIS bound), and Boost's inverse incomplete gamma costs microseconds.
  constexpr double kMaxDof = 4096;
  if (dof != std::floor(dof) || dof > kMaxDof) return compute();
  thread_local std::vector<std::pair<double, std::vector<double>>> cache;  // by p: quantile by dof (NaN: not yet)
  auto it = std::find_if(cache.begin(), cache.end(), [&](const auto& c) { return c.first == p; });
  if (it == cache.end()) {
    if (cache.size() >= 8) return compute();
    cache.emplace_back(p, std::vector<double>(size_t(kMaxDof) + 1, std::numeric_limits<double>::quiet_NaN()));
    it = cache.end() - 1;
  }
  double& q = it->second[size_t(dof)];
  if (std::isnan(q)) q = compute();
  return q;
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
