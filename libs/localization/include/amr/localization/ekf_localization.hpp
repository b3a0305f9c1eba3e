#pragma once
// EKF localization on a known map: unicycle prediction from odometry, iterated (Gauss-Newton) update
// from range scans ray-cast on an occupancy grid (information form, O(beams)), and update from
// range-bearing landmarks with known or estimated correspondences; NIS-based divergence watch.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "amr/core/covariance_guard.hpp"
#include "amr/core/pose2.hpp"
#include "amr/localization/data_association.hpp"
#include "amr/localization/landmark_model.hpp"
#include "amr/localization/likelihood_field.hpp"
#include "amr/localization/odometry_calibration.hpp"
#include "amr/maps/ray_casting.hpp"
#include "amr/localization/scan_model.hpp"
#include "amr/localization/unicycle.hpp"

namespace amr::localization {

struct LandmarkModelConfig {
  double rangeStd = 0.1;                ///< sigma of a range (m), used when the observation carries none
  double bearingStdDeg = 2.0;           ///< sigma of a bearing (deg)
  bool useObservationNoise = true;      ///< prefer the noise stored in the observation (its sigmas when > 0, or
                                        ///< each measurement's own covariance)
  Association association = Association::Known;
  double gateProb = 0.99;
  int iterations = 2;                   ///< iterated EKF iterations
  /// Range sigma grows with the range: sigma_r^2 = rangeStd^2 + (rangeStdRel r)^2. Ranges from the apparent
  /// size of a target (cameras, MRCLAM's barcodes) degrade with distance, and one 2-D point stands for a
  /// landmark of some extent; 10 % keeps a far range from outweighing its bearing. 0: the declared sigma only.
  double rangeStdRel = 0.1;
};

struct EkfConfig {
  Integration integration = Integration::Exact;
  MotionNoise motion;
  ScanModelConfig scan;
  LandmarkModelConfig landmarks;
  OdometryCalibrationConfig odometryCalibration;  ///< scales of the odometry increments, learnt online
  double nisBoundProb = 0.99;  ///< divergence watch: NIS above chi2_dof(p) ...
  int divergenceSteps = 10;    ///< ... for this many consecutive updates
};

struct UpdateStats {
  bool applied = false;
  int used = 0, rejected = 0;
  std::array<int, size_t(BeamStatus::kCount)> byStatus{};  ///< scans: beams per status
  double nis = std::numeric_limits<double>::quiet_NaN();   ///< at the prior, over the used measurements
  int dof = 0;
  int iterations = 0;
  bool nisAboveBound = false;
  bool startedAtExtra = false;  ///< the iteration started from updateScan's extraStart
  /// Scans: the fit's cost without its prior term (the sum of min(e^2 / R, gate) over the predicted beams at the
  /// iteration's end, a beam behind a surface charged its depth behind the near face as e; NaN if none) and the
  /// beams of the last iteration plus those behind a surface; fitCost / fitBeams is how poorly the scan fits where
  /// the iteration stopped.
  double fitCost = std::numeric_limits<double>::quiet_NaN();
  int fitBeams = 0;
};

class EkfLocalizer {
 public:
  explicit EkfLocalizer(EkfConfig cfg, const RayCaster* caster = nullptr, const LandmarkMap* landmarks = nullptr);

  void reset(const Pose2& x, const Eigen::Matrix3d& P);
  const Pose2& pose() const { return x_; }
  const Eigen::Matrix3d& covariance() const { return P_; }
  /// The part of the covariance due to the map's own errors, which every scan of the same surfaces repeats
  /// (ScanModelConfig::mapErrorStd); fused by split covariance intersection.
  const Eigen::Matrix3d& correlatedCovariance() const { return Pdep_; }
  const EkfConfig& config() const { return cfg_; }
  /// The smooth field the LikelihoodField scan model uses (with or instead of the ray caster).
  void setLikelihoodField(const LikelihoodField* field) { lf_ = field; }
  double fieldBias() const { return fieldBias_; }
  /// The learnt range bias (m; the measured ranges' excess, ScanModelConfig::learnRangeBias).
  double rangeBias() const { return rangeBias_; }
  /// The learnt sigma of the surfaces' offsets in the map that persist from scan to scan (ScanModelConfig::mapErrorStd
  /// < 0; NaN before any scan).
  double mapErrorStd() const { return mapVar_ >= 0 ? std::sqrt(std::min(persistVar_, mapVar_)) : std::nan(""); }
  bool hasMap() const { return rc_ != nullptr || lf_ != nullptr; }
  bool hasLandmarks() const { return lm_ != nullptr; }

  /// Prediction by an odometry increment (robot frame at the previous step), corrected by the learnt scales
  /// (amr/localization/odometry_calibration.hpp). With `incrementCov` (the increment's covariance in the robot
  /// frame, as a rawlog stores it) that is the step's motion noise, instead of the configured MotionNoise; the
  /// mean still follows the configured integration.
  void predictOdometry(const Pose2& delta, const Eigen::Matrix3d* incrementCov = nullptr);
  /// Prediction by a control (not corrected by the odometry scales).
  void predict(const UnicycleControl& u);
  /// The odometry scales (k_s, k_theta) and their covariance.
  const OdometryCalibration& odometryCalibration() const { return calib_; }

  /// Scan update; beams failing the gates are rejected and counted, never applied. `extraStart` (e.g. a
  /// correlative search's match over a wide prior) joins the multi-start's candidates: the iteration starts from
  /// whichever has the lowest MAP cost (prior term included); with `onlyExtraStart`, from extraStart alone.
  UpdateStats updateScan(const Scan& scan, const Pose2* extraStart = nullptr, bool onlyExtraStart = false);
  /// Landmark update with the configured association; `sensorStd` (range, bearing) overrides when > 0.
  UpdateStats updateLandmarks(const std::vector<RangeBearingObs>& obs, const Pose2& sensorPose,
                              double rangeStd = 0, double bearingStd = 0, std::vector<int>* association = nullptr);

  /// Divergence watch: true once the NIS has been above its bound for divergenceSteps consecutive updates
  /// (cleared when it comes back inside).
  bool diverging() const { return aboveCount_ >= cfg_.divergenceSteps; }
  int nisAboveCount() const { return aboveCount_; }
  /// The covariance checks after each measurement update (amr/core/covariance_guard.hpp).
  const CovarianceGuard& covarianceGuard() const { return guard_; }
  const RayCaster* rayCaster() const { return rc_; }
  /// Scales every term of the motion noise (the alphas and the floors, or an increment's own covariance).
  void setMotionNoiseScale(double s) { motionScale_ = s; }
  double motionNoiseScale() const { return motionScale_; }

 private:
  void watch(UpdateStats& s);
  bool adoptPosterior(const Pose2& xi, const Eigen::Matrix3d& A, const Eigen::Matrix3d* PdepPost = nullptr);
  EkfConfig cfg_;
  const RayCaster* rc_;
  const LandmarkMap* lm_;
  const LikelihoodField* lf_ = nullptr;
  double fieldBias_ = 0;  // learnt field value of a surface endpoint (m)
  double rangeBias_ = 0;  // learnt excess of the measured ranges (m), taken off before the endpoints are placed
  Eigen::Matrix2d rbA_ = Eigen::Matrix2d::Zero();  // range bias: normal equations (forgetting) of (b, d)
  Eigen::Vector2d rbY_ = Eigen::Vector2d::Zero();
  double mapVar_ = -1;    // learnt variance of a surface's offset in the map (m^2; < 0: not yet, cell^2 / 12)
  // The part of mapVar_ that the next scan repeats (its surfaces' offsets persist: the map's own errors), learnt
  // from the offsets of the same surfaces in consecutive scans (< 0: not yet, all of mapVar_).
  double persistVar_ = -1;
  // The runs of beams on one surface that a scan keeps for the next (ScanInformation's persistent offsets): mean
  // endpoint, sorted by its block of 2 x 2 cells; and that scan's mean residual.
  struct SurfaceRun {
    int64_t block;       // column of blocks in the high 32 bits, row (offset to be unsigned) in the low
    float x, y, offset;  // mean endpoint, mean residual (not centred)
    int beams;
  };
  std::vector<SurfaceRun> keptRuns_, runsScratch_;
  double keptMean_ = 0;
  int pairings_ = 0;  // scans that paired their runs
  int runPhase_ = 0;  // 0: this scan keeps its runs, 1: it pairs its runs with the kept ones, 2-3: neither
  Pose2 x_;
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d Pdep_ = Eigen::Matrix3d::Zero();  // the part of P_ from the map's errors (correlated from scan to scan)
  int aboveCount_ = 0;
  CovarianceGuard guard_;
  double motionScale_ = 1;  // setMotionNoiseScale
  OdometryCalibration calib_;
  MotionNoise scaledMotion() const;
};

}  // namespace amr::localization
