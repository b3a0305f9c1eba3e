// Rigid and similarity alignment after S. Umeyama, "Least-squares estimation of transformation parameters
// between two point patterns", IEEE PAMI 13(4), 1991 (eq. 40-42 in 2-D): centre both sets, SVD of the
// cross-covariance, R = U S V' with S fixing a reflection, c = tr(D S) / sigma_src^2 (1 for the rigid one),
// t = mu_dst - c R mu_src.
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

#include "amr/eval/trajectory_metrics.hpp"

namespace amr::eval {

namespace {
// Umeyama's solution with (withScale) or without the scale c (eq. 42: c = tr(D S) / sigma_src^2).
Similarity2 umeyama(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& dst, bool withScale) {
  if (src.size() != dst.size() || src.empty()) throw std::invalid_argument("umeyama: need matching non-empty sets");
  Eigen::Vector2d ms = Eigen::Vector2d::Zero(), md = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < src.size(); ++i) {
    ms += src[i];
    md += dst[i];
  }
  ms /= double(src.size());
  md /= double(src.size());
  Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
  double varSrc = 0;
  for (size_t i = 0; i < src.size(); ++i) {
    sigma += (dst[i] - md) * (src[i] - ms).transpose();
    varSrc += (src[i] - ms).squaredNorm();
  }
  sigma /= double(src.size());
  varSrc /= double(src.size());
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(1, 1) = -1;
  const Eigen::Matrix2d R = svd.matrixU() * S * svd.matrixV().transpose();
  const double c = withScale && varSrc > 0 ? svd.singularValues().dot(S.diagonal()) / varSrc : 1.0;
  const Eigen::Vector2d t = md - c * R * ms;
  return {{t.x(), t.y(), std::atan2(R(1, 0), R(0, 0))}, c};
}
}  // namespace

Pose2 umeyamaSE2(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& dst) {
  return umeyama(src, dst, false).rigid;
}

Similarity2 umeyamaSim2(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& dst) {
  return umeyama(src, dst, true);
}

Eigen::Vector2d Similarity2::apply(double x, double y) const {
  double ox, oy;
  rigid.transformPoint(scale * x, scale * y, ox, oy);
  return {ox, oy};
}

}  // namespace amr::eval
