#pragma once
// Adaptive process noise: the adaptive fading factor of Xia, Rao, Ying, Shen, "Adaptive fading Kalman filter
// with an application", Automatica 30(8), 1994. The motion noise is scaled by the running mean of NIS / dof of
// the measurement updates (an exponential mean over about `memory` updates), clamped to [minScale, maxScale], so
// that the innovations match what the filter predicts (Xia's factor is >= 1: minScale = 1 only ever inflates the
// noise). Used by EKF localization and EKF-SLAM with known ids.
#include <algorithm>
#include <cmath>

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

}  // namespace amr::localization
