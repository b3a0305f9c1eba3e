#pragma once
// Filter consistency figures: NEES / NIS and their chi-square bounds
// (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and Navigation", 2001, ch. 5.4).
#include <Eigen/Core>
#include <utility>

#include "amr/core/pose2.hpp"

namespace amr::localization {

/// Quantile of the chi-square distribution with `dof` degrees of freedom.
double chi2Quantile(double p, double dof);
/// NEES of an estimate against the truth: e^T P^-1 e, e = truth - estimate (yaw wrapped).
double nees(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& P);
/// Two-sided `conf` band of the average over n steps of a chi-square(dof) statistic:
/// [chi2^-1((1-conf)/2, n dof) / n, chi2^-1((1+conf)/2, n dof) / n].
std::pair<double, double> averageChi2Band(size_t n, double dof, double conf = 0.95);

}  // namespace amr::localization
