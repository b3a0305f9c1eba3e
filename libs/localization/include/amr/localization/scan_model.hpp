#pragma once
// Range-scan measurement model against an occupancy grid: predicted ranges by ray casting from the
// predicted sensor pose, analytic Jacobians of each range with respect to the robot pose (x, y, theta)
// through the surface normal at the hit, and per-beam gating.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "amr/core/pose2.hpp"
#include "amr/maps/ray_casting.hpp"

namespace amr::localization {

using maps::RayCaster;  // ray casting lives in amr::maps (shared with the simulator)
using maps::RayHit;
using maps::RayResult;


/// A planar scan: beam k at angle angleStart + k * angleIncrement in the sensor frame.
struct Scan {
  double t = 0;
  Pose2 sensorPose;  ///< sensor on the robot
  double angleStart = 0, angleIncrement = 0;
  double maxRange = 0;
  std::vector<float> ranges;
  std::vector<uint8_t> valid;  ///< optional per-beam validity (empty = all valid)
  double rangeStd = 0;         ///< the sensor's declared range sigma (m; 0 = not given)
};

/// How a beam is compared with the map: its endpoint's signed distance to the nearest surface on a smooth
/// (bicubic) field (likelihood_field.hpp), or its range against the range ray-cast from the pose.
enum class ScanMeasurement : uint8_t { LikelihoodField, RayCast };

enum class ScanInformationModel : uint8_t { FieldStd, Residuals };

struct ScanModelConfig {
  ScanMeasurement model = ScanMeasurement::RayCast;
  double fieldStd = 0.05;     ///< likelihood field: sigma of an endpoint's distance to the surface (m)
  bool learnFieldBias = false; ///< likelihood field: learn the endpoints' offset from the zero level (-1.5 to +0.5 cells)
  /// Likelihood field, with learnFieldBias: also learn a range bias (the ranges' excess over the distance to the
  /// surface, within +-1 cell), told apart from the surfaces' offset by the beams' incidence (see EkfLocalizer).
  bool learnRangeBias = false;
  bool rejectBehindSurface = true;  ///< likelihood field: reject endpoints whose ray crossed an obstacle (BehindSurface)
  /// Likelihood field: what a scan's beams say about the pose. FieldStd: every beam independent with sigma
  /// fieldStd. Residuals: the scan's own residuals (independent part) and one offset per surface, repeated by every
  /// scan of it (sigma mapErrorStd, or learnt), fused by split covariance intersection.
  ScanInformationModel scanInformation = ScanInformationModel::FieldStd;
  double mapErrorStd = -1;         ///< m: sigma of a surface's position in the map (< 0: learnt from the runs of
                                   ///< beams on one surface, what persists of their offsets from scan to scan,
                                   ///< starting at cell size / sqrt(12))
  double residualStdFloor = 0.002;  ///< m: Residuals' per-beam residual sigma is at least this
  int beamStep = 1;           ///< use every beamStep-th beam
  int maxBeams = 0;           ///< then at most this many, evenly spread (0 = no cap)
  double rangeStd = 0.05;     ///< sigma of one range (m)
  double rangeStdRel = 0.0;   ///< plus this fraction of the range
  double gateProb = 0.99;     ///< per-beam chi-square (1 dof) gate on the innovation
  double minIncidence = 0.2;  ///< |cos| of the angle between ray and surface normal
  double noReturnFraction = 0.99;  ///< ranges >= this * maxRange carry no return
  double minRange = 0.02;     ///< shorter measured ranges are invalid
  bool rejectDepthEdges = true;  ///< reject beams at a depth discontinuity of the measured scan (see DepthEdge)
  bool roughness = true;      ///< add the measured roughness at each beam to its variance (roughnessVariance)
  int iterations = 4;         ///< iterated EKF (Gauss-Newton) iterations
  int minBeams = 8;           ///< fewer usable beams: skip the update
  double numericJacobianStep = 0.0;  ///< > 0: central differences of the ray cast with this step (m, rad)
                                     ///< instead of the normal-based Jacobian (robust on noisy maps from scans)
  int yawSearch = 0;           ///< > 0: before iterating, try the prior yaw +- 1..yawSearch sigmas and start from the
                               ///< lowest MAP cost (widens the basin when odometry's heading error is large)
  bool positionSearch = false; ///< the same multi-start also along x and y (+- 1..yawSearch sigmas)
  int searchBeamStride = 1;    ///< the multi-start scores its candidates on every searchBeamStride-th beam (the
                               ///< chosen start is then costed on all)
  double convergence = 1e-5;   ///< IEKF: stop when an iterate moves less than this (m, rad; Euclidean norm)
  double searchInlierFraction = 1.01;  ///< the multi-start runs only when fewer predicted beams than this fraction
                                       ///< fall inside the gate at the prior (> 1: always)
  double hitOffset = 0.0;     ///< m added to a predicted hit (maps built from scans put the surface inside the
                              ///< first occupied cell, not on its face: about half a cell)
};

enum class BeamStatus : uint8_t {
  Used = 0,
  Invalid,           ///< NaN, negative, too short, or flagged invalid in the scan
  NoReturn,          ///< measured at max range
  PredictedUnknown,  ///< predicted ray enters an unknown cell
  PredictedOutside,  ///< predicted ray leaves the map (or the sensor is outside / in an obstacle)
  PredictedMax,      ///< predicted ray meets nothing within range
  Grazing,           ///< ray nearly parallel to the surface
  DepthEdge,         ///< a neighbouring measured beam jumps by more than a surface seen at the grazing limit
                     ///< allows: the beam lies on an object's silhouette, where the range is not differentiable
  BehindSurface,     ///< likelihood field: the endpoint lies behind a surface seen from the sensor (the field rises
                     ///< along the ray and one cell back along it is inside an obstacle: the ray crossed it)
  Gated,             ///< innovation fails the chi-square gate
  kCount
};
const char* beamStatusName(BeamStatus s);

/// One beam's prediction at robot pose `x`: predicted range and dr/d(x, y, theta).
struct BeamPrediction {
  BeamStatus status = BeamStatus::Used;  ///< Used = usable (gate not yet applied)
  double predicted = 0;
  Eigen::RowVector3d H = Eigen::RowVector3d::Zero();
};

/// Beam indices used after decimation.
std::vector<int> selectBeams(const Scan& scan, const ScanModelConfig& cfg);
/// True if beam k's measured range is usable (finite, in (minRange, noReturn * maxRange), flagged valid).
BeamStatus measuredStatus(const Scan& scan, int k, const ScanModelConfig& cfg);
/// Predicted range of beam k from robot pose x, with its Jacobian (analytic, via the normal at the hit).
BeamPrediction predictBeam(const RayCaster& rc, const Pose2& x, const Scan& scan, int k, const ScanModelConfig& cfg);
/// Of the beams `selectBeams` keeps that hold a measurement, those that end in free space more than `margin` m in
/// front of the first cell on their ray from pose x that the map does not know to be free: returns from an object
/// the map does not have (a person, a door moved), which the beam model's "short" component explains
/// (Probabilistic Robotics 6.3.1, p_short), not a pose error.
int occludedBeams(const RayCaster& rc, const Pose2& x, const Scan& scan, const ScanModelConfig& cfg, double margin);
/// The log-likelihood of the scan at pose x under the beam model (Probabilistic Robotics 6.3, Table 6.1): each
/// beam's range a mixture of a hit (Gaussian around the ray-cast range), a short return (exponential, an object the
/// map does not have), a max-range reading and a uniform one, with ROS AMCL's default weights (0.95 / 0.1 / 0.05 /
/// 0.05, sigma_hit 0.2 m, lambda_short 0.1 / m). Unlike the likelihood field it charges a beam that passes through a
/// mapped surface, so it can tell a pose that a crowd has made look poor from one that is wrong.
double beamModelLogLikelihood(const RayCaster& rc, const Pose2& x, const Scan& scan, const ScanModelConfig& cfg);
/// The same by central finite differences of the ray cast (for tests).
Eigen::RowVector3d numericBeamJacobian(const RayCaster& rc, const Pose2& x, const Scan& scan, int k,
                                       const ScanModelConfig& cfg, double h = 1e-3);
/// Variance of beam k beyond the sensor noise, from the measured scan itself: the second difference
/// d = z[k-1] + z[k+1] - 2 z[k] has variance 6 sigma^2 for independent beams on a surface that is straight at the
/// scale of the beam spacing; what exceeds it, max(0, d^2 - 6 sigma^2) / 6, is the surface's roughness there
/// (rasterised staircases, clutter, specks). The ray-cast range is a rough function of the pose at such beams and
/// the linearised model overstates what they say, so their R grows by that amount (0 at the scan's ends or next
/// to a beam without a range).
double roughnessVariance(const Scan& scan, int k, const ScanModelConfig& cfg);
/// sigma^2 of beam with range r.
inline double beamVariance(double r, const ScanModelConfig& cfg) {
  const double s = cfg.rangeStd + cfg.rangeStdRel * r;
  return s * s;
}

}  // namespace amr::localization
