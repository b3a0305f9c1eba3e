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
#include "amr/localization/ekf_localization.hpp"

namespace amr::localization {

/// Ground truth at each step: by time (amr::posesAtTimes: linear interpolation, up to 0.05 s beyond the
/// ends, no interpolation across gaps > 1 s; a many-to-one matching throws BadInput), or row k for step k.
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
};

/// What one step did.
struct StepRecord {
  double t = 0;
  Pose2 x;
  Eigen::Matrix3d P;
  UpdateStats scan, landmarks;  ///< beams summed over the step's scans; NIS of the last applied update
  bool diverging = false, divergenceStarted = false, odometryCovariance = false;
  double gtErr, nees, ms = 0;   ///< NaN without ground truth
};

struct LocalizationRunSummary {
  size_t steps = 0, scans = 0, scansUpdated = 0, beamsUsed = 0, beamsRejected = 0;
  size_t divergenceEpisodes = 0, odometryCovarianceSteps = 0;
  double sumMs = 0, maxMs = 0;
  TrackingError error;
};

/// Runs the filter over the steps (the first step's increment is not applied: the initial pose is the pose at
/// its time); `gt` (empty, or one entry per step) feeds the error; `onStep` sees every step's record.
LocalizationRunSummary runLocalization(EkfLocalizer& ekf, const std::vector<io::RawlogStep>& steps,
                                       const std::vector<std::optional<Pose2>>& gt,
                                       const LocalizationRunOptions& opt = {},
                                       const std::function<void(size_t, const StepRecord&)>& onStep = {});

}  // namespace amr::localization
