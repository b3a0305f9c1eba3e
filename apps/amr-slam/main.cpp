// amr-slam: landmark EKF-SLAM of an MRPT rawlog (range-bearing observations + odometry), writing the run-log
// format: trajectory.tum, landmarks.csv, steps.csv, run.json (ATE, landmark RMSE, NEES, association
// precision/recall against ground truth when given), slam.png.
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "amr/core/app.hpp"
#include "amr/core/consistency.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr/core/landmark.hpp"
#include "amr/core/progress.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/tum.hpp"
#include "amr/eval/landmark_metrics.hpp"
#include "amr/eval/trajectory_metrics.hpp"
#include "amr/io/planarity.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/maps/map_canvas.hpp"
#include "amr/slam/association_scoring.hpp"
#include "amr/slam/ekf_slam.hpp"

using namespace amr;
using namespace amr::slam;
namespace fs = std::filesystem;

namespace {

bool endsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

/// Whitespace-separated numeric rows of an MRPT text file ('%' comments), through the core table reader.
std::vector<std::vector<double>> readMrptText(const fs::path& file) {
  const auto t = CsvTable::read(file, {' ', false, '%'});
  std::vector<std::vector<double>> rows(t.rows());
  for (size_t r = 0; r < t.rows(); ++r)
    for (size_t c = 0; c < t.columns().size(); ++c) rows[r].push_back(t.number(r, c));
  return rows;
}

/// Ground-truth landmarks: our CSV (id,x,y) or MRPT's *_ground_truth.txt (x y z ... id, one per row; rows
/// with fewer than 7 columns get the row number as id).
std::vector<Landmark> readGtLandmarks(const fs::path& file) {
  if (!endsWith(file.string(), ".txt")) return readLandmarksCsv(file);
  std::vector<Landmark> out;
  int row = 0;
  for (const auto& r : readMrptText(file)) {
    if (r.size() < 2) throwBadInput(file.string(), "expected at least x y per row");
    out.push_back({r.size() >= 7 ? int(r[6]) : row, r[0], r[1]});
    ++row;
  }
  if (out.empty()) throwBadInput(file.string(), "no landmarks");
  return out;
}

/// Ground-truth path: TUM (matched by time) or MRPT's *_ground_truth_robot_path.txt (x y z yaw ..., one row per
/// step, matched by index; `byIndex` set).
std::vector<StampedPose2> readGtPath(const fs::path& file, bool& byIndex) {
  byIndex = endsWith(file.string(), ".txt");
  if (!byIndex) return readTum(file);
  std::vector<StampedPose2> out;
  for (const auto& r : readMrptText(file)) {
    if (r.size() < 4) throwBadInput(file.string(), "expected x y z yaw per row");
    out.push_back({double(out.size()), {r[0], r[1], wrapAngle(r[3])}});
  }
  return out;
}

std::optional<Pose2> gtAt(const std::vector<StampedPose2>& gt, double t, double maxDt) {
  if (gt.empty()) return std::nullopt;
  auto it = std::lower_bound(gt.begin(), gt.end(), t, [](const StampedPose2& a, double v) { return a.t < v; });
  if (it != gt.end() && std::abs(it->t - t) <= maxDt && (it == gt.begin() || std::abs(it->t - t) <= std::abs((it - 1)->t - t)))
    return it->pose;
  if (it != gt.begin() && std::abs((it - 1)->t - t) <= maxDt) return (it - 1)->pose;
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Landmark EKF-SLAM of a rawlog with range-bearing observations and odometry"};
  app::setupApp(app);
  app::addCheckFlag(app);
  std::string rawlog, outDir, association = "known", robot = "unicycle", gtFile, gtLmFile, initText;
  std::string alphaText = "0.01,0.0005,0.001,0.01";
  EkfSlamConfig cfg;
  bool noOdoCov = false, noObsNoise = false, gtPositionsOnly = false;
  // A mean NIS/dof above this over a run: the innovations are 1.4x larger than the model says (the warning, and the
  // default of --odo-calibration-auto).
  constexpr double kInconsistentNisPerDof = 2;
  double fovDeg = 0, truthGate = 0.5, maxDt = 0.02, calibrationAuto = kInconsistentNisPerDof;
  app.add_option("--rawlog", rawlog, "Input MRPT rawlog (.rawlog, .rawlog.gz)")->required();
  app.add_option("-o,--output", outDir, "Output directory")->required();
  app.add_option("--association", association, "known | nn | jcbb")->capture_default_str();
  app.add_option("--robot", robot, "unicycle (pose x,y,theta with odometry) | point (x,y; heading from odometry)")
      ->capture_default_str();
  app.add_option("--gt", gtFile, "Ground-truth path: TUM, or MRPT's *_ground_truth_robot_path.txt (one row per step)");
  app.add_option("--gt-landmarks", gtLmFile, "Ground-truth landmarks: CSV id,x,y or MRPT's *_ground_truth.txt");
  app.add_option("--init", initText, "Initial pose x,y,yaw(rad) (default: the ground truth's first pose, else 0,0,0)");
  app.add_option("--range-std", cfg.rangeStd, "Range sigma (m) when the rawlog has none")->capture_default_str();
  app.add_option("--bearing-std-deg", cfg.bearingStdDeg, "Bearing sigma (deg) when the rawlog has none")
      ->capture_default_str();
  app.add_option("--range-std-rel", cfg.rangeStdRel, "Range sigma growing with the range: fraction of the range")
      ->capture_default_str();
  app.add_flag("--ignore-obs-noise", noObsNoise, "Use --range-std/--bearing-std-deg even where the rawlog has sigmas");
  app.add_option("--gate", cfg.da.gateProb, "Chi-square probability of the individual / joint gate")
      ->default_str(formatNumber(cfg.da.gateProb));  // (CLI11's own default text rounds 0.9999999 to 1)
  app.add_option("--new-landmark-prob", cfg.da.newLandmarkProb,
                 "An observation beyond chi2_2(this) of every visible landmark starts a new one")
      ->default_str(formatNumber(cfg.da.newLandmarkProb));
  app.add_option("--known-gate", cfg.knownGateProb, "Known ids: chi-square gate of each pairing (0 = off)")
      ->capture_default_str();
  app.add_option("--jcbb-max-obs", cfg.da.jcbbMaxObs, "Observations searched by JCBB per step")->capture_default_str();
  app.add_option("--jcbb-max-nodes", cfg.da.jcbbMaxNodes, "Node limit of the JCBB search")->capture_default_str();
  app.add_option("--max-range", cfg.maxRange, "Sensor range (m) where the rawlog has none (0 = unlimited)")
      ->capture_default_str();
  app.add_option("--fov-deg", fovDeg, "Sensor field of view (deg) where the rawlog has none (0 = all around)")
      ->capture_default_str();
  app.add_option("--visibility-sigmas", cfg.visibilitySigmas, "Visibility margin in predicted sigmas")
      ->capture_default_str();
  app.add_flag("--no-odo-cov", noOdoCov, "Ignore the rawlog's odometry covariance (use --odo-alpha)");
  app.add_option("--odo-alpha", alphaText, "Motion noise a1,a2,a3,a4 when the rawlog has no odometry covariance")
      ->capture_default_str();
  app.add_option("--no-odo-std", cfg.noOdometryStdXY, "Steps without odometry: sigma (m) of a zero motion")
      ->capture_default_str();
  app.add_option("--no-odo-std-yaw-deg", cfg.noOdometryStdYawDeg, "... and of its heading (deg)")->capture_default_str();
  app.add_flag("--odo-calibration,!--no-odo-calibration", cfg.odometryCalibration.enabled,
               "Unicycle: learn scale factors of the odometry's translation and rotation as two more states")
      ->capture_default_str();
  app.add_option("--odo-calibration-auto", calibrationAuto,
                 "Unless --odo-calibration/--no-odo-calibration is given: when a run's mean NIS/dof exceeds this, "
                 "run again with the odometry scales and keep the run with the lower NIS/dof (0 = never)")
      ->capture_default_str();
  app.add_option("--huber", cfg.huberThreshold,
                 "Robust update: innovation components beyond this many sigmas are down-weighted (0 = off)")
      ->capture_default_str();
  app.add_option("--iterations", cfg.iterations, "Iterated EKF: linearisations per observation (1 = plain EKF)")
      ->capture_default_str()
      ->check(CLI::Range(1, 50));
  app.add_flag("--adaptive-motion", cfg.adaptiveMotionNoise,
               "Known ids: scale the motion noise by the landmarks' running mean NIS/dof (Xia 1994 fading factor)");
  app.add_option("--adaptive-motion-memory", cfg.adaptiveMotionMemory,
                 "Readings over which the adaptive motion noise averages NIS/dof")->capture_default_str();
  app.add_option("--adaptive-motion-min", cfg.adaptiveMotionMin, "Lower bound of the adaptive motion-noise scale")
      ->capture_default_str();
  app.add_option("--range-bias-std", cfg.rangeBiasStd,
                 "Range-bias self-calibration: prior sigma (m) of a constant range bias in the state (0 = off)")
      ->capture_default_str();
  bool forcePlanar = false;
  app.add_flag("--force-planar", forcePlanar,
               "A rawlog whose odometry leaves the plane (z, pitch, roll): use its planar part instead of refusing it");
  app.add_flag("--joseph", cfg.josephUpdate,
               "Covariance update in the Joseph form for any gain (rank 4, twice the cost) instead of P - L L^T");
  app.add_option("--truth-gate", truthGate,
                 "Scoring ids-free logs: an observation comes from the true landmark within this distance (m)")
      ->capture_default_str();
  app.add_option("--gt-max-dt", maxDt, "Ground-truth TUM matching tolerance (s)")->capture_default_str();
  app.add_flag("--gt-positions-only", gtPositionsOnly,
               "The --gt path is positions in its own frame (GPS): not the start pose, no NEES, ATE after SE(2) "
               "alignment only, drawn through that alignment");

  return app::guardedMain(app, argc, argv, [&]() -> int {
    RunLog run("amr-slam", argc, argv, outDir);
    run.addInput(rawlog);
    cfg.association = localization::parseAssociation(association);
    cfg.robot = parseRobotModel(robot);
    cfg.useOdometryCovariance = !noOdoCov;
    cfg.useObservationNoise = !noObsNoise;
    if (!(cfg.huberThreshold >= 0)) throw BadInput("--huber must be >= 0");
    if (!(cfg.adaptiveMotionMemory >= 1)) throw BadInput("--adaptive-motion-memory must be >= 1");
    if (!(cfg.adaptiveMotionMin > 0 && cfg.adaptiveMotionMin <= cfg.adaptiveMotionMax))
      throw BadInput("--adaptive-motion-min must be in (0, " + formatNumber(cfg.adaptiveMotionMax) + "]");
    cfg.fieldOfView = deg2rad(fovDeg);
    const auto alpha = app::parseNumbers(alphaText, 4, "--odo-alpha");
    cfg.motion.a1 = alpha[0], cfg.motion.a2 = alpha[1], cfg.motion.a3 = alpha[2], cfg.motion.a4 = alpha[3];
    if (!(cfg.da.gateProb > 0 && cfg.da.gateProb < 1) || !(cfg.da.newLandmarkProb > 0 && cfg.da.newLandmarkProb < 1))
      throw BadInput("--gate and --new-landmark-prob must be in (0, 1)");
    if (cfg.da.newLandmarkProb < cfg.da.gateProb) throw BadInput("--new-landmark-prob must be >= --gate");
    if (cfg.rangeStd <= 0 || cfg.bearingStdDeg <= 0) throw BadInput("--range-std and --bearing-std-deg must be > 0");
    if (!(cfg.rangeStdRel >= 0) || !std::isfinite(cfg.rangeStdRel)) throw BadInput("--range-std-rel must be >= 0");
    if (cfg.da.jcbbMaxObs < 1) throw BadInput("--jcbb-max-obs must be >= 1");
    if (!(cfg.rangeBiasStd >= 0) || !std::isfinite(cfg.rangeBiasStd)) throw BadInput("--range-bias-std must be >= 0");
    const bool calibrationGiven = app.get_option("--odo-calibration")->count() > 0;
    if (!(calibrationAuto >= 0)) throw BadInput("--odo-calibration-auto must be >= 0");
    if (cfg.odometryCalibration.enabled && cfg.robot != slam::RobotModel::Unicycle)
      throw BadInput("--odo-calibration: only with --robot unicycle (the point robot's heading is not estimated)");
    run.config() = {{"rawlog", rawlog},
                    {"association", association},
                    {"robot", robot},
                    {"range_std", cfg.rangeStd},
                    {"bearing_std_deg", cfg.bearingStdDeg},
                    {"use_obs_noise", cfg.useObservationNoise},
                    {"gate", cfg.da.gateProb},
                    {"new_landmark_prob", cfg.da.newLandmarkProb},
                    {"known_gate", cfg.knownGateProb},
                    {"jcbb_max_obs", cfg.da.jcbbMaxObs},
                    {"jcbb_max_nodes", cfg.da.jcbbMaxNodes},
                    {"max_range", cfg.maxRange},
                    {"fov_deg", fovDeg},
                    {"visibility_sigmas", cfg.visibilitySigmas},
                    {"use_odo_cov", cfg.useOdometryCovariance},
                    {"odo_alpha", alphaText},
                    {"no_odo_std", cfg.noOdometryStdXY},
                    {"no_odo_std_yaw_deg", cfg.noOdometryStdYawDeg},
                    {"gt_positions_only", gtPositionsOnly},
                    {"joseph", cfg.josephUpdate},
                    {"huber", cfg.huberThreshold},
                    {"iterations", cfg.iterations},
                    {"adaptive_motion", cfg.adaptiveMotionNoise},
                    {"adaptive_motion_memory", cfg.adaptiveMotionMemory},
                    {"adaptive_motion_min", cfg.adaptiveMotionMin},
                    {"range_bias_std", cfg.rangeBiasStd},
                    {"odo_calibration", cfg.odometryCalibration.enabled},
                    {"odo_calibration_auto", calibrationAuto}};

    bool gtByIndex = false;
    std::vector<StampedPose2> gt;
    if (!gtFile.empty()) {
      run.addInput(gtFile);
      gt = readGtPath(gtFile, gtByIndex);
      if (gt.empty()) throwBadInput(gtFile, "no poses");
      std::sort(gt.begin(), gt.end(), [](const StampedPose2& a, const StampedPose2& b) { return a.t < b.t; });
    }
    std::vector<Landmark> gtLm;
    if (!gtLmFile.empty()) {
      run.addInput(gtLmFile);
      gtLm = readGtLandmarks(gtLmFile);
      if (gtLm.empty()) throwBadInput(gtLmFile, "no landmarks");
    }
    std::vector<io::RawlogStep> steps = io::readRawlog(rawlog);
    if (steps.empty()) throwBadInput(rawlog, "no steps");
    if (const auto note = io::projectToPlane(steps, rawlog, forcePlanar).projectionNote(); !note.empty()) run.warn(note);
    size_t nObs = 0, withOdo = 0, withIds = 0;
    for (const auto& s : steps) {
      withOdo += s.odometry.has_value();
      for (const auto& l : s.landmarks)
        for (const auto& it : l.items) {
          ++nObs;
          withIds += it.id >= 0;
        }
    }
    if (nObs == 0) throwBadInput(rawlog, "no range-bearing observations (CObservationBearingRange) in the rawlog");
    if (cfg.association == Association::Known && withIds == 0)
      throwBadInput(rawlog, "the observations carry no landmark ids: use --association nn or jcbb");
    if (withOdo == 0)
      run.warn(rawlog + ": no odometry in the rawlog: every step is a zero motion with sigma " +
               formatNumber(cfg.noOdometryStdXY) + " m / " + formatNumber(cfg.noOdometryStdYawDeg) + " deg");

    // Ground truth at step k (time, or index for MRPT's path files).
    auto truthAt = [&](size_t k) -> std::optional<Pose2> {
      if (gt.empty()) return std::nullopt;
      if (gtByIndex) return k < gt.size() ? std::optional<Pose2>(gt[k].pose) : std::nullopt;
      return gtAt(gt, steps[k].t, maxDt);
    };
    Pose2 x0;
    if (!initText.empty()) {
      const auto v = app::parseNumbers(initText, 3, "--init");
      x0 = {v[0], v[1], wrapAngle(v[2])};
    } else if (!gt.empty() && !gtPositionsOnly) {
      auto g = gtByIndex ? std::optional<Pose2>(gt.front().pose) : gtAt(gt, steps.front().t, 0.5);
      x0 = g ? *g : gt.front().pose;
    }
    // MRPT's robot-path files list the pose before the first action, then one per step.
    const size_t gtOffset = gtByIndex && gt.size() == steps.size() + 1 ? 1 : 0;

    { EkfSlam probe(cfg); }  // the configuration is valid (throws BadInput otherwise)
    if (app::stopAfterCheck("amr-slam")) return kExitOk;
    // One pass of the filter over the rawlog; steps.csv's rows are kept until the pass that is written is known.
    struct FilterPass {
      std::unique_ptr<EkfSlam> slam;
      std::vector<std::vector<double>> rows;
      std::vector<StampedPose2> traj, gtMatched, estMatched;
      std::vector<ObservationRecord> recs;
      size_t noOdo = 0, rejected = 0, unassociated = 0, nodeLimitSteps = 0, neesN = 0, nonFinite = 0;
      double neesSum = 0, msSum = 0, msMax = 0, nisSum = 0;
      long nisDof = 0;
      double nisPerDof() const { return nisDof > 0 ? nisSum / double(nisDof) : std::nan(""); }
    };
    auto runFilter = [&](const EkfSlamConfig& c) {
      FilterPass fp;
      fp.slam = std::make_unique<EkfSlam>(c);
      EkfSlam& slam = *fp.slam;
      slam.reset(x0);
      Progress progress("amr-slam", steps.size());
      for (size_t k = 0; k < steps.size(); ++k) {
        const io::RawlogStep& s = steps[k];
        const auto t0 = std::chrono::steady_clock::now();
        const Eigen::Matrix3d* C = s.odometry && s.odometry->covariance ? &*s.odometry->covariance : nullptr;
        // The initial pose is the pose at the first step: a first step without odometry is no motion at all.
        if (k == 0 && !s.odometry) {
          ++fp.noOdo;
        } else if (!slam.predict(s.odometry ? &s.odometry->delta : nullptr, C)) {
          ++fp.noOdo;
        }
        SlamStepStats tot;
        tot.nis = 0;
        std::vector<std::pair<const io::RangeBearingScan*, std::vector<int>>> decided;
        for (const auto& o : s.landmarks) {
          std::vector<localization::RangeBearingObs> obs;
          for (const auto& it : o.items) obs.push_back({it.id, it.range, it.bearing, it.covariance});
          const SlamStepStats st =
              slam.update(obs, o.sensorPose, o.rangeStd, o.bearingStd, o.maxRange, o.fieldOfView);
          tot.observations += st.observations;
          tot.rejected += st.rejected;
          tot.associated += st.associated;
          tot.newLandmarks += st.newLandmarks;
          tot.unassociated += st.unassociated;
          tot.dof += st.dof;
          if (st.dof > 0) tot.nis += st.nis, fp.nisSum += st.nis, fp.nisDof += st.dof;
          tot.jcbbNodes += st.jcbbNodes;
          tot.jcbbNodeLimit = tot.jcbbNodeLimit || st.jcbbNodeLimit;
          decided.push_back({&o, st.landmarkIds});
        }
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        fp.msSum += ms;
        fp.msMax = std::max(fp.msMax, ms);
        if (!slam.healthy()) ++fp.nonFinite;
        fp.rejected += size_t(tot.rejected);
        fp.unassociated += size_t(tot.unassociated);
        fp.nodeLimitSteps += tot.jcbbNodeLimit;
        const Pose2 x = slam.pose();
        const Eigen::Matrix3d P = slam.poseCovariance();
        fp.traj.push_back({s.t, x});
        double gtErr = std::nan(""), ne = std::nan("");
        const auto g = truthAt(k + gtOffset);
        if (g && gtPositionsOnly) {
          fp.gtMatched.push_back({s.t, *g});
          fp.estMatched.push_back({s.t, x});
        } else if (g) {
          gtErr = std::hypot(x.x - g->x, x.y - g->y);
          const double key = gtByIndex ? double(k) : s.t;  // MRPT's logs may repeat one stamp
          fp.gtMatched.push_back({key, *g});
          fp.estMatched.push_back({key, x});
          try {
            ne = cfg.robot == RobotModel::Unicycle
                     ? poseNees(x, *g, P)
                     : nees(Eigen::Vector2d(x.x - g->x, x.y - g->y), Eigen::Matrix2d(P.topLeftCorner<2, 2>()));
          } catch (const std::invalid_argument&) {  // a singular covariance (e.g. the start) has no NEES
          }
          if (std::isfinite(ne)) fp.neesSum += ne, ++fp.neesN;
        }
        // Association records: the true landmark from the id when the log has ids, else from the geometry.
        for (const auto& [o, ids] : decided)
          for (size_t j = 0; j < o->items.size(); ++j) {
            int truth = -1;
            const auto& it = o->items[j];
            if (withIds > 0) {
              truth = it.id;
            } else if (g && !gtLm.empty() && std::isfinite(it.range) && std::isfinite(it.bearing)) {
              truth = trueLandmarkOf({it.id, it.range, it.bearing}, *g, o->sensorPose, gtLm, truthGate);
            }
            fp.recs.push_back({truth, ids[j]});
          }
        fp.rows.push_back({s.t, x.x, x.y, x.yaw, P(0, 0), P(0, 1), P(0, 2), P(1, 1), P(1, 2), P(2, 2),
                 double(slam.landmarkCount()), double(tot.observations), double(tot.associated),
                 double(tot.newLandmarks), double(tot.unassociated), double(tot.rejected),
                 tot.dof > 0 ? tot.nis : std::nan(""), double(tot.dof), double(tot.jcbbNodes),
                 tot.jcbbNodeLimit ? 1.0 : 0.0, gtErr, ne, ms});
        progress.update(k + 1);
      }
      progress.finish();
      return fp;
    };

    FilterPass pass = runFilter(cfg);
    // Model selection by the innovations: a mean NIS/dof above --odo-calibration-auto says the motion model is
    // wrong by more than noise (MRCLAM Datasets 2-7: 0.5-1.5; Dataset 9, whose odometry over-states turns 1.6x:
    // 3.1-5.3). The rawlog is then run again with the odometry scales as states, and the pass whose innovations
    // fit better is kept.
    nlohmann::json autoCalibration;
    if (calibrationAuto > 0 && !calibrationGiven && cfg.robot == RobotModel::Unicycle && withOdo > 0 &&
        pass.nisPerDof() > calibrationAuto) {
      EkfSlamConfig withScales = cfg;
      withScales.odometryCalibration.enabled = true;
      FilterPass second = runFilter(withScales);
      const bool better = second.nisPerDof() < pass.nisPerDof();
      autoCalibration = {{"nis_per_dof_without", pass.nisPerDof()},
                         {"nis_per_dof_with", second.nisPerDof()},
                         {"used", better}};
      char v[96];
      std::snprintf(v, sizeof v, "mean NIS/dof %.2f > %.2f: ran again with the odometry scales (NIS/dof %.2f)",
                    pass.nisPerDof(), calibrationAuto, second.nisPerDof());
      run.warn(std::string(v) + (better ? ", keeping that run (--odo-calibration)" : ", not better: kept the first"));
      if (better) pass = std::move(second), cfg = withScales;
    }
    EkfSlam& slam = *pass.slam;
    slam.covarianceGuard().report(run);
    CsvWriter csv(run.path("steps.csv"),
                  {"t", "x", "y", "yaw", "cov_xx", "cov_xy", "cov_xyaw", "cov_yy", "cov_yyaw", "cov_yawyaw",
                   "landmarks", "observations", "associated", "new_landmarks", "unassociated", "rejected", "nis",
                   "nis_dof", "jcbb_nodes", "jcbb_node_limit", "gt_err", "nees", "step_ms"});
    for (const auto& r : pass.rows) csv.row(r);
    const auto &traj = pass.traj, &gtMatched = pass.gtMatched, &estMatched = pass.estMatched;
    const auto& recs = pass.recs;
    const size_t noOdo = pass.noOdo, rejected = pass.rejected, unassociated = pass.unassociated,
                 nodeLimitSteps = pass.nodeLimitSteps, neesN = pass.neesN, nonFinite = pass.nonFinite;
    const double neesSum = pass.neesSum, msSum = pass.msSum, msMax = pass.msMax;
    const double nisPerDof = pass.nisPerDof();
    // (A consistent filter gives ~1 over thousands of dof; see the model selection above.)
    if (nisPerDof > kInconsistentNisPerDof && !cfg.odometryCalibration.enabled && autoCalibration.is_null()) {
      char v[32];
      std::snprintf(v, sizeof v, "%.2f", nisPerDof);
      run.warn(std::string("mean NIS/dof ") + v +
               ": the innovations are larger than the filter expects; if the odometry's turns or distances are off "
               "by a factor, --odo-calibration learns it");
    }
    if (nonFinite > 0) run.warn("the filter state was not finite/symmetric at " + std::to_string(nonFinite) + " steps");
    if (nodeLimitSteps > 0)
      run.warn("JCBB hit its node limit (--jcbb-max-nodes " + std::to_string(cfg.da.jcbbMaxNodes) + ") at " +
               std::to_string(nodeLimitSteps) + " steps: the best hypothesis found so far was used");

    writeTum(run.path("trajectory.tum"), traj);
    run.addOutput("trajectory.tum");
    csv.commit();
    run.addOutput("steps.csv");
    const auto lms = slam.landmarks();
    {
      CsvWriter lc(run.path("landmarks.csv"), {"id", "x", "y", "var_xx", "var_xy", "var_yy"});
      for (const auto& l : lms) lc.row({double(l.id), l.m(0), l.m(1), l.P(0, 0), l.P(0, 1), l.P(1, 1)});
      lc.commit();
      run.addOutput("landmarks.csv");
    }
    auto& m = run.metrics();
    m["steps"] = steps.size();
    m["observations"] = nObs;
    m["landmarks"] = lms.size();
    m["rejected_observations"] = rejected;
    m["unassociated_observations"] = unassociated;
    m["steps_without_odometry"] = noOdo;
    m["jcbb_node_limit_steps"] = nodeLimitSteps;
    m["unhealthy_steps"] = nonFinite;
    m["motion_noise_scale"] = slam.motionNoiseScale();
    m["nis_per_dof"] = nisPerDof;
    m["range_bias_m"] = slam.rangeBias();
    m["odometry_scales"] = {slam.odometryScales()(0), slam.odometryScales()(1)};
    m["odometry_calibration_used"] = cfg.odometryCalibration.enabled;
    if (!autoCalibration.is_null()) m["odometry_calibration_auto"] = autoCalibration;
    m["range_bias_std_m"] = std::sqrt(slam.rangeBiasVariance());
    m["step_ms_mean"] = msSum / double(steps.size());
    m["step_ms_max"] = msMax;
    m["final_pose"] = {traj.back().pose.x, traj.back().pose.y, traj.back().pose.yaw};
    std::cout << "steps " << steps.size() << ", landmarks " << lms.size() << ", mean step "
              << msSum / double(steps.size()) << " ms\n";
    std::optional<eval::TrajectoryMetrics> tm;
    if (estMatched.size() >= 2) {
      eval::TrajectoryOptions to;
      to.maxDt = 1e-6;  // estMatched and gtMatched share stamps (step indices for MRPT's path files)
      tm = eval::evaluateTrajectory(estMatched, gtMatched, to);
      to.align = eval::Alignment::None;
      const auto un = eval::evaluateTrajectory(estMatched, gtMatched, to);
      m["ate_rmse_m"] = tm->ateRmse;
      m["gt_matched_steps"] = tm->matched;
      std::cout << "ATE RMSE " << tm->ateRmse << " m (SE(2)-aligned)";
      if (gtPositionsOnly) {
        m["ate_mean_m"] = tm->ateMean;
        m["ate_median_m"] = tm->ateMedian;
        m["ate_max_m"] = tm->ateMax;
        std::cout << ", median " << tm->ateMedian << " m, max " << tm->ateMax << " m (" << tm->matched << " positions)";
      } else {
        m["ate_rmse_unaligned_m"] = un.ateRmse;
        std::cout << ", " << un.ateRmse << " m unaligned";
      }
      if (neesN > 0) {
        const int dof = cfg.robot == RobotModel::Unicycle ? 3 : 2;
        const auto band = averageNeesBand(dof, neesN, 0.05);
        m["nees_mean"] = neesSum / double(neesN);
        m["nees_dof"] = dof;
        m["nees_band95"] = {band.first, band.second};
        std::cout << ", mean NEES " << neesSum / double(neesN) << " (" << dof << " dof)";
      }
      std::cout << "\n";
    }
    if (!gtLm.empty()) {
      std::vector<Landmark> est;
      for (const auto& l : lms) est.push_back({l.id, l.m(0), l.m(1)});
      eval::LandmarkOptions lo;
      lo.useIds = withIds > 0 && cfg.association == Association::Known;  // nn / jcbb number their own landmarks
      lo.align = eval::Alignment::None;
      const auto lm0 = eval::evaluateLandmarks(est, gtLm, lo);
      lo.align = eval::Alignment::SE2;
      const auto lm1 = eval::evaluateLandmarks(est, gtLm, lo);
      lo.withScale = lo.useIds;
      const auto lm2 = eval::evaluateLandmarks(est, gtLm, lo);
      m["landmark_rmse_m"] = lm0.rmse;
      m["landmark_mean_m"] = lm0.mean;
      m["landmark_max_m"] = lm0.max;
      m["landmark_rmse_aligned_m"] = lm1.rmse;
      if (lo.useIds) {  // the map's shape without its scale: a range scale error shows as a scale, not as RMSE
        m["landmark_rmse_similarity_m"] = lm2.rmse;
        m["landmark_map_scale"] = lm2.scale;
      }
      // OSPA (no ids: duplicates and spurious landmarks count), the map aligned by the path's ATE alignment when
      // there is a reference path (the map lives in its frame), else by the map's own alignment.
      lo.withScale = false;
      if (tm && !gtPositionsOnly) lo.transform = tm->alignment;
      const eval::OspaMetrics om = (lo.transform ? eval::evaluateLandmarks(est, gtLm, lo) : lm1).ospa;
      m["landmark_ospa_m"] = om.ospa;
      m["landmark_ospa_localisation_m"] = om.localisation;
      m["landmark_ospa_cardinality_m"] = om.cardinality;
      m["landmark_ospa_cutoff_m"] = lo.ospaCutoff;
      m["landmark_ospa_alignment"] = lo.transform ? "path" : "map";
      m["landmarks_within_cutoff"] = om.within;
      m["landmark_rmse_within_cutoff_m"] = om.withinRmse;
      m["landmarks_matched"] = lm0.matched;
      m["landmarks_missing"] = lm0.missing;
      m["landmarks_spurious"] = lm0.spurious;
      std::cout << "landmark RMSE " << lm0.rmse << " m (mean " << lm0.mean << ", " << lm1.rmse << " aligned), matched "
                << lm0.matched << ", missing " << lm0.missing << ", spurious " << lm0.spurious << ", OSPA " << om.ospa << " m\n";
    }
    if (withIds > 0 || (!gtLm.empty() && !gt.empty())) {
      const AssociationScore sc = scoreAssociation(recs);
      m["association_precision"] = sc.precision;
      m["association_recall"] = sc.recall;
      m["association_scored_observations"] = sc.observations;
      m["duplicate_landmarks"] = sc.duplicates;
      std::cout << "association precision " << sc.precision << ", recall " << sc.recall << " (" << sc.observations
                << " observations), duplicates " << sc.duplicates << "\n";
    }

    // Picture: ground truth (green path, blue landmarks), estimate (red path, landmarks with 3-sigma ellipses).
    double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
    auto grow = [&](double x, double y) {
      if (!std::isfinite(x) || !std::isfinite(y)) return;
      xmin = std::min(xmin, x), ymin = std::min(ymin, y), xmax = std::max(xmax, x), ymax = std::max(ymax, y);
    };
    // A positions-only reference (GPS) in its own frame: every fix, mapped into the map frame by the inverse of
    // the alignment, as dots (it has gaps and jumps).
    std::vector<StampedPose2> gtDrawn = gtMatched;
    if (gtPositionsOnly) {
      gtDrawn.clear();
      const Pose2 inv = tm ? tm->alignment.inverse() : Pose2{};
      for (const auto& p : gt) gtDrawn.push_back({p.t, inv.compose(p.pose)});
    }
    for (const auto& p : traj) grow(p.pose.x, p.pose.y);
    for (const auto& p : gtDrawn) grow(p.pose.x, p.pose.y);
    for (const auto& l : lms) grow(l.m(0), l.m(1));
    for (const auto& l : gtLm) grow(l.x, l.y);
    if (xmin > xmax) xmin = ymin = -1, xmax = ymax = 1;
    const double res = std::max(0.01, std::max(xmax - xmin, ymax - ymin) / 1000.0);
    maps::OccupancyGrid grid(int((xmax - xmin) / res) + 41, int((ymax - ymin) / res) + 41, res,
                             Pose2{xmin - 20 * res, ymin - 20 * res, 0}, maps::OccupancyGrid::kFree);
    maps::MapCanvas canvas(grid, 1);
    auto pts = [](const std::vector<StampedPose2>& v) {
      std::vector<cv::Point2d> out;
      for (const auto& p : v) out.push_back({p.pose.x, p.pose.y});
      return out;
    };
    if (gtPositionsOnly) {
      for (const auto& p : gtDrawn) canvas.circle(p.pose.x, p.pose.y, 1.5, maps::MapCanvas::color("green"));
    } else if (!gtMatched.empty()) {
      canvas.polyline(pts(gtMatched), maps::MapCanvas::color("green"), 1);
    }
    canvas.polyline(pts(traj), maps::MapCanvas::color("red"), 1);
    for (const auto& l : gtLm) canvas.circle(l.x, l.y, 3, maps::MapCanvas::color("blue"));
    for (const auto& l : lms) {
      canvas.ellipse(l.m(0), l.m(1), l.P(0, 0), l.P(0, 1), l.P(1, 1), 3, maps::MapCanvas::color("red"));
      canvas.circle(l.m(0), l.m(1), 2, maps::MapCanvas::color("red"));
    }
    std::vector<std::pair<std::string, cv::Scalar>> legend = {{"estimate (landmarks: 3 sigma)", maps::MapCanvas::color("red")}};
    if (gtPositionsOnly && !gt.empty()) {
      legend.push_back({tm ? "reference positions (SE(2)-aligned to the estimate)" : "reference positions (not aligned)",
                        maps::MapCanvas::color("green")});
    } else if (!gtMatched.empty() || !gtLm.empty()) {
      legend.push_back({"ground truth", maps::MapCanvas::color("green")});
    }
    canvas.legend(legend);
    canvas.save(run.path("slam.png"));
    run.addOutput("slam.png");
    run.finish(0);
    return 0;
  });
}
