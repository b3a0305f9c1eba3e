// Range-scan measurement model (Thrun, Burgard, Fox, "Probabilistic Robotics", 2005, ch. 6.2 beam model,
// used here as a Gaussian about the ray-cast range as in the EKF of ch. 7.4): z_k = h_k(x) + v_k,
// h_k(x) = range of the ray from the sensor pose x (+) sensorPose along angle theta_s + alpha_k.
// Jacobian: the hit point q lies on a surface with normal n, n^T (s + r u - q) = 0, so
//   dr = -(n^T ds + r n^T u_perp dtheta) / (n^T u),  ds/dtheta = (-(s_y - y), s_x - x).
#include "amr/localization/scan_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace amr::localization {

const char* beamStatusName(BeamStatus s) {
  switch (s) {
    case BeamStatus::Used: return "used";
    case BeamStatus::Invalid: return "invalid";
    case BeamStatus::NoReturn: return "no_return";
    case BeamStatus::PredictedUnknown: return "pred_unknown";
    case BeamStatus::PredictedOutside: return "pred_outside";
    case BeamStatus::PredictedMax: return "pred_max";
    case BeamStatus::Grazing: return "grazing";
    case BeamStatus::DepthEdge: return "depth_edge";
    case BeamStatus::BehindSurface: return "behind_surface";
    case BeamStatus::Gated: return "gated";
    default: return "?";
  }
}

std::vector<int> selectBeams(const Scan& scan, const ScanModelConfig& cfg) {
  std::vector<int> idx;
  const int n = int(scan.ranges.size());
  const int step = cfg.beamStep < 1 ? 1 : cfg.beamStep;
  for (int k = 0; k < n; k += step) idx.push_back(k);
  if (cfg.maxBeams > 0 && int(idx.size()) > cfg.maxBeams) {
    std::vector<int> out;
    const double f = double(idx.size()) / cfg.maxBeams;
    for (int i = 0; i < cfg.maxBeams; ++i) out.push_back(idx[size_t(i * f)]);
    idx.swap(out);
  }
  return idx;
}

namespace {
// Beam k holds a range: finite and not shorter than minRange (whatever its validity flag says).
bool hasRange(const Scan& scan, int k, const ScanModelConfig& cfg) {
  const double z = scan.ranges[size_t(k)];
  return std::isfinite(z) && z >= cfg.minRange;
}
}  // namespace

BeamStatus measuredStatus(const Scan& scan, int k, const ScanModelConfig& cfg) {
  const double z = scan.ranges[size_t(k)];
  if (!scan.valid.empty() && !scan.valid[size_t(k)]) return BeamStatus::Invalid;
  if (!hasRange(scan, k, cfg)) return BeamStatus::Invalid;
  const auto noReturn = [&](double r) { return scan.maxRange > 0 && r >= cfg.noReturnFraction * scan.maxRange; };
  if (noReturn(z)) return BeamStatus::NoReturn;
  if (cfg.rejectDepthEdges && scan.angleIncrement != 0) {
    // On a smooth surface seen at incidence cos(i) >= minIncidence, neighbouring ranges differ by at most
    // r * dalpha * tan(i) (plus noise); a larger jump (or a neighbour without return) marks a silhouette, where a
    // tiny pose change switches the beam between two surfaces and the linearised model does not hold.
    const double c = std::clamp(cfg.minIncidence, 0.05, 1.0);
    const double tol = z * std::abs(scan.angleIncrement) * std::sqrt(1 - c * c) / c + 3 * std::sqrt(2.0 * beamVariance(z, cfg));
    for (int j : {k - 1, k + 1}) {
      if (j < 0 || j >= int(scan.ranges.size())) continue;
      if (!hasRange(scan, j, cfg) || (!scan.valid.empty() && !scan.valid[size_t(j)])) continue;
      const double zj = scan.ranges[size_t(j)];
      if (noReturn(zj) || std::abs(zj - z) > tol) return BeamStatus::DepthEdge;
    }
  }
  return BeamStatus::Used;
}

double roughnessVariance(const Scan& scan, int k, const ScanModelConfig& cfg) {
  if (k <= 0 || k + 1 >= int(scan.ranges.size())) return 0;
  for (int j : {k - 1, k + 1})  // a neighbour flagged invalid still tells where its ray ended, if it has a range
    if (!hasRange(scan, j, cfg)) return 0;
  const double z = scan.ranges[size_t(k)];
  const double d = double(scan.ranges[size_t(k - 1)]) + double(scan.ranges[size_t(k + 1)]) - 2 * z;
  return std::max(0.0, (d * d - 6 * beamVariance(z, cfg)) / 6);
}

namespace {
void sensorRay(const Pose2& x, const Scan& scan, int k, double& sx, double& sy, double& phi) {
  x.transformPoint(scan.sensorPose.x, scan.sensorPose.y, sx, sy);
  phi = x.yaw + scan.sensorPose.yaw + scan.angleStart + k * scan.angleIncrement;
}
// Beam k's ray from robot pose x, cast to the scan's maximum range.
RayHit castBeam(const RayCaster& rc, const Pose2& x, const Scan& scan, int k) {
  double sx, sy, phi;
  sensorRay(x, scan, k, sx, sy, phi);
  return rc.cast(sx, sy, phi, scan.maxRange > 0 ? scan.maxRange : 80.0);
}
double castRange(const RayCaster& rc, const Pose2& x, const Scan& scan, int k) {
  const RayHit h = castBeam(rc, x, scan, k);
  return h.result == RayResult::Hit ? h.range : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

int occludedBeams(const RayCaster& rc, const Pose2& x, const Scan& scan, const ScanModelConfig& cfg, double margin) {
  int n = 0;
  for (int k : selectBeams(scan, cfg)) {
    const BeamStatus m = measuredStatus(scan, k, cfg);
    if (m == BeamStatus::Invalid || m == BeamStatus::NoReturn) continue;
    const RayHit h = castBeam(rc, x, scan, k);
    // Every cell the ray crosses up to the endpoint and `margin` beyond is free.
    if (scan.ranges[size_t(k)] < h.range + (h.result == RayResult::Hit ? cfg.hitOffset : 0.0) - margin) ++n;
  }
  return n;
}

double beamModelLogLikelihood(const RayCaster& rc, const Pose2& x, const Scan& scan, const ScanModelConfig& cfg) {
  constexpr double zHit = 0.95, zShort = 0.1, zMax = 0.05, zRand = 0.05, sigmaHit = 0.2, lambdaShort = 0.1;
  const double maxR = scan.maxRange > 0 ? scan.maxRange : 80.0;
  double sum = 0;
  for (int k : selectBeams(scan, cfg)) {
    const BeamStatus m = measuredStatus(scan, k, cfg);
    if (m == BeamStatus::Invalid) continue;
    const double z = m == BeamStatus::NoReturn ? maxR : scan.ranges[size_t(k)];
    const RayHit h = castBeam(rc, x, scan, k);
    double p = zRand / maxR + (z >= maxR ? zMax : 0.0);
    if (h.result == RayResult::Hit || h.result == RayResult::MaxRange) {
      const double d = (z - h.range) / sigmaHit;
      p += zHit * std::exp(-0.5 * d * d) / (sigmaHit * std::sqrt(2 * kPi));
    }
    if (z < h.range) p += zShort * lambdaShort * std::exp(-lambdaShort * z) / (1 - std::exp(-lambdaShort * h.range));
    sum += std::log(p);
  }
  return sum;
}

BeamPrediction predictBeam(const RayCaster& rc, const Pose2& x, const Scan& scan, int k, const ScanModelConfig& cfg) {
  BeamPrediction p;
  double sx, sy, phi;
  sensorRay(x, scan, k, sx, sy, phi);
  const double maxR = scan.maxRange > 0 ? scan.maxRange : 80.0;
  const RayHit h = rc.cast(sx, sy, phi, maxR, true);
  p.predicted = h.range;
  switch (h.result) {
    case RayResult::Unknown: p.status = BeamStatus::PredictedUnknown; return p;
    case RayResult::OutOfMap: p.status = BeamStatus::PredictedOutside; return p;
    case RayResult::MaxRange: p.status = BeamStatus::PredictedMax; return p;
    case RayResult::Hit: break;
  }
  if (h.range <= 0) {  // sensor inside an obstacle
    p.status = BeamStatus::PredictedOutside;
    return p;
  }
  const double ux = std::cos(phi), uy = std::sin(phi);
  const double nu = h.nx * ux + h.ny * uy;
  if (std::abs(nu) < cfg.minIncidence) {
    p.status = BeamStatus::Grazing;
    return p;
  }
  const double r = h.range + cfg.hitOffset;
  p.predicted = r;
  if (cfg.numericJacobianStep > 0) {
    p.H = numericBeamJacobian(rc, x, scan, k, cfg, cfg.numericJacobianStep);
    if (!p.H.allFinite()) p.status = BeamStatus::Grazing;  // a neighbour ray misses: unstable beam
    return p;
  }
  p.H(0) = -h.nx / nu;
  p.H(1) = -h.ny / nu;
  const double nds = h.nx * (-(sy - x.y)) + h.ny * (sx - x.x);
  const double nup = h.nx * (-uy) + h.ny * ux;
  p.H(2) = -(nds + r * nup) / nu;
  return p;
}

Eigen::RowVector3d numericBeamJacobian(const RayCaster& rc, const Pose2& x, const Scan& scan, int k,
                                       const ScanModelConfig&, double h) {
  Eigen::RowVector3d J;
  for (int i = 0; i < 3; ++i) {
    Pose2 a = x, b = x;
    double* pa = i == 0 ? &a.x : (i == 1 ? &a.y : &a.yaw);
    double* pb = i == 0 ? &b.x : (i == 1 ? &b.y : &b.yaw);
    *pa += h;
    *pb -= h;
    J(i) = (castRange(rc, a, scan, k) - castRange(rc, b, scan, k)) / (2 * h);
  }
  return J;
}

}  // namespace amr::localization
