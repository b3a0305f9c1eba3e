#pragma once
// Adaptive process noise: the adaptive fading factor of Xia, Rao, Ying, Shen, "Adaptive fading Kalman filter
// with an application", Automatica 30(8), 1994. The motion noise is scaled by the running mean of NIS / dof of
// the measurement updates (an exponential mean over about `memory` updates), clamped to [minScale, maxScale], so
// that the innovations match what the filter predicts (Xia's factor is >= 1: minScale = 1 only ever inflates the
// noise). Used by EKF localization and EKF-SLAM with known ids, and, fed with `correctionNis`, by EKF localization
// with scans.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "amr/core/consistency.hpp"

namespace amr::localization {

class AdaptiveMotionNoise {
 public:
  AdaptiveMotionNoise(double memory, double minScale, double maxScale)
      : memory_(memory), min_(minScale), max_(maxScale) {}
  /// Feeds one update (its NIS and degrees of freedom; ignored when dof <= 0 or NIS is not finite) and returns
  /// the scale of the motion noise.
  double update(double nis, int dof) {
    if (dof > 0 && std::isfinite(nis)) ratio_ += (nis / dof - ratio_) / memory_;
    return scale();
  }
  double scale() const { return std::clamp(ratio_, min_, max_); }
  void reset() { ratio_ = 1; }

 private:
  double memory_, min_, max_;
  double ratio_ = 1;  // running mean of NIS / dof
};

/// Covariance matching on the state correction (Mohamed & Schwarz, "Adaptive Kalman filtering for INS/GPS",
/// J. Geodesy 73, 1999): an update moves the estimate by d = x+ - x- (poseError), whose covariance is K S K^T = P- - P+ when
/// the filter is consistent, so d^T (P- - P+)^-1 d has mean 3 (dof). Fed to AdaptiveMotionNoise it scales the
/// motion noise to the corrections the updates make. It matches the sum of the prior's and the measurement's
/// covariance to the data: where the measurement's is small against the prior's (a scan of many beams), d is
/// about the odometry's error over the step and the fit is the motion noise's; where an overstated measurement
/// covariance is not small, the fitted motion noise comes out too small. NaN when P- - P+ is not positive definite.
/// (Unlike poseNees, which throws, an indefinite P- - P+ is an ordinary outcome here: a direction the update did
/// not observe.)
inline double correctionNis(const Pose2& posterior, const Pose2& prior, const Eigen::Matrix3d& Pprior,
                            const Eigen::Matrix3d& Ppost) {
  const Eigen::LLT<Eigen::Matrix3d> llt(Pprior - Ppost);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d d = poseError(posterior, prior);
  return d.dot(llt.solve(d));
}

}  // namespace amr::localization
