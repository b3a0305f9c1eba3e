#include "amr/localization/odometry_calibration.hpp"

#include "amr/localization/landmark_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace amr::localization {

OdometryCalibration::OdometryCalibration(OdometryCalibrationConfig cfg) : cfg_(cfg) {
  Pkk_ = Eigen::Vector2d(cfg_.translationPriorStd * cfg_.translationPriorStd,
                         cfg_.rotationPriorStd * cfg_.rotationPriorStd).asDiagonal();
}

Pose2 scaledOdometryIncrement(const Pose2& d, const Eigen::Vector2d& k, Eigen::Matrix<double, 3, 2>* J) {
  const Pose2 turned = scaledIncrement(d, 1, k(1));  // the chord turned by (k_theta - 1) dtheta / 2
  if (J) *J << turned.x, -k(0) * turned.y * d.yaw / 2,  //
               turned.y, k(0) * turned.x * d.yaw / 2,   //
               0, d.yaw;
  return {k(0) * turned.x, k(0) * turned.y, turned.yaw};
}

Pose2 OdometryCalibration::corrected(const Pose2& d) const { return cfg_.enabled ? scaledOdometryIncrement(d, k_) : d; }

void OdometryCalibration::predict(const Pose2& xPrev, const Pose2& d, Eigen::Matrix3d& P) {
  if (!cfg_.enabled) return;
  Eigen::Matrix<double, 3, 2> J;
  const Pose2 dk = scaledOdometryIncrement(d, k_, &J);
  Eigen::Matrix3d F, Jd;  // d(x (+) dk)/dx and d(x (+) dk)/d dk
  composeJacobians(xPrev, dk, &F, &Jd);
  const Eigen::Matrix<double, 3, 2> G = Jd * J;
  const Eigen::Matrix<double, 3, 2> FC = F * C_;
  P += FC * G.transpose() + G * FC.transpose() + G * Pkk_ * G.transpose();
  P = 0.5 * (P + P.transpose());
  C_ = FC + G * Pkk_;
  const double q = cfg_.driftStd * cfg_.driftStd;
  Pkk_(0, 0) += q * std::hypot(d.x, d.y);
  Pkk_(1, 1) += q * std::abs(d.yaw);
}

void OdometryCalibration::update(const Eigen::Matrix3d& Pbar, const Eigen::Vector3d& dx, const Eigen::Matrix3d& Ppost) {
  if (!cfg_.enabled) return;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(Pbar);
  if (ldlt.info() != Eigen::Success || !dx.allFinite()) return;
  const Eigen::Matrix<double, 2, 3> J = ldlt.solve(C_).transpose();  // C^T Pbar^-1 (Pbar symmetric)
  if (!J.allFinite()) return;
  const Eigen::Matrix2d Pk = Pkk_ - J * (Pbar - Ppost) * J.transpose();
  if (!(Pk(0, 0) > 0 && Pk(1, 1) > 0 && Pk.determinant() > 0)) return;  // keep the last consistent state
  k_ += J * dx;
  k_ = k_.cwiseMax(cfg_.minScale).cwiseMin(cfg_.maxScale);
  Pkk_ = 0.5 * (Pk + Pk.transpose());
  C_ = Ppost * J.transpose();
}

}  // namespace amr::localization
