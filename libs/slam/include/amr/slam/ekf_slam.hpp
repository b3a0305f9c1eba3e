#pragma once
// Landmark EKF-SLAM: the state is the robot (pose x, y, theta for the unicycle with odometry, or position
// x, y for the omnidirectional point robot) followed by the 2-D landmark positions, with their full joint
// covariance. Range-bearing observations from a sensor mounted on the robot; data association by known ids,
// Mahalanobis-gated nearest neighbour or JCBB (amr/localization/data_association.hpp), with a new-landmark
// hypothesis and predicted visibility from the sensor's field of view and range.
#include <Eigen/Core>
#include <limits>
#include <unordered_map>
#include <vector>

#include "amr/core/covariance_guard.hpp"
#include "amr/core/pose2.hpp"
#include "amr/localization/adaptive_motion_noise.hpp"
#include "amr/localization/data_association.hpp"
#include "amr/localization/landmark_model.hpp"
#include "amr/localization/odometry_calibration.hpp"
#include "amr/localization/unicycle.hpp"

namespace amr::slam {

using localization::Association;
using localization::RangeBearingObs;

enum class RobotModel { Unicycle, Point };
RobotModel parseRobotModel(const std::string& s);  ///< "unicycle" | "point"; BadInput otherwise
const char* robotModelName(RobotModel m);

struct EkfSlamConfig {
  RobotModel robot = RobotModel::Unicycle;
  /// Motion noise when the odometry increment carries no covariance (or useOdometryCovariance is off).
  localization::MotionNoise motion;
  bool useOdometryCovariance = true;
  /// A step without odometry: zero motion with this noise (sigmas per step, as MRPT's stdXY_no_odo).
  double noOdometryStdXY = 0.1, noOdometryStdYawDeg = 2.0;
  /// Observation noise when the observation carries none (or useObservationNoise is off).
  double rangeStd = 0.1, bearingStdDeg = 2.0;
  /// Range sigma growing with the range, sigma_r^2 = rangeStd^2 + (rangeStdRel r)^2, as amr-localize's
  /// LandmarkModelConfig::rangeStdRel (not applied to a measurement's own covariance).
  double rangeStdRel = 0;
  bool useObservationNoise = true;
  Association association = Association::Known;
  /// Gate chi2_2(1 - 1e-7) = 32.2, new landmark beyond chi2_2(1 - 1e-9) = 41.4, JCBB limits (newLandmarks is
  /// forced on). The gates are wider than localization's 0.99: EKF-SLAM grows over-confident over a long loop and
  /// on real data (mean NEES 19-85 with 3 dof on MRCLAM with known ids), and a re-observation missed by a narrow
  /// gate becomes a duplicate landmark.
  localization::AssociationOptions da{0.9999999, true, 0.999999999};
  /// Known ids: with knownGateProb > 0 each pairing has to pass chi2_2(knownGateProb). Off by default, as in
  /// MRPT's kf-slam: on MRCLAM a gate makes a robot whose estimate drifted in a stretch without landmarks reject
  /// every re-observation and never recover.
  double knownGateProb = 0;
  /// Predicted visibility: a landmark is a candidate when its predicted range is within the sensor's range and
  /// its bearing within the field of view, each widened by this many predicted sigmas.
  double visibilitySigmas = 3.0;
  /// Sensor range and field of view when the observation carries none (0: unlimited / all around).
  double maxRange = 0, fieldOfView = 0;
  double minRange = 1e-3;  ///< observations closer than this are rejected (the bearing is undefined)
  /// Covariance update: false, P -= L L^T (rank 2 per observation, the Joseph form at the optimal gain); true,
  /// the Joseph form for any gain, P -= K M^T + M K^T (rank 4, twice the cost). Equal to rounding (1e-13 m on
  /// MRPT's logs); either way P is mirrored and checked PSD after each reading (CovarianceGuard::checkLower).
  bool josephUpdate = false;
  /// Robust update (Huber weights): an innovation component beyond this many predicted sigmas has its measurement
  /// variance scaled by |r| / c (0 = off); with iterations > 1 the weights are re-taken at each iterate from the
  /// residual against the measurement sigma (IRLS). 1.345 is Huber's constant (95 % efficiency on Gaussian noise);
  /// it bounds the pull of the bearing outliers and range biases of real data (MRCLAM) where known ids fuse every
  /// reading.
  double huberThreshold = 1.345;
  /// Iterated EKF (Bell & Cathey 1993): each observation is relinearised this many times in all (1 = the plain
  /// EKF), by Gauss-Newton on the robot and the landmark it involves (their 5 x 5 prior block), before the one
  /// O(n) gain and O(n^2) covariance update at the last linearisation point.
  int iterations = 2;
  /// Adaptive motion noise with known ids (amr/localization/adaptive_motion_noise.hpp): the motion noise is
  /// scaled by the running mean NIS / dof of the readings' landmark updates over about `adaptiveMotionMemory`
  /// readings, within [adaptiveMotionMin, adaptiveMotionMax]. Unknown associations do not feed it (their NIS
  /// mixes in wrong pairings; fed anyway it made MRCLAM worse). Off by default: on MRCLAM it lowers the ATE of
  /// robots 1, 3, 5, but on Victoria Park, whose declared sensor sigmas are wide (NIS / dof well below 1), it
  /// shrinks the motion noise and the path gets worse (docs/slam.md); with adaptiveMotionMin = 1 (Xia's factor,
  /// inflation only) it does not help MRCLAM.
  bool adaptiveMotionNoise = false;
  double adaptiveMotionMemory = 40, adaptiveMotionMin = 0.1, adaptiveMotionMax = 10;
  /// Range-bias self-calibration (0 = off): the measured range is the true one plus a constant bias b, an extra
  /// state after the robot's with the prior N(0, rangeBiasStd^2) (augmented-state bias estimation, Friedland 1969;
  /// sensor auto-calibration in SLAM, Foxlin 2002).
  double rangeBiasStd = 0;
  /// Odometry self-calibration (unicycle): the scales (k_s, k_theta) of the increments' translation and rotation as
  /// two more states after the robot's (and the range bias'), with amr-localize's model, priors and random walk
  /// (amr/localization/odometry_calibration.hpp), here correlated with the landmarks as every other state.
  localization::OdometryCalibrationConfig odometryCalibration{false};
};

struct SlamStepStats {
  int observations = 0;   ///< in the step
  int rejected = 0;       ///< invalid (non-finite, negative or too short range, non-finite bearing)
  int associated = 0;     ///< updates applied with an existing landmark
  int newLandmarks = 0;   ///< landmarks added
  int unassociated = 0;   ///< ambiguous (between the gate and the new-landmark bound) or failing the known-id gate
  double nis = std::numeric_limits<double>::quiet_NaN();  ///< sum of the applied updates' NIS
  int dof = 0;
  size_t jcbbNodes = 0;
  bool jcbbNodeLimit = false;
  /// Per observation of the input: the id of the map landmark it was fused into or started, -1 if none.
  std::vector<int> landmarkIds;
};

class EkfSlam {
 public:
  explicit EkfSlam(EkfSlamConfig cfg = {});

  /// Starts with the robot at x (point robot: x.yaw is the known initial heading) with covariance P0 and no landmarks.
  void reset(const Pose2& x, const Eigen::Matrix3d& P0 = Eigen::Matrix3d::Zero());

  /// Prediction by an odometry increment (robot frame at the previous step) with its covariance in that frame
  /// when known. nullptr: a step without odometry (zero motion, the no-odometry noise). A non-finite increment
  /// is treated as missing. Returns false when the step had no usable odometry.
  bool predict(const Pose2* delta, const Eigen::Matrix3d* incrementCov = nullptr);

  /// Update with the observations of one sensor reading. rangeStd / bearingStd > 0 override the configured noise
  /// (when useObservationNoise); maxRange / fov > 0 override the configured sensor limits.
  SlamStepStats update(const std::vector<RangeBearingObs>& obs, const Pose2& sensorPose, double rangeStd = 0,
                       double bearingStd = 0, double maxRange = 0, double fov = 0);

  Pose2 pose() const;                     ///< point robot: yaw is the known (odometry) heading
  Eigen::Matrix3d poseCovariance() const; ///< point robot: yaw row/column zero
  int robotDim() const { return rd_; }
  size_t landmarkCount() const { return ids_.size(); }
  size_t stateDim() const { return size_t(n_); }
  struct MapLandmark {
    int id;
    Eigen::Vector2d m;
    Eigen::Matrix2d P;
  };
  std::vector<MapLandmark> landmarks() const;
  /// The full covariance (stateDim x stateDim).
  Eigen::MatrixXd covariance() const { return P_.topLeftCorner(n_, n_); }
  const EkfSlamConfig& config() const { return cfg_; }
  /// True when the state and covariance are finite, P symmetric with a non-negative diagonal.
  bool healthy() const;
  /// The covariance checks after each update (symmetrised; repaired when indefinite; amr/core/covariance_guard.hpp).
  const CovarianceGuard& covarianceGuard() const { return guard_; }
  /// The motion-noise scale of the adaptive motion noise (1 when off or with unknown ids).
  double motionNoiseScale() const { return adaptive_.scale(); }
  /// The estimated range bias b (measured = true + b; 0 when EkfSlamConfig::rangeBiasStd is 0) and its variance.
  double rangeBias() const { return bc_ >= 0 ? x_(bc_) : 0.0; }
  double rangeBiasVariance() const { return bc_ >= 0 ? P_(bc_, bc_) : 0.0; }
  /// The odometry scales (k_s, k_theta) and their covariance ((1, 1) and 0 when not estimated).
  Eigen::Vector2d odometryScales() const {
    return kc_ >= 0 ? Eigen::Vector2d(x_.segment<2>(kc_)) : Eigen::Vector2d(1, 1);
  }
  Eigen::Matrix2d odometryScalesCovariance() const {
    return kc_ >= 0 ? Eigen::Matrix2d(P_.block<2, 2>(kc_, kc_)) : Eigen::Matrix2d::Zero();
  }

 private:
  struct Predicted {  // h, Jacobians and S of one landmark from the current state
    int idx;
    Eigen::Vector2d z;
    Eigen::Matrix<double, 2, 3> Hr;
    Eigen::Matrix2d Hl, Sinv;
    Eigen::Vector2d Hb;  // d h / d range bias
  };
  Pose2 robotPose() const;
  void predictLandmark(int idx, const Pose2& sensor, const Eigen::Matrix2d& R, Predicted& p) const;
  bool fuse(int idx, const RangeBearingObs& z, const Pose2& sensor, const Eigen::Matrix2d& R, double* nis);
  /// The measurement noise with the Huber weights of innovation nu (HPH = H P H^T).
  Eigen::Matrix2d huberNoise(const Eigen::Matrix2d& HPH, const Eigen::Vector2d& nu, const Eigen::Matrix2d& R) const;
  /// Iterated linearisation of one observation (EkfSlamConfig::iterations): on return Hr, Hl and nu are the
  /// Jacobians and the effective innovation z - h(y) - H (ybar - y) at the last iterate y, Reff the weighted noise,
  /// nisPrior the NIS at the prior.
  bool iterate(int idx, const RangeBearingObs& z, const Pose2& sensor, const Eigen::Matrix2d& R,
               Eigen::Matrix<double, 2, 3>& Hr, Eigen::Matrix2d& Hl, Eigen::Vector2d& Hb, Eigen::Vector2d& nu,
               Eigen::Matrix2d& Reff, double& nisPrior) const;
  void addLandmark(int id, const RangeBearingObs& z, const Pose2& sensor, const Eigen::Matrix2d& R);
  void reserve(int n);
  void flushUpdates();  // applies the pending covariance terms of fuse() to P and checks it


  EkfSlamConfig cfg_;
  localization::DataAssociator da_;
  int rd_ = 3;          // robot block dimension
  int n_ = 3;           // state dimension
  int bc_ = -1;         // column of the range bias (rd_), -1 when not estimated
  int kc_ = -1;         // columns of the odometry scales (k_s, k_theta), -1 when not estimated
  int lo_ = 3;          // column of the first landmark (after the robot, the range bias and the odometry scales)
  Eigen::VectorXd x_;   // state (capacity >= n_)
  Eigen::MatrixXd P_;   // covariance (capacity >= n_)
  double heading_ = 0;  // point robot: the known heading
  CovarianceGuard guard_;
  localization::AdaptiveMotionNoise adaptive_;
  // Pending covariance terms of the current reading: P = P_ - U_ V^T over the first 2 (4) pending_ columns,
  // U_ = [L1 L2 ...] and V = U_ (rank-2 form) or U_ = [K1 M1 K2 M2 ...], V = V_ = [M1 K1 M2 K2 ...] (Joseph);
  // scratch for H V and the state increment (grown, never shrunk).
  Eigen::MatrixXd U_, V_, HV_;
  Eigen::VectorXd dx_;
  mutable Eigen::MatrixXd Uy_, Vy_;  // iterate(): the robot's and the landmark's rows of U_ and V
  int pending_ = 0;
  std::vector<int> ids_;                 // landmark index -> id
  std::unordered_map<int, int> indexOf_; // id -> landmark index
  int nextId_ = 0;                       // ids given to landmarks of unknown id
};

}  // namespace amr::slam
