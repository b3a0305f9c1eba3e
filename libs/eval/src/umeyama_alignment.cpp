// Rigid alignment after S. Umeyama, "Least-squares estimation of transformation parameters
// between two point patterns", IEEE PAMI 13(4), 1991 (eq. 40-42 with c = 1, in 2-D): centre both
// sets, SVD of the cross-covariance, R = U S V' with S fixing a reflection, t = mu_dst - R mu_src.
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

#include "amr/eval/trajectory_metrics.hpp"

namespace amr::eval {

Pose2 umeyamaSE2(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& dst) {
  if (src.size() != dst.size() || src.empty()) throw std::invalid_argument("umeyamaSE2: need matching non-empty sets");
  Eigen::Vector2d ms = Eigen::Vector2d::Zero(), md = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < src.size(); ++i) {
    ms += src[i];
    md += dst[i];
  }
  ms /= double(src.size());
  md /= double(src.size());
  Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
  for (size_t i = 0; i < src.size(); ++i) sigma += (dst[i] - md) * (src[i] - ms).transpose();
  sigma /= double(src.size());
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(1, 1) = -1;
  const Eigen::Matrix2d R = svd.matrixU() * S * svd.matrixV().transpose();
  const Eigen::Vector2d t = md - R * ms;
  return {t.x(), t.y(), std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace amr::eval
