// amr-localize: EKF localization of an MRPT rawlog against an occupancy grid (range scans) and/or a
// landmark map (range-bearing), writing the run-log format (trajectory.tum, steps.csv, run.json, PNG).
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "amr/core/app.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr/core/progress.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/tum.hpp"
#include "amr/io/planarity.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/core/consistency.hpp"
#include "amr/localization/ekf_localization.hpp"
#include "amr/localization/localization_run.hpp"
#include "amr/localization/rawlog_scan.hpp"
#include "amr/maps/map_canvas.hpp"
#include "amr/maps/map_io.hpp"

using namespace amr;
using namespace amr::localization;

int main(int argc, char** argv) {
  CLI::App app{"EKF localization of a rawlog on an occupancy grid (laser scans) and/or a landmark map"};
  app::setupApp(app);
  app::addCheckFlag(app);
  std::string rawlog, mapFile, outDir, lmFile, initText, initStdText = "0.1,0.1,5", integ = "exact", gtFile;
  std::string offsetText, alphaText = "0.01,0.0005,0.001,0.01", floorText = "0.05,3", association = "known";
  std::string calibStdText = "0.03,0.1";
  EkfConfig cfg = defaultEkfConfig();
  bool useOdoCov = false, gtByIndex = false;
  int ellipseEvery = 0;
  double unknownGap = 0;
  int minBlob = 0;
  std::string otherFile, otherLabel = "other", modelText = "field";
  double fieldMax = 1.0, fieldUnknown = 2.0;
  bool noRecovery = false;
  app.add_option("--rawlog", rawlog, "Input MRPT rawlog (.rawlog, .rawlog.gz)")->required();
  bool forcePlanar = false;
  app.add_flag("--force-planar", forcePlanar,
               "A rawlog whose odometry leaves the plane (z, pitch, roll): use its planar part instead of refusing it");
  app.add_option("--map", mapFile, "Occupancy grid (image, YAML, .gridmap[.gz], .map) for the scan update");
  app.add_option("-o,--output", outDir, "Output directory")->required();
  app.add_option("--landmarks", lmFile, "Landmark map CSV id,x,y for the range-bearing update");
  app.add_option("--init", initText,
                 "Initial pose x,y,yaw_rad, or 'global': a global initialisation on the map (default: the first "
                 "ground-truth pose, else global)");
  app.add_option("--init-std", initStdText,
                 "Initial std sx,sy,syaw_deg (wider than 0.2 m or 8.6 deg: the first scans are also searched within "
                 "2 sigma)")->capture_default_str();
  app.add_option("--init-offset", offsetText, "Perturb the initial pose by dx,dy,dyaw_deg (tests of convergence)");
  app.add_option("--integration", integ, "Process model discretisation: euler | rk2 | exact")->capture_default_str();
  app.add_option("--gt", gtFile, "Ground truth TUM file (ATE, NEES)");
  app.add_flag("--gt-by-index", gtByIndex, "Match ground-truth row k to rawlog step k (logs without usable times)");
  app.add_option("--odo-alpha", alphaText, "Odometry noise a1,a2,a3,a4: var(ds)=a1 ds^2+a2 dth^2, var(dth)=a3 ds^2+a4 dth^2")
      ->capture_default_str();
  app.add_option("--odo-floor", floorText, "Per-step odometry noise floor sxy_m,syaw_deg")->capture_default_str();
  app.add_flag("--odo-cov", useOdoCov, "Motion noise from the rawlog's odometry covariance (instead of --odo-alpha/--odo-floor) where present");
  app.add_option("--model", modelText, "Scan measurement model: field (endpoint on a smooth signed distance field) | raycast")
      ->capture_default_str();
  app.add_option("--field-std", cfg.scan.fieldStd, "field: sigma of an endpoint's distance to the surface (m)")
      ->capture_default_str();
  app.add_option("--field-max", fieldMax, "field: distances clamped at this (m); farther endpoints are outliers")
      ->capture_default_str();
  app.add_option("--field-unknown", fieldUnknown,
                 "field: unknown regions wider than twice this many cells are surfaces (negative: never)")
      ->capture_default_str();
  app.add_flag("--learn-field-bias,!--no-learn-field-bias", cfg.scan.learnFieldBias,
               "field: learn where endpoints lie relative to the border cells' centres (default on)");
  app.add_flag("--learn-range-bias,!--no-learn-range-bias", cfg.scan.learnRangeBias,
               "field: with --learn-field-bias, also learn a range bias, told apart by the beams' incidence (default on)");
  app.add_flag("--no-recovery", noRecovery,
               "Do not re-localize by a correlative search when the scan track is lost (nor re-gate starved landmarks)");
  app.add_option("--range-std", cfg.scan.rangeStd, "Range noise sigma (m); each beam adds the scan's measured roughness unless --no-roughness")->capture_default_str();
  app.add_option("--range-std-rel", cfg.scan.rangeStdRel, "Range noise, fraction of the range")->capture_default_str();
  app.add_option("--hit-offset", cfg.scan.hitOffset, "m added to predicted hits (maps from scans: ~half a cell)")
      ->capture_default_str();
  app.add_option("--unknown-gap", unknownGap, "Unknown cells within this many cells of free space count as free (maps from scans)")
      ->capture_default_str();
  app.add_option("--min-obstacle-cells", minBlob, "Occupied blobs smaller than this are ignored (people/noise in maps from scans)")
      ->capture_default_str();
  app.add_option("--numeric-jacobian", cfg.scan.numericJacobianStep,
                 "> 0: Jacobians by central differences of the ray cast with this step (m, rad)")
      ->capture_default_str();
  app.add_option("--yaw-search", cfg.scan.yawSearch, "Try the prior heading +-1..N sigmas before iterating (0 = off)")
      ->capture_default_str();
  app.add_option("--search-inliers", cfg.scan.searchInlierFraction,
                 "Run the multi-start only when fewer than this fraction of the beams fit the prior (> 1: always)")
      ->capture_default_str();
  bool noPositionSearch = false;
  app.add_flag("--position-search", cfg.scan.positionSearch, "--yaw-search also along x and y (default)");
  app.add_flag("--no-position-search", noPositionSearch, "--yaw-search in heading only");
  bool noRoughness = false;
  app.add_flag("--no-roughness", noRoughness,
               "Do not add the measured surface roughness at a beam (second difference of the scan) to its variance");
  bool keepDepthEdges = false, keepBehindSurface = false;
  app.add_flag("--keep-behind-surface", keepBehindSurface,
               "Likelihood field: keep endpoints whose ray crossed an obstacle (rejected by default as behind_surface)");
  app.add_flag("--keep-depth-edges", keepDepthEdges,
               "Do not reject beams on a silhouette of the measured scan (a neighbour jumps by more than a surface allows)");
  std::string scanInfo = "residuals";
  app.add_option("--scan-information", scanInfo,
                 "Likelihood field: a scan's information from --field-std (beams independent) or from its residuals "
                 "and the surfaces' offsets in the map (residuals; split covariance intersection)")
      ->check(CLI::IsMember({"field-std", "residuals"}))
      ->capture_default_str();
  app.add_option("--map-error-std", cfg.scan.mapErrorStd,
                 "m: with --scan-information residuals, sigma of a surface's position in the map (< 0: learnt, from cell / sqrt(12))")
      ->capture_default_str();
  app.add_option("--beams", cfg.scan.maxBeams, "Beams used per scan (0 = all)")->capture_default_str();
  app.add_option("--beam-step", cfg.scan.beamStep, "Use every k-th beam before --beams")->capture_default_str();
  app.add_option("--gate", cfg.scan.gateProb, "Per-beam chi-square gate probability")->capture_default_str();
  app.add_option("--iterations", cfg.scan.iterations, "IEKF iterations per scan")->capture_default_str();
  app.add_option("--convergence", cfg.scan.convergence, "IEKF: stop when an iterate moves less than this (m, rad)")
      ->capture_default_str();
  app.add_option("--search-stride", cfg.scan.searchBeamStride,
                 "Multi-start candidates scored on every N-th beam (the chosen start on all)")
      ->capture_default_str();
  app.add_option("--min-incidence", cfg.scan.minIncidence, "Reject beams with |cos(incidence)| below")->capture_default_str();
  app.add_option("--association", association, "Landmarks: known | nn | jcbb")->capture_default_str();
  app.add_option("--lm-range-std", cfg.landmarks.rangeStd, "Landmark range sigma (m) if the rawlog has none")
      ->capture_default_str();
  app.add_option("--lm-bearing-std-deg", cfg.landmarks.bearingStdDeg, "Landmark bearing sigma (deg) if none")
      ->capture_default_str();
  app.add_option("--lm-range-std-rel", cfg.landmarks.rangeStdRel,
                 "Landmark range sigma grows by this fraction of the range (added in quadrature to the declared sigma; "
                 "measurements with their own covariance keep it)")
      ->capture_default_str();
  int recoveryTrial = LocalizationRunOptions{}.recoveryTrialScans;
  app.add_option("--recovery-trial", recoveryTrial,
                 "Keep the estimate a scan recovery replaced running beside it for this many scans, and bring it back "
                 "if it explains them better (0 = a recovery is final)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  double basinCheck = LocalizationRunOptions{}.basinCheckFactor;
  app.add_option("--basin-check", basinCheck,
                 "Redo a scan update from a correlative search within 2.5 sigma of the prior when its fit costs more per "
                 "beam than this many times the run's usual (a wrong local minimum; 0 = off)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& v) {
            char* end = nullptr;
            const double f = std::strtod(v.c_str(), &end);
            return end != v.c_str() && *end == '\0' && f >= 0 ? std::string() : "'" + v + "' is not a number >= 0";
          },
          ""));
  bool noAdaptiveMotion = false;
  app.add_flag("--no-adaptive-motion", noAdaptiveMotion,
               "Keep the motion noise as given instead of scaling it to the updates (scan corrections, known-id landmark NIS)");
  app.add_flag("--odo-calibration,!--no-odo-calibration", cfg.odometryCalibration.enabled,
               "Learn scale factors of the odometry's translation and rotation online (augmented EKF)")
      ->capture_default_str();
  app.add_option("--odo-calibration-std", calibStdText, "Prior sigmas of the translation and rotation scales")
      ->capture_default_str();
  app.add_option("--odo-calibration-drift", cfg.odometryCalibration.driftStd,
                 "Random walk of the odometry scales per sqrt(m) travelled / sqrt(rad) turned")
      ->capture_default_str();
  bool lmIgnoreObsNoise = false;
  app.add_flag("--lm-ignore-obs-noise", lmIgnoreObsNoise, "Use --lm-range-std/--lm-bearing-std-deg even where the rawlog has sigmas");
  app.add_option("--divergence-steps", cfg.divergenceSteps, "Warn when the NIS stays above its bound this long")
      ->capture_default_str();
  app.add_option("--other", otherFile, "Another trajectory (TUM) to draw in the PNG, e.g. pf-localization's");
  app.add_option("--other-label", otherLabel, "Legend label of --other")->capture_default_str();
  app.add_option("--ellipse-every", ellipseEvery, "Covariance ellipse every N steps in the PNG (0 = auto)");

  return app::guardedMain(app, argc, argv, [&]() -> int {
    cfg.integration = parseIntegration(integ);
    if (noPositionSearch) cfg.scan.positionSearch = false;
    if (modelText == "field")
      cfg.scan.model = ScanMeasurement::LikelihoodField;
    else if (modelText == "raycast")
      cfg.scan.model = ScanMeasurement::RayCast;
    else
      throw BadInput("--model: '" + modelText + "' is not one of field, raycast");
    if (!(cfg.scan.fieldStd > 0) || !(fieldMax > 0)) throw BadInput("--field-std and --field-max must be > 0");
    if (!std::isfinite(fieldUnknown)) throw BadInput("--field-unknown must be a number");
    if (!(cfg.scan.convergence >= 0)) throw BadInput("--convergence must be >= 0");
    if (cfg.scan.searchBeamStride < 1) throw BadInput("--search-stride must be >= 1");
    if (!std::isfinite(cfg.scan.mapErrorStd)) throw BadInput("--map-error-std must be a finite number");
    {
      const auto c = app::parseNumbers(calibStdText, 2, "--odo-calibration-std");
      if (!(c[0] > 0) || !(c[1] > 0)) throw BadInput("--odo-calibration-std: values must be > 0");
      cfg.odometryCalibration.translationPriorStd = c[0];
      cfg.odometryCalibration.rotationPriorStd = c[1];
      if (!(cfg.odometryCalibration.driftStd >= 0) || !std::isfinite(cfg.odometryCalibration.driftStd))
        throw BadInput("--odo-calibration-drift must be >= 0");
    }
    cfg.scan.rejectDepthEdges = !keepDepthEdges;
    cfg.scan.rejectBehindSurface = !keepBehindSurface;
    cfg.scan.scanInformation =
        scanInfo == "residuals" ? ScanInformationModel::Residuals : ScanInformationModel::FieldStd;
    cfg.scan.roughness = !noRoughness;
    cfg.landmarks.association = parseAssociation(association);
    cfg.landmarks.useObservationNoise = !lmIgnoreObsNoise;
    {
      const auto a = app::parseNumbers(alphaText, 4, "--odo-alpha");
      const auto f = app::parseNumbers(floorText, 2, "--odo-floor");
      cfg.motion = {a[0], a[1], a[2], a[3], f[0] * f[0], std::pow(deg2rad(f[1]), 2)};
      for (double v : a)
        if (v < 0) throw BadInput("--odo-alpha: values must be >= 0");
    }
    if (mapFile.empty() && lmFile.empty()) throw BadInput("give --map (scan update) and/or --landmarks");
    if (cfg.scan.rangeStd <= 0) throw BadInput("--range-std must be > 0");
    RunLog run("amr-localize", argc, argv, outDir);
    run.addInput(rawlog);
    auto& jc = run.config();
    jc["integration"] = integ;
    jc["model"] = modelText;
    jc["field_std"] = cfg.scan.fieldStd;
    jc["field_max"] = fieldMax;
    jc["field_unknown_cells"] = fieldUnknown;
    jc["recovery"] = !noRecovery;
    jc["adaptive_motion"] = !noAdaptiveMotion;
    jc["basin_check"] = noRecovery ? 0.0 : basinCheck;
    jc["learn_field_bias"] = cfg.scan.learnFieldBias;
    jc["learn_range_bias"] = cfg.scan.learnRangeBias;
    jc["association"] = association;
    jc["range_std"] = cfg.scan.rangeStd;
    jc["beams"] = cfg.scan.maxBeams;
    jc["iterations"] = cfg.scan.iterations;
    jc["convergence"] = cfg.scan.convergence;
    jc["search_stride"] = cfg.scan.searchBeamStride;
    jc["gate"] = cfg.scan.gateProb;
    jc["hit_offset"] = cfg.scan.hitOffset;
    jc["yaw_search"] = cfg.scan.yawSearch;
    jc["position_search"] = cfg.scan.positionSearch;
    jc["search_inliers"] = cfg.scan.searchInlierFraction;
    jc["reject_depth_edges"] = cfg.scan.rejectDepthEdges;
    jc["reject_behind_surface"] = cfg.scan.rejectBehindSurface;
    jc["scan_information"] = scanInfo;
    jc["map_error_std"] = cfg.scan.mapErrorStd;
    jc["roughness"] = cfg.scan.roughness;
    jc["numeric_jacobian"] = cfg.scan.numericJacobianStep;
    jc["unknown_gap"] = unknownGap;
    jc["min_obstacle_cells"] = minBlob;
    jc["odo_alpha"] = alphaText;
    jc["odo_floor"] = floorText;
    jc["odo_calibration"] = cfg.odometryCalibration.enabled;
    jc["odo_calibration_std"] = calibStdText;
    jc["odo_calibration_drift"] = cfg.odometryCalibration.driftStd;

    std::optional<maps::OccupancyGrid> map;
    std::optional<RayCaster> caster;
    std::optional<LikelihoodField> field;
    if (!mapFile.empty()) {
      run.addInput(mapFile);
      map = maps::loadMap(mapFile);
      caster.emplace(*map, unknownGap, minBlob);
      field.emplace(*map, fieldMax, fieldUnknown);
    }
    std::optional<CorrelativeMatcher> matcher;
    if (field) matcher.emplace(*field, *map);
    std::optional<LandmarkMap> lms;
    if (!lmFile.empty()) {
      run.addInput(lmFile);
      lms = readLandmarks(lmFile);
    }
    std::vector<StampedPose2> gt;
    if (!gtFile.empty()) {
      run.addInput(gtFile);
      gt = readTum(gtFile);
      if (gt.empty()) throwBadInput(gtFile, "no poses");
      if (!gtByIndex)
        std::sort(gt.begin(), gt.end(), [](const StampedPose2& a, const StampedPose2& b) { return a.t < b.t; });
    }
    std::vector<io::RawlogStep> steps = io::readRawlog(rawlog);
    if (steps.empty()) throwBadInput(rawlog, "no steps");
    if (const auto note = io::projectToPlane(steps, rawlog, forcePlanar).projectionNote(); !note.empty()) run.warn(note);
    const auto gtAtSteps = groundTruthAtSteps(steps, gt, gtByIndex, gtFile + " against " + rawlog);
    size_t nScans = 0, nLm = 0;
    for (const auto& s : steps) {
      nScans += s.scans.size();
      nLm += s.landmarks.size();
    }
    if (map && nScans == 0) throwBadInput(rawlog, "a map was given but the rawlog has no range scans");
    if (lms && nLm == 0 && !map) throwBadInput(rawlog, "landmarks were given but the rawlog has no range-bearing observations");

    // Initial pose: --init, else the ground truth's first pose, else a global initialisation on the map (below,
    // once the filter is configured: its hypotheses are tracked by it).
    Pose2 x0;
    bool globalInit = false;
    if (!initText.empty() && initText != "global") {
      const auto v = app::parseNumbers(initText, 3, "--init");
      x0 = {v[0], v[1], wrapAngle(v[2])};
    } else if (!gt.empty() && initText.empty()) {
      x0 = gtAtSteps.front() ? *gtAtSteps.front() : gt.front().pose;
    } else if (matcher) {
      if (steps.front().scans.empty()) throwBadInput(rawlog, "no --init and the first step has no scan to initialise from");
      globalInit = true;
    } else if (initText == "global") {
      throw BadInput("--init global needs a --map with a scan model");
    } else {
      throw BadInput("--init x,y,yaw is required without --gt (or a --map for a global initialisation)");
    }
    const auto sd = app::parseNumbers(initStdText, 3, "--init-std");
    if (sd[0] <= 0 || sd[1] <= 0 || sd[2] <= 0) throw BadInput("--init-std: values must be > 0");
    const Eigen::Matrix3d P0 = Eigen::Vector3d(sd[0] * sd[0], sd[1] * sd[1], std::pow(deg2rad(sd[2]), 2)).asDiagonal();
    EkfLocalizer ekf(cfg, caster ? &*caster : nullptr, lms ? &*lms : nullptr);
    if (field && cfg.scan.model == ScanMeasurement::LikelihoodField) ekf.setLikelihoodField(&*field);
    LocalizationRunOptions ro;
    ro.useOdometryCovariance = useOdoCov;
    if (matcher && !noRecovery) ro.matcher = &*matcher;
    if (noRecovery) ro.landmarkRegateSteps = 0;
    ro.adaptiveMotionNoise = !noAdaptiveMotion;
    ro.basinCheckFactor = basinCheck;
    ro.recoveryTrialScans = recoveryTrial;
    if (globalInit) {
      if (Progress::enabled()) std::cerr << "amr-localize: no --init: searching the map for the first scan's pose\n";
      const GlobalInitialisation g = globalInitialisation(ekf, *matcher, steps, P0, ro);
      if (g.hypotheses == 0 || g.firstScore <= 0)
        throwBadInput(rawlog, "no --init, and the first scan matches nowhere on the map: give --init x,y,yaw");
      x0 = g.pose;
      run.metrics()["global_init_score"] = g.firstScore;
      run.metrics()["global_init_track_score"] = g.trackScore;
      run.metrics()["global_init_hypotheses"] = g.hypotheses;
      run.metrics()["global_init_rank"] = g.rank;
      run.warn("no --init: initial pose from a global correlative search of the first scan over the map, the best "
               "fit of its " + std::to_string(g.hypotheses) + " best places over the first steps: " +
               formatNumber(x0.x) + "," + formatNumber(x0.y) + "," + formatNumber(x0.yaw) + " (mean endpoint score " +
               formatNumber(g.trackScore) + "); give --init x,y,yaw if it is wrong");
    }
    if (!offsetText.empty()) {
      const auto o = app::parseNumbers(offsetText, 3, "--init-offset");
      x0 = {x0.x + o[0], x0.y + o[1], wrapAngle(x0.yaw + deg2rad(o[2]))};
    }
    if (map) {
      const int st = caster->stateAt(x0.x, x0.y);
      if (st == 3)
        throw BadInput(mapFile + ": the initial pose (" + std::to_string(x0.x) + ", " + std::to_string(x0.y) +
                       ") is outside the map");
      if (st == 1)
        throw BadInput(mapFile + ": the initial pose (" + std::to_string(x0.x) + ", " + std::to_string(x0.y) +
                       ") is inside an obstacle");
    }
    ekf.reset(x0, P0);
    if (app::stopAfterCheck("amr-localize")) return kExitOk;

    std::vector<std::string> cols = {"t", "x", "y", "yaw", "cov_xx", "cov_xy", "cov_xyaw", "cov_yy", "cov_yyaw",
                                     "cov_yawyaw", "nis", "nis_dof", "nis_bound", "beams_used", "beams_rejected"};
    for (int s = 1; s < int(BeamStatus::kCount); ++s) cols.push_back(std::string("rej_") + beamStatusName(BeamStatus(s)));
    cols.insert(cols.end(), {"landmarks_used", "landmarks_rejected", "diverging", "gt_err", "nees", "step_ms"});
    CsvWriter csv(run.path("steps.csv"), cols);

    std::vector<StampedPose2> traj;
    std::vector<Eigen::Matrix3d> covs;
    Progress progress("amr-localize", steps.size());
    const auto sum = runLocalization(ekf, steps, gtAtSteps, ro, [&](size_t k, const StepRecord& r) {
      traj.push_back({r.t, r.x});
      covs.push_back(r.P);
      if (r.divergenceStarted)
        run.warn("t=" + formatNumber(r.t) + " (step " + std::to_string(k) + "): NIS above its " +
                 formatNumber(cfg.nisBoundProb) + " bound for " + std::to_string(ekf.nisAboveCount()) +
                 " consecutive updates: the filter may be diverging");  // also to stderr
      const UpdateStats& main = r.scan.applied ? r.scan : r.landmarks;
      const double bound = main.dof > 0 ? chi2Quantile(cfg.nisBoundProb, main.dof) : std::nan("");
      const Eigen::Matrix3d& P = r.P;
      std::vector<double> row = {r.t, r.x.x, r.x.y, r.x.yaw, P(0, 0), P(0, 1), P(0, 2), P(1, 1), P(1, 2), P(2, 2),
                                 main.nis, double(main.dof), bound, double(r.scan.used), double(r.scan.rejected)};
      for (int st = 1; st < int(BeamStatus::kCount); ++st) row.push_back(r.scan.byStatus[size_t(st)]);
      row.insert(row.end(), {double(r.landmarks.used), double(r.landmarks.rejected), r.diverging ? 1.0 : 0.0,
                             r.gtErr, r.nees, r.ms});
      csv.row(row);
      progress.update(k + 1);
    });
    progress.finish();

    // Outputs.
    writeTum(run.path("trajectory.tum"), traj);
    run.addOutput("trajectory.tum");
    csv.commit();
    run.addOutput("steps.csv");
    auto& m = run.metrics();
    m["steps"] = steps.size();
    m["scans"] = nScans;
    m["scans_updated"] = sum.scansUpdated;
    m["beams_used"] = sum.beamsUsed;
    m["beams_rejected"] = sum.beamsRejected;
    m["step_ms_mean"] = sum.sumMs / double(steps.size());
    m["step_ms_max"] = sum.maxMs;
    m["divergence_episodes"] = sum.divergenceEpisodes;
    m["recoveries_scan"] = sum.scanRecoveries;
    m["recovery_searches"] = sum.recoveryTries;
    m["recoveries_reverted"] = sum.recoveriesReverted;
    m["wide_prior_searches"] = sum.widePriorSearches;
    m["wide_prior_starts"] = sum.widePriorStarts;
    m["basin_checks"] = sum.basinChecks;
    m["basin_moves"] = sum.basinMoves;
    m["recoveries_landmarks"] = sum.landmarkRecoveries;
    m["motion_noise_scale"] = sum.motionNoiseScale;
    if (std::isfinite(ekf.mapErrorStd())) m["map_error_std_m"] = ekf.mapErrorStd();  // learnt (--map-error-std < 0)
    m["odometry_scales"] = {sum.odometryScales(0), sum.odometryScales(1)};
    m["field_bias_m"] = sum.fieldBias;
    m["range_bias_m"] = sum.rangeBias;
    m["odometry_scales_std"] = {std::sqrt(sum.odometryScalesCov(0, 0)), std::sqrt(sum.odometryScalesCov(1, 1))};
    sum.covariance.report(run);
    if (useOdoCov) {
      m["odometry_covariance_steps"] = sum.odometryCovarianceSteps;
      if (sum.odometryCovarianceSteps == 0) run.warn("--odo-cov: the rawlog carries no odometry covariance; --odo-alpha/--odo-floor were used");
    }
    m["final_pose"] = {traj.back().pose.x, traj.back().pose.y, traj.back().pose.yaw};
    const TrackingError& err = sum.error;
    if (err.count() > 0) {
      const double ate = err.ateRmse();
      m["ate_rmse_m"] = ate;
      m["gt_matched_steps"] = err.count();
      if (err.neesCount() > 0) {
        const double avg = err.neesMean();
        const auto band = averageNeesBand(3, err.neesCount(), 0.05);
        m["nees_mean"] = avg;
        m["nees_band95"] = {band.first, band.second};
        m["nees_in_band"] = avg >= band.first && avg <= band.second;
      }
      std::cout << "ATE RMSE " << ate << " m over " << err.count() << " steps";
      if (err.neesCount() > 0) std::cout << ", mean NEES " << err.neesMean();
      std::cout << "\n";
    }
    std::cout << "steps " << steps.size() << ", mean step " << sum.sumMs / double(steps.size()) << " ms, beams used "
              << sum.beamsUsed << ", rejected " << sum.beamsRejected;
    if (cfg.odometryCalibration.enabled)
      std::cout << ", odometry scales " << sum.odometryScales(0) << " (translation) " << sum.odometryScales(1)
                << " (rotation)";
    std::cout << "\n";

    // Picture: the map (or a blank canvas around the landmarks and the path).
    maps::OccupancyGrid canvasGrid;
    if (map) {
      canvasGrid = *map;
    } else {
      double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
      auto grow = [&](double x, double y) {
        xmin = std::min(xmin, x), ymin = std::min(ymin, y), xmax = std::max(xmax, x), ymax = std::max(ymax, y);
      };
      for (const auto& p : traj) grow(p.pose.x, p.pose.y);
      for (const auto& g : gt) grow(g.pose.x, g.pose.y);
      if (lms)
        for (const auto& l : lms->landmarks) grow(l.x, l.y);
      const double res = std::max(0.02, std::max(xmax - xmin, ymax - ymin) / 1000.0);
      canvasGrid = maps::OccupancyGrid(int((xmax - xmin) / res) + 41, int((ymax - ymin) / res) + 41, res,
                                       Pose2{xmin - 20 * res, ymin - 20 * res, 0}, maps::OccupancyGrid::kFree);
    }
    maps::MapCanvas canvas(canvasGrid);
    if (lms)
      for (const auto& l : lms->landmarks) canvas.circle(l.x, l.y, 4, maps::MapCanvas::color("blue"));
    std::vector<cv::Point2d> est, gtp;
    for (const auto& p : traj) est.push_back({p.pose.x, p.pose.y});
    for (const auto& g : gt) gtp.push_back({g.pose.x, g.pose.y});
    jc["gt_by_index"] = gtByIndex;
    if (!gtp.empty()) canvas.polyline(gtp, maps::MapCanvas::color("green"), 2);
    std::vector<cv::Point2d> other;
    if (!otherFile.empty()) {
      for (const auto& p : readTum(otherFile)) other.push_back({p.pose.x, p.pose.y});
      canvas.polyline(other, maps::MapCanvas::color("magenta"), 2);
    }
    canvas.polyline(est, maps::MapCanvas::color("red"), 1);
    const size_t every = ellipseEvery > 0 ? size_t(ellipseEvery) : std::max<size_t>(1, traj.size() / 40);
    for (size_t i = 0; i < traj.size(); i += every)
      canvas.ellipse(traj[i].pose.x, traj[i].pose.y, covs[i](0, 0), covs[i](0, 1), covs[i](1, 1), 3,
                     maps::MapCanvas::color("orange"), 1);
    std::vector<std::pair<std::string, cv::Scalar>> legend = {{"EKF estimate", maps::MapCanvas::color("red")},
                                                              {"3-sigma ellipses", maps::MapCanvas::color("orange")}};
    if (!gtp.empty()) legend.insert(legend.begin(), {"ground truth", maps::MapCanvas::color("green")});
    if (lms) legend.push_back({"landmarks", maps::MapCanvas::color("blue")});
    if (!other.empty()) legend.push_back({otherLabel, maps::MapCanvas::color("magenta")});
    canvas.legend(legend);
    canvas.save(run.path("localization.png"));
    run.addOutput("localization.png");
    run.finish(0);
    return 0;
  });
}
