#pragma once
// The localization loop over a rawlog (prediction by each step's odometry, scan and landmark updates),
// ground truth at the steps' times and the tracking metrics (ATE RMSE, NEES): shared by amr-localize, the
// tests and the SLAM app.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "amr/core/pose2.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/localization/correlative_search.hpp"
#include "amr/localization/ekf_localization.hpp"

namespace amr::localization {

/// The one default setting of amr-localize (docs/localization.md, measured on the CARMEN logs, MRCLAM and
/// simulations): likelihood-field scan model (sigma 0.1 m, clamp 1 m), 120 beams, 8 IEKF iterations with the
/// multi-start (+-1, 2 sigma in heading, x, y), odometry alpha model with a 0.05 m / 3 deg floor per step.
EkfConfig defaultEkfConfig();

/// Ground truth at each step: by time (amr::posesAtTimes: the sample within 0.01 s, else linear interpolation,
/// up to 0.05 s beyond the ends, none across gaps > 1 s; a many-to-one matching throws BadInput), or row k for step k.
std::vector<std::optional<Pose2>> groundTruthAtSteps(const std::vector<io::RawlogStep>& steps,
                                                     const std::vector<StampedPose2>& gt, bool byIndex,
                                                     const std::string& what);

/// ATE RMSE (position) and mean NEES (3 dof) accumulated over the steps that have ground truth.
class TrackingError {
 public:
  /// Adds one step; returns the position error, and the NEES in `nees` (NaN when P is not SPD).
  double add(const Pose2& est, const Pose2& truth, const Eigen::Matrix3d& P, double* nees = nullptr);
  size_t count() const { return n_; }
  size_t neesCount() const { return nNees_; }
  double ateRmse() const;
  double neesMean() const;

 private:
  size_t n_ = 0, nNees_ = 0;
  double sumSq_ = 0, sumNees_ = 0;
};

struct LocalizationRunOptions {
  bool useOdometryCovariance = false;  ///< the rawlog's increment covariance as motion noise where present
  /// Recovery of a lost scan track (needs `matcher`): when fewer than this fraction of the measured beams survive
  /// the gates, or the NIS has been above its bound for `recoveryNisSteps` updates (once per that many updates of
  /// one streak), a correlative search around the prediction (window below) replaces the estimate if it scores
  /// better by `recoveryMargin` and at least `recoveryUsedFraction` itself, and the scan update is redone from there
  /// with the covariance reset to `recoveryStd`.
  const CorrelativeMatcher* matcher = nullptr;
  double recoveryUsedFraction = 0.5;
  /// Beams ending this far (m) in front of the map's surface at the estimate do not count in that fraction
  /// (`occludedBeams`; 0 = they count).
  double occludedMargin = 0.3;
  int recoveryNisSteps = 3;
  double recoveryMargin = 0.05;
  CorrelativeSearchOptions recoveryWindow{1.5, 1.6, 90, 2};
  Eigen::Vector3d recoveryStd{0.1, 0.1, 0.0873};  ///< m, m, rad
  /// A recovery is on trial for this many scans: the estimate it replaced keeps running beside it (its own
  /// odometry predictions and scan updates, the recovery's prior width), and if the beam model
  /// (beamModelLogLikelihood) scores it higher over those scans it comes back, with the records of those steps (a
  /// crowd hiding the walls makes a wrong pose look better for a scan or two: CARMEN FHW jumped 2.1 m and 80 deg and
  /// was lost). 0 = a recovery is final.
  int recoveryTrialScans = 5;
  /// A step after the first whose odometry increment is missing or exactly zero (a log without odometry between
  /// those scans: CARMEN Orebro, parts of Seattle) is searched within this window before its scan update.
  CorrelativeSearchOptions unknownMotionWindow{3.5, 1.6, 90, 2};
  /// A prior wider than one basin of the scan cost (position sigma above `widePriorStd` m, or heading sigma above
  /// `widePriorYawStd` rad: a start given roughly, or a covariance inflated by a recovery) may hold several local
  /// minima that the multi-start's axis-aligned candidates miss: a correlative search within 2 sigma (at most the
  /// recovery window) gives the scan update one more start, kept if its MAP cost is lower (0 = off).
  double widePriorStd = 0.2, widePriorYawStd = 0.15;
  /// Basin check (needs `matcher`): when a scan's fit costs more per beam (UpdateStats::fitCost / fitBeams) than
  /// `basinCheckFactor` times its usual value (a slow geometric mean over the run's fits), the iteration may have
  /// stopped in a wrong local minimum of a ragged map: a correlative search within 2.5 sigma of the prior (as
  /// Cartographer's real-time correlative matcher before its Ceres refinement, here only on demand) starts the
  /// scan update once more, and the cheaper fit per beam is kept (0 = off).
  double basinCheckFactor = 8;
  /// Landmarks: after this many consecutive steps whose observations, of two landmarks or more, were all gated
  /// out, the observations are re-gated against the prior inflated x4, x16, x64, x256; the prior is kept when
  /// none admits one (0 = off).
  int landmarkRegateSteps = 3;
  /// Adaptive motion noise: the scale follows, over about `adaptiveMotionMemory` updates and within
  /// [1 / adaptiveMotionRange, adaptiveMotionRange], the mean NIS / dof of the landmark updates (known ids), or,
  /// on a map without landmarks, the scan updates' corrections of the prior (`correctionNis` / 3).
  bool adaptiveMotionNoise = true;
  double adaptiveMotionMemory = 20, adaptiveMotionRange = 10;
};

/// What one step did.
struct StepRecord {
  double t = 0;
  Pose2 x;
  Eigen::Matrix3d P;
  UpdateStats scan, landmarks;  ///< beams summed over the step's scans; NIS of the last applied update
  bool diverging = false, divergenceStarted = false, odometryCovariance = false;
  bool recovered = false;       ///< a recovery (correlative search or covariance inflation) changed the estimate
  bool basinMoved = false;      ///< a basin check's fit replaced the scan update's
  double gtErr, nees, ms = 0;   ///< NaN without ground truth
};

struct LocalizationRunSummary {
  size_t steps = 0, scans = 0, scansUpdated = 0, beamsUsed = 0, beamsRejected = 0;
  size_t divergenceEpisodes = 0, odometryCovarianceSteps = 0;
  size_t scanRecoveries = 0, landmarkRecoveries = 0, recoveryTries = 0;
  size_t recoveriesReverted = 0;  ///< scan recoveries undone by their trial (LocalizationRunOptions::recoveryTrialScans)
  size_t basinChecks = 0, basinMoves = 0;  ///< basin checks' searches; the fits they replaced
  size_t widePriorSearches = 0, widePriorStarts = 0;  ///< searches over a wide prior; the updates that started there
  CovarianceGuard covariance;  ///< the filter's checks after each measurement update
  double motionNoiseScale = 1;  ///< the adaptive motion-noise scale at the end
  Eigen::Vector2d odometryScales{1, 1};  ///< the learnt odometry scales (k_s, k_theta) at the end
  Eigen::Matrix2d odometryScalesCov = Eigen::Matrix2d::Zero();
  double fieldBias = 0;  ///< the likelihood field's learnt endpoint offset from the surfaces' zero level (m) at the end
  double rangeBias = 0;  ///< the learnt range bias (m) at the end
  double sumMs = 0, maxMs = 0;
  TrackingError error;
};

/// Runs the filter over the steps (the first step's increment is not applied: the initial pose is the pose at
/// its time); `gt` (empty, or one entry per step) feeds the error; `onStep` sees every step's record.
LocalizationRunSummary runLocalization(EkfLocalizer& ekf, const std::vector<io::RawlogStep>& steps,
                                       const std::vector<std::optional<Pose2>>& gt,
                                       const LocalizationRunOptions& opt = {},
                                       const std::function<void(size_t, const StepRecord&)>& onStep = {});

/// A pose for a run given none (global initialisation, the multiple-hypothesis idea of Probabilistic Robotics
/// §7.4 with one EKF per hypothesis): the `hypotheses` best separate poses of a global correlative search of the
/// first scan (CorrelativeMatcher::globalCandidates), each tracked by a copy of `ekf` (covariance P0, options
/// `opt`) over the first `trackSteps` steps; the hypothesis whose tracked scans fit the map best (the mean
/// correlative score at the estimates) wins. One scan can fit several places of a building alike (rooms, corridor
/// ends); the first metres of the run tell them apart.
struct GlobalInitialisation {
  Pose2 pose;              ///< the winner's pose at the first step
  double firstScore = 0;   ///< its first scan's correlative score
  double trackScore = 0;   ///< the mean score of its tracked scans
  int hypotheses = 0;      ///< hypotheses tracked
  int rank = 0;            ///< the winner's rank by first-scan score (0 = the best single-scan match)
};
GlobalInitialisation globalInitialisation(const EkfLocalizer& ekf, const CorrelativeMatcher& matcher,
                                          const std::vector<io::RawlogStep>& steps, const Eigen::Matrix3d& P0,
                                          const LocalizationRunOptions& opt, size_t hypotheses = 8,
                                          size_t trackSteps = 100);

}  // namespace amr::localization
