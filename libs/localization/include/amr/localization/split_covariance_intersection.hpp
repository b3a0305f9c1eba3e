#pragma once
// Split covariance intersection (Julier & Uhlmann, "General decentralized data fusion with covariance
// intersection", Handbook of Multisensor Data Fusion, 2001, ch. 12; Li & Nashashibi, "Cooperative multi-vehicle
// localization using split covariance intersection filter", IEEE ITS Magazine 2013): two estimates whose errors
// have an independent part and a part correlated in an unknown way fuse consistently when the correlated parts
// are inflated by 1 / w and 1 / (1 - w), w chosen to minimise the fused covariance's determinant. Here the first
// estimate is the EKF's prior, the second a scan's pose information, the correlated part the error the map itself
// puts into every scan that sees the same surfaces.
#include <Eigen/Core>

namespace amr::localization {

/// The scan's side, at a linearisation point x: G = sum H_i^T H_i over its beams (H_i the endpoint's field
/// gradient row), the variances of the score sum sum H_i^T e_i split into its independent part (from the residuals
/// e_i themselves) and its correlated part (the map's), and that score sum. The scan-only estimate is
/// x + G^-1 score with covariance G^-1 (Bind + Bdep) G^-1, written here without G^-1 (G may be near singular in a
/// corridor).
struct ScanInformation {
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d Bind = Eigen::Matrix3d::Zero(), Bdep = Eigen::Matrix3d::Zero();
  Eigen::Vector3d score = Eigen::Vector3d::Zero();
};

struct SplitFusion {
  bool ok = false;
  Eigen::Vector3d dx = Eigen::Vector3d::Zero();  ///< the fused estimate's offset from x
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();     ///< its covariance
  Eigen::Matrix3d Pdep = Eigen::Matrix3d::Zero();  ///< the correlated part of P
};

/// Fuses the prior (covariance Pind + Pdep, mean x + dPrior) with the scan's information at x.
SplitFusion splitCovarianceIntersection(const Eigen::Matrix3d& Pind, const Eigen::Matrix3d& Pdep,
                                        const Eigen::Vector3d& dPrior, const ScanInformation& scan);

}  // namespace amr::localization
