// The localization loop: for each rawlog step, EKF prediction by its odometry increment (Probabilistic
// Robotics Table 7.2, line 2-4), then its scan and landmark updates; per-step error against ground truth:
// position error for the ATE RMSE (Sturm et al. 2012, without alignment: the map fixes the frame) and the
// NEES e^T P^-1 e (Bar-Shalom, Li, Kirubarajan 2001, ch. 5.4).
#include "amr/localization/localization_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

#include "amr/core/consistency.hpp"
#include "amr/core/time_matching.hpp"
#include "amr/localization/adaptive_motion_noise.hpp"
#include "amr/localization/rawlog_scan.hpp"

namespace amr::localization {

EkfConfig defaultEkfConfig() {
  EkfConfig c;
  c.scan.model = ScanMeasurement::LikelihoodField;
  c.scan.fieldStd = 0.1;
  c.scan.learnFieldBias = true;
  c.scan.learnRangeBias = true;
  c.scan.scanInformation = ScanInformationModel::Residuals;
  c.scan.maxBeams = 120;
  c.scan.rangeStd = 0.05;
  c.scan.iterations = 8;
  c.scan.yawSearch = 2;
  c.scan.positionSearch = true;
  c.scan.searchBeamStride = 3;
  c.scan.convergence = 1e-3;
  c.motion = {0.01, 0.0005, 0.001, 0.01, 0.05 * 0.05, std::pow(deg2rad(3.0), 2)};
  return c;
}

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
  o.snapDt = 0.01;  // TUM text and rawlog ticks round the same time differently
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

// A step whose motion the rawlog does not give: no odometry, or a zero increment (CARMEN Orebro).
bool unknownMotionAt(const io::RawlogStep& s) {
  return !s.odometry || (s.odometry->delta.x == 0 && s.odometry->delta.y == 0 && s.odometry->delta.yaw == 0);
}

// widePriorSearch's windows are rounded up to these steps (m, rad) so that few score tables are built.
constexpr double kWidePriorLinearStep = 0.25, kWidePriorAngularStep = 0.1;

// The correlative search's best pose within 2 sigma of a wide prior (LocalizationRunOptions::widePriorStd), the
// window rounded up to kWidePriorLinearStep / kWidePriorAngularStep.
std::optional<Pose2> widePriorSearch(const CorrelativeMatcher& matcher, const Scan& scan, const EkfLocalizer& ekf,
                                     const LocalizationRunOptions& opt) {
  const Eigen::Matrix3d& P = ekf.covariance();
  const double sPos = std::sqrt(std::max(0.0, std::max(P(0, 0), P(1, 1)))), sYaw = std::sqrt(std::max(0.0, P(2, 2)));
  const bool wide = (opt.widePriorStd > 0 && sPos > opt.widePriorStd) ||
                    (opt.widePriorYawStd > 0 && sYaw > opt.widePriorYawStd);
  if (!wide) return std::nullopt;
  CorrelativeSearchOptions w = opt.recoveryWindow;
  w.linearWindow = std::min(w.linearWindow, kWidePriorLinearStep * std::ceil(2 * sPos / kWidePriorLinearStep));
  w.angularWindow = std::min(w.angularWindow, kWidePriorAngularStep * std::ceil(2 * sYaw / kWidePriorAngularStep));
  const CorrelativeMatch m = matcher.search(scan, ekf.pose(), w);
  if (m.beams == 0) return std::nullopt;
  return m.pose;
}

// The usual cost per beam of the scan fits (UpdateStats::fitCost / fitBeams): a slow geometric mean (0.9 / 0.1, in
// logs: the cost spans decades between maps and sensors), each fit counted at most `factor` times the mean so that
// the poor fits the basin check is for do not raise it. Learnt, so that one factor serves simulated scans (1 cm
// residuals) and real maps built from scans alike; it starts at 1/9, residuals a third of the beams' sigma (a first
// fit in a wrong basin must not set the usual).
class FitCostMonitor {
 public:
  explicit FitCostMonitor(double factor) : logFactor_(std::log(factor)) {}
  /// True when `perBeam` is more than `factor` times the usual cost.
  bool poor(double perBeam) const { return std::log(perBeam) > logMean_ + logFactor_; }
  void add(double perBeam) { logMean_ = 0.9 * logMean_ + 0.1 * std::min(std::log(perBeam), logMean_ + logFactor_); }

 private:
  double logFactor_, logMean_ = std::log(1.0 / 9.0);
};

// A recovery on trial (LocalizationRunOptions::recoveryTrialScans): the estimate the search replaced keeps running
// beside the adopted one, its scans scored at both, the steps' records held back until one is chosen.
struct RecoveryTrial {
  RecoveryTrial(EkfLocalizer e, size_t step) : replaced(std::move(e)), start(step) {}
  EkfLocalizer replaced;
  size_t start;  // the recovery's step
  int scans = 0;
  double adoptedScore = 0, replacedScore = 0;
  std::vector<std::pair<size_t, StepRecord>> pending;     // the records since the recovery, of the adopted estimate
  std::vector<std::pair<Pose2, Eigen::Matrix3d>> states;  // the replaced estimate at those steps
};

// How well a recovery trial's hypothesis explains a scan: the beam model's log-likelihood (beamModelLogLikelihood:
// a beam through a mapped surface costs, a short one from a crowd little), which the correlative score cannot tell
// apart (on CARMEN Freiburg campus it favoured a pose 8.8 m off over five scans); the correlative score where the
// filter has no ray caster.
double trialScore(const EkfLocalizer& ekf, const Scan& scan, const CorrelativeMatcher& matcher, int maxBeams) {
  if (ekf.rayCaster()) return beamModelLogLikelihood(*ekf.rayCaster(), ekf.pose(), scan, ekf.config().scan);
  return matcher.score(scan, ekf.pose(), maxBeams);
}

double fitCostPerBeam(const UpdateStats& u) {
  return u.applied && u.fitBeams > 0 && std::isfinite(u.fitCost) ? std::max(u.fitCost, 1e-12) / u.fitBeams : -1;
}
}  // namespace

LocalizationRunSummary runLocalization(EkfLocalizer& ekf, const std::vector<io::RawlogStep>& steps,
                                       const std::vector<std::optional<Pose2>>& gt,
                                       const LocalizationRunOptions& opt,
                                       const std::function<void(size_t, const StepRecord&)>& onStep) {
  LocalizationRunSummary sum;
  sum.steps = steps.size();
  bool wasDiverging = false;
  const bool basinCheck = opt.matcher && opt.basinCheckFactor > 0;
  FitCostMonitor fitCosts(std::max(1.0, opt.basinCheckFactor));
  int nisSearchedAt = 0;      // the NIS streak's length at its last recovery search (0: none in this streak)
  int lmStarved = 0;          // consecutive landmark steps with every observation gated out
  std::set<int> starvedIds;   // the landmarks observed (and all rejected) in those steps
  const bool adapt = opt.adaptiveMotionNoise && ekf.config().landmarks.association == Association::Known;
  const bool adaptToScans = opt.adaptiveMotionNoise && !ekf.hasLandmarks();
  AdaptiveMotionNoise adaptive(opt.adaptiveMotionMemory, 1 / opt.adaptiveMotionRange, opt.adaptiveMotionRange);
  if (opt.matcher) {  // map preprocessing, outside the per-step times
    opt.matcher->prepare(opt.recoveryWindow);
    // The unknown-motion window's tables only for a rawlog with scans at steps without an odometry increment.
    for (size_t k = 1; k < steps.size(); ++k)
      if (!steps[k].scans.empty() && unknownMotionAt(steps[k])) {
        opt.matcher->prepare(opt.unknownMotionWindow);
        break;
      }
    if (basinCheck) {  // its windows are a few cells: a coarse step of one cell
      CorrelativeSearchOptions w = opt.recoveryWindow;
      w.linearWindow = 1e-3;
      opt.matcher->prepare(w);
    }
    for (double lw = kWidePriorLinearStep; lw < opt.recoveryWindow.linearWindow; lw += kWidePriorLinearStep) {
      // widePriorSearch's windows
      CorrelativeSearchOptions w = opt.recoveryWindow;
      w.linearWindow = lw;
      opt.matcher->prepare(w);
    }
  }
  // A step's record, its pose's error against the ground truth and the summary's sums, handed to onStep.
  const auto emit = [&](size_t k, StepRecord& r) {
    r.gtErr = r.nees = std::nan("");
    if (k < gt.size() && gt[k]) r.gtErr = sum.error.add(r.x, *gt[k], r.P, &r.nees);
    if (onStep) onStep(k, r);
  };
  std::optional<RecoveryTrial> trial;
  // The trial's end: the replaced estimate comes back if it explained the scans since better; the held records
  // are then its poses. Either way they are emitted.
  const auto endTrial = [&] {
    const bool revert = trial->scans > 0 && trial->replacedScore > trial->adoptedScore;
    if (revert) {
      ekf = trial->replaced;
      ++sum.recoveriesReverted;
      for (size_t i = 0; i < trial->pending.size(); ++i) {
        trial->pending[i].second.x = trial->states[i].first;
        trial->pending[i].second.P = trial->states[i].second;
      }
    }
    for (auto& [k, r] : trial->pending) emit(k, r);
    trial.reset();
  };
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
      if (trial) trial->replaced.predictOdometry(s.odometry->delta, C);
    }
    const Pose2 xPrior = ekf.pose();
    const Eigen::Matrix3d PPrior = ekf.covariance();
    if (ekf.hasMap())
      for (size_t i = 0; i < s.scans.size(); ++i) {
        const Scan scan = scanFromRawlog(s.scans[i]);
        const bool unknownMotion = k > 0 && unknownMotionAt(s);
        if (i == 0 && opt.matcher && unknownMotion) {
          ++sum.recoveryTries;
          const CorrelativeMatch m = opt.matcher->search(scan, xPrior, opt.unknownMotionWindow);
          if (m.score > opt.matcher->score(scan, xPrior, opt.unknownMotionWindow.maxBeams) + opt.recoveryMargin) {
            ekf.reset(m.pose, opt.recoveryStd.cwiseAbs2().asDiagonal());
            r.recovered = true;
            ++sum.scanRecoveries;
          }
        }
        std::optional<Pose2> wideStart;
        if (i == 0 && opt.matcher && !r.recovered) wideStart = widePriorSearch(*opt.matcher, scan, ekf, opt);
        std::optional<EkfLocalizer> beforeUpdate;  // for the basin check's second try
        if (i == 0 && basinCheck) beforeUpdate = ekf;
        UpdateStats u = ekf.updateScan(scan, wideStart ? &*wideStart : nullptr);
        sum.widePriorSearches += wideStart.has_value();
        sum.widePriorStarts += u.startedAtExtra;
        double perBeam = i == 0 && basinCheck ? fitCostPerBeam(u) : -1;
        if (perBeam > 0) {
          if (fitCosts.poor(perBeam)) {
            // Within 2.5 sigma of the prior (at least a cell and 1.1 deg), 45 endpoints and 10 coarse heading steps
            // each way (the recovery's 90 and 30 cost twice as much): the scan update from its pose refines it.
            CorrelativeSearchOptions w = opt.recoveryWindow;
            w.linearWindow = 2.5 * std::sqrt(std::max({PPrior(0, 0), PPrior(1, 1), 0.0}));
            w.angularWindow = std::max(0.02, 2.5 * std::sqrt(std::max(PPrior(2, 2), 0.0)));
            w.maxBeams = 45;
            w.angularSteps = 10;
            ++sum.basinChecks;
            const CorrelativeMatch m = opt.matcher->search(scan, xPrior, w);
            if (m.beams > 0) {
              EkfLocalizer second = *beforeUpdate;
              const UpdateStats u2 = second.updateScan(scan, &m.pose, true);
              const double perBeam2 = fitCostPerBeam(u2);
              if (perBeam2 > 0 && perBeam2 < perBeam) {
                ekf = second;
                u = u2;
                perBeam = perBeam2;
                r.basinMoved = true;
                ++sum.basinMoves;
              }
            }
          }
          fitCosts.add(perBeam);
        }
        if (i == 0 && opt.matcher) {
          const int measured = u.used + u.rejected - u.byStatus[size_t(BeamStatus::Invalid)] -
                               u.byStatus[size_t(BeamStatus::NoReturn)];
          // A NIS streak is searched once per recoveryNisSteps updates: a search that found nothing better has
          // confirmed the estimate, and the streak has to grow by as many updates again before the next.
          const int streak = ekf.nisAboveCount();
          if (streak < nisSearchedAt) nisSearchedAt = 0;  // the streak ended since the last search
          const bool nisLost = opt.recoveryNisSteps > 0 && streak >= nisSearchedAt + opt.recoveryNisSteps;
          // Few beams kept is a sign of a pose error only when the rejected ones contradict the map: beams that
          // end in front of its surfaces (people around the robot) are rejected at the right pose too.
          bool starved = measured > 0 && u.used < opt.recoveryUsedFraction * measured;
          if (starved && !nisLost && ekf.rayCaster() && opt.occludedMargin > 0) {
            const int occluded = occludedBeams(*ekf.rayCaster(), ekf.pose(), scan, ekf.config().scan, opt.occludedMargin);
            starved = u.used < opt.recoveryUsedFraction * (measured - std::min(occluded, measured - u.used));
          }
          const bool lost = measured > 0 && (starved || nisLost);
          if (lost) {
            if (nisLost) nisSearchedAt = streak;
            ++sum.recoveryTries;
            const CorrelativeMatch m = opt.matcher->search(scan, xPrior, opt.recoveryWindow);
            const double now = opt.matcher->score(scan, ekf.pose(), opt.recoveryWindow.maxBeams);
            // A candidate must itself fit: its score, a soft count of the endpoints on a surface, at least the fraction
            // of kept beams whose lack started the search (a pose that explains less of the scan than that is no
            // evidence to move the filter: CARMEN FHW, a crowd around the robot, jumped 1.9 m and 59 deg on 0.39).
            if (m.score > now + opt.recoveryMargin && m.score >= opt.recoveryUsedFraction) {
              // Adopted only if the scan update from there keeps more beams than the one that was lost.
              const Pose2 keepX = ekf.pose();
              const Eigen::Matrix3d keepP = ekf.covariance();
              std::optional<EkfLocalizer> replaced;  // for a trial
              if (opt.recoveryTrialScans > 0 && !trial) replaced = ekf;
              ekf.reset(m.pose, opt.recoveryStd.cwiseAbs2().asDiagonal());
              const UpdateStats u2 = ekf.updateScan(scan);
              if (u2.used > u.used) {
                u = u2;
                r.recovered = true;
                ++sum.scanRecoveries;
                if (replaced) {
                  trial.emplace(std::move(*replaced), k);
                  trial->states.emplace_back(keepX, keepP);  // this step's record if the trial reverts
                  // The two hypotheses compete with one prior width: the replaced one's own covariance, often the
                  // over-confident one that lost the scans, would keep it from fitting them.
                  trial->replaced.reset(keepX, opt.recoveryStd.cwiseAbs2().asDiagonal());
                }
              } else {
                ekf.reset(keepX, keepP);
              }
            }
          }
        }
        // Adaptive process noise from the scan update's correction of the prior (correctionNis); not from a step
        // whose pose a search replaced (that jump is no sample of the odometry's error).
        if (adaptToScans && i == 0 && u.applied && !r.recovered)
          ekf.setMotionNoiseScale(adaptive.update(correctionNis(ekf.pose(), xPrior, PPrior, ekf.covariance()), 3));
        accumulate(r.scan, u);
        sum.scansUpdated += u.applied;
      }
    if (ekf.hasLandmarks())
      for (const auto& o : s.landmarks) {
        std::vector<RangeBearingObs> obs;
        for (const auto& it : o.items) obs.push_back({it.id, it.range, it.bearing, it.covariance});
        UpdateStats u = ekf.updateLandmarks(obs, o.sensorPose, o.rangeStd, o.bearingStd);
        if (!obs.empty()) {
          lmStarved = u.used == 0 ? lmStarved + 1 : 0;
          if (u.used == 0)
            for (const auto& ob : obs) starvedIds.insert(ob.id >= 0 ? ob.id : -1 - int(starvedIds.size()));
          else
            starvedIds.clear();
        }
        // Every observation gated out for a while, of at least two landmarks (one landmark rejected again and
        // again is more likely a misread id than a lost filter): the prior may be too confident. Re-gate against
        // the prior inflated 4, 16, 64, 256 times; when none admits an observation, keep the prior as it was
        // (inflating a prior that is right only lets the next outlier in).
        if (opt.landmarkRegateSteps > 0 && lmStarved >= opt.landmarkRegateSteps && starvedIds.size() >= 2) {
          const Pose2 x0 = ekf.pose();
          const Eigen::Matrix3d P0 = ekf.covariance();
          for (double f = 4; f <= 256 && u.used == 0; f *= 4) {
            ekf.reset(x0, f * P0);
            u = ekf.updateLandmarks(obs, o.sensorPose, o.rangeStd, o.bearingStd);
          }
          if (u.used > 0) {
            lmStarved = 0;
            r.recovered = true;
            ++sum.landmarkRecoveries;
          } else {
            ekf.reset(x0, P0);
          }
        }
        accumulate(r.landmarks, u);
      }
    // Adaptive process noise (amr/localization/adaptive_motion_noise.hpp) from the landmark updates' NIS, with
    // known ids only: their noise is the sensor's declared one (an unknown association's NIS mixes in wrong
    // pairings). Scans feed it their corrections instead (above): the scan model's sigma is a deliberately wide
    // robustness setting, so their NIS says little about the motion noise.
    if (adapt && r.landmarks.applied)  // (an update without dof or with a NaN NIS leaves the scale as it is)
      ekf.setMotionNoiseScale(adaptive.update(r.landmarks.nis, r.landmarks.dof));
    // A trial's replaced estimate: its own scan update from the step after the recovery's on, and each scan scored
    // at both (landmarks are not tried: a trial follows a scan recovery).
    if (trial && k > trial->start && ekf.hasMap() && !s.scans.empty()) {
      const Scan scan = scanFromRawlog(s.scans.front());
      trial->replaced.updateScan(scan);
      trial->adoptedScore += trialScore(ekf, scan, *opt.matcher, opt.recoveryWindow.maxBeams);
      trial->replacedScore += trialScore(trial->replaced, scan, *opt.matcher, opt.recoveryWindow.maxBeams);
      ++trial->scans;
    }
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    r.t = s.t;
    r.x = ekf.pose();
    r.P = ekf.covariance();
    r.diverging = ekf.diverging();
    r.divergenceStarted = r.diverging && !wasDiverging;
    wasDiverging = r.diverging;
    sum.scans += s.scans.size();
    sum.sumMs += r.ms;
    sum.maxMs = std::max(sum.maxMs, r.ms);
    sum.beamsUsed += size_t(r.scan.used);
    sum.beamsRejected += size_t(r.scan.rejected);
    sum.divergenceEpisodes += r.divergenceStarted;
    sum.odometryCovarianceSteps += r.odometryCovariance;
    if (!trial) {
      emit(k, r);
      continue;
    }
    if (k > trial->start)  // (the recovery's own step has the replaced estimate's state from before the search)
      trial->states.emplace_back(trial->replaced.pose(), trial->replaced.covariance());
    trial->pending.emplace_back(k, r);
    if (trial->scans >= opt.recoveryTrialScans) endTrial();
  }
  if (trial) endTrial();
  sum.covariance = ekf.covarianceGuard();
  sum.motionNoiseScale = ekf.motionNoiseScale();
  sum.odometryScales = ekf.odometryCalibration().scales();
  sum.fieldBias = ekf.fieldBias();
  sum.rangeBias = ekf.rangeBias();
  sum.odometryScalesCov = ekf.odometryCalibration().covariance();
  return sum;
}

GlobalInitialisation globalInitialisation(const EkfLocalizer& ekf, const CorrelativeMatcher& matcher,
                                          const std::vector<io::RawlogStep>& steps, const Eigen::Matrix3d& P0,
                                          const LocalizationRunOptions& opt, size_t hypotheses, size_t trackSteps) {
  GlobalInitialisation best;
  const auto first = std::find_if(steps.begin(), steps.end(), [](const io::RawlogStep& s) { return !s.scans.empty(); });
  if (first == steps.end()) return best;
  // The lattice's separate points can refine to one place (the same spot at headings a few degrees apart): a
  // hypothesis within 2 sigma of P0 of a better-scoring one is the same hypothesis to the filter, so four times
  // as many points are refined and the first `hypotheses` distinct ones kept.
  const double dT = 2 * std::sqrt(std::max(P0(0, 0), P0(1, 1))), dR = 2 * std::sqrt(P0(2, 2));
  std::vector<CorrelativeMatch> candidates;
  for (const CorrelativeMatch& c : matcher.globalCandidates(scanFromRawlog(first->scans.front()), 4 * hypotheses)) {
    const bool same = std::any_of(candidates.begin(), candidates.end(),
                                  [&](const CorrelativeMatch& b) { return posesWithin(b.pose, c.pose, dT, dR); });
    if (!same) candidates.push_back(c);
    if (candidates.size() == hypotheses) break;
  }
  const std::vector<io::RawlogStep> head(steps.begin(), steps.begin() + std::ptrdiff_t(std::min(trackSteps, steps.size())));
  std::vector<std::optional<Scan>> scans(head.size());  // each step's first scan, scored for every hypothesis
  for (size_t k = 0; k < head.size(); ++k)
    if (!head[k].scans.empty()) scans[k] = scanFromRawlog(head[k].scans.front());
  best.hypotheses = int(candidates.size());
  best.trackScore = -1;
  for (size_t h = 0; h < candidates.size(); ++h) {
    EkfLocalizer e = ekf;
    e.reset(candidates[h].pose, P0);
    double sum = 0;
    int n = 0;
    runLocalization(e, head, {}, opt, [&](size_t k, const StepRecord& r) {
      if (!scans[k]) return;
      sum += matcher.score(*scans[k], r.x);
      ++n;
    });
    const double mean = n > 0 ? sum / n : 0.0;
    if (mean > best.trackScore) {
      best.pose = candidates[h].pose;
      best.firstScore = candidates[h].score;
      best.trackScore = mean;
      best.rank = int(h);
    }
  }
  return best;
}

}  // namespace amr::localization
