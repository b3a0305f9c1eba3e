// The localization loop: for each rawlog step, EKF prediction by its odometry increment (Probabilistic
// Robotics Table 7.2, line 2-4), then its scan and landmark updates; per-step error against ground truth:
// position error for the ATE RMSE (Sturm et al. 2012, without alignment: the map fixes the frame) and the
// NEES e^T P^-1 e (Bar-Shalom, Li, Kirubarajan 2001, ch. 5.4).
#include "amr/localization/localization_run.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "amr/core/consistency.hpp"
#include "amr/core/time_matching.hpp"
#include "amr/localization/rawlog_scan.hpp"

namespace amr::localization {

std::vector<std::optional<Pose2>> groundTruthAtSteps(const std::vector<io::RawlogStep>& steps,
                                                     const std::vector<StampedPose2>& gt, bool byIndex,
                                                     const std::string& what) {
  std::vector<std::optional<Pose2>> out(steps.size());
  if (gt.empty()) return out;
  if (byIndex) {
    for (size_t k = 0; k < steps.size() && k < gt.size(); ++k) out[k] = gt[k].pose;
    return out;
  }
  std::vector<double> t(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) t[k] = steps[k].t;
  TimeMatchOptions o;
  o.extrapolate = 0.05;
  o.maxGap = 1.0;
  return posesAtTimes(t, gt, o, what);
}

double TrackingError::add(const Pose2& est, const Pose2& truth, const Eigen::Matrix3d& P, double* nees) {
  const double e = std::hypot(est.x - truth.x, est.y - truth.y);
  sumSq_ += e * e;
  ++n_;
  double ne = std::nan("");
  try {
    ne = poseNees(est, truth, P);
  } catch (const std::invalid_argument&) {  // a covariance that is not SPD has no NEES
  }
  if (std::isfinite(ne)) sumNees_ += ne, ++nNees_;
  if (nees) *nees = ne;
  return e;
}

double TrackingError::ateRmse() const { return n_ ? std::sqrt(sumSq_ / double(n_)) : std::nan(""); }
double TrackingError::neesMean() const { return nNees_ ? sumNees_ / double(nNees_) : std::nan(""); }

namespace {
void accumulate(UpdateStats& sum, const UpdateStats& u) {
  for (size_t i = 0; i < u.byStatus.size(); ++i) sum.byStatus[i] += u.byStatus[i];
  sum.used += u.used;
  sum.rejected += u.rejected;
  if (u.applied) {
    sum.applied = true;
    sum.nis = u.nis;
    sum.dof = u.dof;
  }
}
}  // namespace

LocalizationRunSummary runLocalization(EkfLocalizer& ekf, const std::vector<io::RawlogStep>& steps,
                                       const std::vector<std::optional<Pose2>>& gt,
                                       const LocalizationRunOptions& opt,
                                       const std::function<void(size_t, const StepRecord&)>& onStep) {
  LocalizationRunSummary sum;
  sum.steps = steps.size();
  bool wasDiverging = false;
  for (size_t k = 0; k < steps.size(); ++k) {
    const io::RawlogStep& s = steps[k];
    StepRecord r;
    const auto t0 = std::chrono::steady_clock::now();
    if (s.odometry && k > 0) {
      const Eigen::Matrix3d* C = nullptr;
      if (opt.useOdometryCovariance && s.odometry->covariance) {
        const Eigen::Matrix3d& c = *s.odometry->covariance;
        if (c.allFinite() && c(0, 0) >= 0 && c(1, 1) >= 0 && c(2, 2) > 0) C = &c;
      }
      r.odometryCovariance = C != nullptr;
      ekf.predictOdometry(s.odometry->delta, C);
    }
    if (ekf.hasMap())
      for (const auto& sc : s.scans) {
        const UpdateStats u = ekf.updateScan(scanFromRawlog(sc));
        accumulate(r.scan, u);
        sum.scansUpdated += u.applied;
      }
    if (ekf.hasLandmarks())
      for (const auto& o : s.landmarks) {
        std::vector<RangeBearingObs> obs;
        for (const auto& it : o.items) obs.push_back({it.id, it.range, it.bearing});
        accumulate(r.landmarks, ekf.updateLandmarks(obs, o.sensorPose, o.rangeStd, o.bearingStd));
      }
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    r.t = s.t;
    r.x = ekf.pose();
    r.P = ekf.covariance();
    r.diverging = ekf.diverging();
    r.divergenceStarted = r.diverging && !wasDiverging;
    wasDiverging = r.diverging;
    r.gtErr = r.nees = std::nan("");
    if (k < gt.size() && gt[k]) r.gtErr = sum.error.add(r.x, *gt[k], r.P, &r.nees);
    sum.scans += s.scans.size();
    sum.sumMs += r.ms;
    sum.maxMs = std::max(sum.maxMs, r.ms);
    sum.beamsUsed += size_t(r.scan.used);
    sum.beamsRejected += size_t(r.scan.rejected);
    sum.divergenceEpisodes += r.divergenceStarted;
    sum.odometryCovarianceSteps += r.odometryCovariance;
    if (onStep) onStep(k, r);
  }
  return sum;
}

}  // namespace amr::localization
