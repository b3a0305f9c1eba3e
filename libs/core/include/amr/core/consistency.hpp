#pragma once
// Filter consistency checks (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking
// and Navigation", 2001, sec. 5.4): NEES e' P^-1 e of the state error, NIS nu' S^-1 nu of the
// innovation, and their chi-square acceptance bounds. Used by the filters (gates, divergence watch) and by eval.
#include <Eigen/Core>
#include <utility>
#include <vector>

#include "amr/core/pose2.hpp"

namespace amr {

/// The p-quantile of the chi-square distribution with `dof` degrees of freedom (dof > 0, 0 < p < 1).
double chi2Quantile(double p, double dof);

/// Two-sided (1 - alpha) interval [lo, hi] of a chi-square(dof) variable (one run, one step).
std::pair<double, double> chi2Interval(double dof, double alpha = 0.05);

/// Bounds of the average NEES (or NIS) over `samples` independent values of dimension `dof`:
/// [chi2(alpha/2, samples*dof), chi2(1-alpha/2, samples*dof)] / samples. Use samples = N runs for the
/// per-step ensemble average, or N runs * T steps for the time-and-ensemble average.
std::pair<double, double> averageNeesBand(double dof, size_t samples, double alpha = 0.05);

/// e' P^-1 e for any dimension (P symmetric positive definite; throws std::invalid_argument otherwise).
double nees(const Eigen::VectorXd& error, const Eigen::MatrixXd& covariance);
/// NIS is the same quadratic form on an innovation and its covariance S.
inline double nis(const Eigen::VectorXd& innovation, const Eigen::MatrixXd& S) { return nees(innovation, S); }

/// a - b as x, y and the wrapped yaw difference (the error of a planar pose, or a filter's correction).
inline Eigen::Vector3d poseError(const Pose2& a, const Pose2& b) {
  return {a.x - b.x, a.y - b.y, wrapAngle(a.yaw - b.yaw)};
}

/// NEES of a planar pose estimate (error x, y, wrapped yaw) with its 3x3 covariance.
double poseNees(const Pose2& estimate, const Pose2& truth, const Eigen::Matrix3d& covariance);

struct ConsistencySummary {
  double meanValue = 0;            ///< average over the samples
  double bandLo = 0, bandHi = 0;   ///< averageNeesBand for that average
  bool averageInside = false;
  double fractionInside = 0;       ///< share of single values inside chi2Interval(dof, alpha)
  size_t samples = 0;
};
/// Summary of a series of NEES (or NIS) values, each of dimension `dof`.
ConsistencySummary summarizeConsistency(const std::vector<double>& values, double dof, double alpha = 0.05);

}  // namespace amr
