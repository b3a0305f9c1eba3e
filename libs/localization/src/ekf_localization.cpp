// EKF localization: Thrun, Burgard, Fox, "Probabilistic Robotics" (2005), Table 7.2 (EKF localization with
// known correspondences) and Table 7.3 (maximum-likelihood correspondences), with the measurement update
// iterated (IEKF = Gauss-Newton on the MAP cost, Bell & Cathey 1993):
//   x_{i+1} = xbar + (Pbar^-1 + H^T R^-1 H)^-1 H^T R^-1 (z - h(x_i) - H (xbar - x_i)),
// written in information form so that a diagonal R costs O(beams) (3x3 accumulations per beam), and the
// NIS nu^T (H Pbar H^T + R)^-1 nu evaluated by the Woodbury identity:
//   nu^T S^-1 nu = nu^T R^-1 nu - b^T (Pbar^-1 + H^T R^-1 H)^-1 b,  b = H^T R^-1 nu.
// Safeguards for real maps: an iterate is accepted only if the MAP cost (prior term + per-beam quadratic truncated
// at the gate) decreases (step halving, as in damped Gauss-Newton), and optionally the iteration starts from the
// best of a few candidates around the prior (+-1..N sigmas in heading, x, y; scored on a subset of the beams) to
// widen the basin of convergence.
#include "amr/localization/ekf_localization.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "amr/core/consistency.hpp"
#include "amr/localization/split_covariance_intersection.hpp"

namespace amr::localization {

EkfLocalizer::EkfLocalizer(EkfConfig cfg, const RayCaster* caster, const LandmarkMap* landmarks)
    : cfg_(cfg), rc_(caster), lm_(landmarks), calib_(cfg.odometryCalibration) {}

MotionNoise EkfLocalizer::scaledMotion() const {
  MotionNoise n = cfg_.motion;
  n.a1 *= motionScale_, n.a2 *= motionScale_, n.a3 *= motionScale_, n.a4 *= motionScale_;
  n.floorXY *= motionScale_, n.floorYaw *= motionScale_;
  return n;
}

void EkfLocalizer::reset(const Pose2& x, const Eigen::Matrix3d& P) {
  x_ = x;
  x_.yaw = wrapAngle(x_.yaw);
  P_ = 0.5 * (P + P.transpose());
  Pdep_.setZero();
  aboveCount_ = 0;
  calib_.forgetCorrelation();
}

void EkfLocalizer::predictOdometry(const Pose2& measured, const Eigen::Matrix3d* C) {
  if (!std::isfinite(measured.x) || !std::isfinite(measured.y) || !std::isfinite(measured.yaw)) return;
  const Pose2 xPrev = x_;
  const Pose2 d = calib_.corrected(measured);
  if (C && C->allFinite()) {  // the increment's own covariance: first order, P' = F P F^T + R C R^T
    const Eigen::Matrix3d Cs = motionScale_ * *C;  // scaled like the model noise (setMotionNoiseScale)
    if (cfg_.integration == Integration::Exact) {
      Pdep_ = composeCovariance(x_, Pdep_, d, MotionNoise{0, 0, 0, 0, 0, 0});
      P_ = composeCovariance(x_, P_, d, Cs);
      x_ = composePredict(x_, d);
    } else {
      const UnicycleControl u = controlFromOdometry(d);
      Pdep_ = unicycleCovariance(x_, Pdep_, u, cfg_.integration, MotionNoise{0, 0, 0, 0, 0, 0});
      const Eigen::Matrix3d Pn = unicycleCovariance(x_, P_, u, cfg_.integration, MotionNoise{0, 0, 0, 0, 0, 0}) +
                                 robotToWorldCovariance(x_.yaw, Cs);
      P_ = 0.5 * (Pn + Pn.transpose());
      x_ = unicyclePredict(x_, u, cfg_.integration);
    }
  } else if (cfg_.integration == Integration::Exact) {  // exact: SE(2) composition (keeps a lateral component)
    Pdep_ = composeCovariance(x_, Pdep_, d, MotionNoise{0, 0, 0, 0, 0, 0});
    P_ = composeCovariance(x_, P_, d, scaledMotion());
    x_ = composePredict(x_, d);
  } else {
    predict(controlFromOdometry(d));
  }
  calib_.predict(xPrev, measured, P_);  // (its cross terms use the composition's Jacobian for every integration)
}

void EkfLocalizer::predict(const UnicycleControl& u) {
  if (!std::isfinite(u.ds) || !std::isfinite(u.dtheta)) return;
  Pdep_ = unicycleCovariance(x_, Pdep_, u, cfg_.integration, MotionNoise{0, 0, 0, 0, 0, 0});
  P_ = unicycleCovariance(x_, P_, u, cfg_.integration, scaledMotion());
  x_ = unicyclePredict(x_, u, cfg_.integration);
}

namespace {
Pose2 boxPlus(const Pose2& a, const Eigen::Vector3d& d) { return {a.x + d(0), a.y + d(1), wrapAngle(a.yaw + d(2))}; }
bool finitePose(const Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw); }
// A landmark observation the update can use: finite, positive range, and a usable covariance if it has one.
bool usable(const RangeBearingObs& o) {
  return std::isfinite(o.range) && std::isfinite(o.bearing) && o.range > 0 && hasUsableCovariance(o);
}
}  // namespace

// Adopts the iterate and the covariance A^-1 of an information-form update (symmetrised and checked PSD by
// the guard), when both are finite; otherwise keeps the prior (never a NaN pose).
// The correlated part follows the linear fusion's error propagation, A^-1 Pbar^-1 Pdep Pbar^-1 A^-1, unless the
// update gives its own (split covariance intersection).
bool EkfLocalizer::adoptPosterior(const Pose2& xi, const Eigen::Matrix3d& A, const Eigen::Matrix3d* PdepPost) {
  if (!finitePose(xi)) return false;
  Eigen::Matrix3d Pn = A.inverse();
  if (!guard_.check(Pn, "EKF localization update")) return false;
  if (PdepPost) {
    Pdep_ = *PdepPost;
  } else if (!Pdep_.isZero(0)) {
    const Eigen::Matrix3d T = Pn * P_.inverse();
    Pdep_ = T * Pdep_ * T.transpose();
  }
  Pdep_ = 0.5 * (Pdep_ + Pdep_.transpose());
  calib_.update(P_, poseError(xi, x_), Pn);
  x_ = xi;
  P_ = Pn;
  return true;
}

void EkfLocalizer::watch(UpdateStats& s) {
  if (!s.applied || s.dof <= 0 || !std::isfinite(s.nis)) return;
  s.nisAboveBound = s.nis > chi2Quantile(cfg_.nisBoundProb, s.dof);
  aboveCount_ = s.nisAboveBound ? aboveCount_ + 1 : 0;
}

namespace {
// The block of size b x b (m; inverseB = 1 / b) that holds (x, y): its column in the high 32 bits, its row in the
// low (offset by 2^31, so that rows order as numbers), so that blocks sort by column, then row.
constexpr int64_t kBlockColumn = int64_t(1) << 32;  // one column of blocks (multiplied: columns can be negative)
int64_t runBlock(double x, double y, double inverseB) {
  const auto floorOf = [](double v) {  // (std::floor is a library call without SSE4.1)
    const auto i = int64_t(v);
    return i - (v < double(i));
  };
  return floorOf(x * inverseB) * kBlockColumn + floorOf(y * inverseB) + kBlockColumn / 2;
}
}  // namespace

UpdateStats EkfLocalizer::updateScan(const Scan& scan, const Pose2* extraStart, bool onlyExtraStart) {
  UpdateStats st;
  const ScanModelConfig& c = cfg_.scan;
  const bool field = c.model == ScanMeasurement::LikelihoodField && lf_;
  if ((!rc_ && !field) || scan.ranges.empty()) return st;
  const std::vector<int> beams = selectBeams(scan, c);
  const double gate = chi2Quantile(c.gateProb, 1);
  const Pose2 xbar = x_;
  const Eigen::Matrix3d Pbar = P_;
  const Eigen::Matrix3d Pinv = Pbar.inverse();
  // Measured-range validity does not change between iterations (silhouettes matter to ray casting only: an
  // endpoint on a silhouette still lies on a surface).
  ScanModelConfig cm = c;
  cm.rejectDepthEdges = c.rejectDepthEdges && !field;
  std::vector<BeamStatus> meas(beams.size());
  for (size_t i = 0; i < beams.size(); ++i) meas[i] = measuredStatus(scan, beams[i], cm);
  // Per beam: the measurement (the range, or 0: the endpoint on a surface) and its variance; ray casting adds the
  // roughness of the scanned surface at the beam. An endpoint lies no closer to its surface than the sensor's own
  // range noise allows: the field's sigma is at least the scan's declared one (MRPT's stdError; 0.01 m unless a
  // log says otherwise).
  const double fieldStd = std::max(c.fieldStd, std::isfinite(scan.rangeStd) ? scan.rangeStd : 0.0);
  std::vector<double> zMeas(beams.size(), field ? fieldBias_ : 0.0), R0(beams.size(), fieldStd * fieldStd);
  if (!field)
    for (size_t i = 0; i < beams.size(); ++i) {
      if (meas[i] != BeamStatus::Used) continue;
      zMeas[i] = scan.ranges[size_t(beams[i])];
      R0[i] = beamVariance(zMeas[i], c) + (c.roughness ? roughnessVariance(scan, beams[i], c) : 0.0);
    }
  // Beam endpoints in the sensor frame (likelihood field). The beams' directions by rotating the first one by the
  // angle increment, beam after beam (the selected beams are in increasing order): one cos/sin pair per scan.
  std::vector<Eigen::Vector2d> local(field ? beams.size() : 0), dir(local.size());  // endpoints, ray directions
  double ca = std::cos(scan.sensorPose.yaw + scan.angleStart), sa = std::sin(scan.sensorPose.yaw + scan.angleStart);
  const double ci = std::cos(scan.angleIncrement), si = std::sin(scan.angleIncrement);
  for (size_t i = 0, k = 0; i < local.size(); ++i) {
    for (; k < size_t(beams[i]); ++k) {
      const double t = ca * ci - sa * si;
      sa = sa * ci + ca * si;
      ca = t;
    }
    const double z = scan.ranges[size_t(beams[i])] - rangeBias_;
    local[i] = {scan.sensorPose.x + z * ca, scan.sensorPose.y + z * sa};
    dir[i] = {ca, sa};
  }
  double trigYaw = std::numeric_limits<double>::quiet_NaN(), cs = 1, sn = 0;  // cos/sin of the last pose's heading
  auto predict = [&](const Pose2& x, size_t i) {
    if (!field) return predictBeam(*rc_, x, scan, beams[i], c);
    BeamPrediction bp;
    if (x.yaw != trigYaw) trigYaw = x.yaw, cs = std::cos(x.yaw), sn = std::sin(x.yaw);
    const double ex = cs * local[i].x() - sn * local[i].y(), ey = sn * local[i].x() + cs * local[i].y();
    double gx = 0, gy = 0;
    bp.predicted = lf_->value(x.x + ex, x.y + ey, &gx, &gy);
    bp.H = Eigen::RowVector3d(gx, gy, -gx * ey + gy * ex);
    return bp;
  };

  // MAP cost with a truncated quadratic per beam, (x - xbar)^T Pbar^-1 (x - xbar) + sum_i min(e_i^2 / R_i, g), e_i
  // the residual at x and g the gate (truncated least squares, the robust cost whose inliers' Gauss-Newton steps
  // the iteration takes: Bell & Cathey 1993 for the IEKF as Gauss-Newton): the iterate is accepted only if it lowers
  // this cost (step halving otherwise), so Gauss-Newton cannot oscillate between the discontinuities of a ray-cast
  // range. (Weighting each residual by 1 / (R_i + H_i Pbar H_i^T) instead, the prior counted again in every beam,
  // left the far beams nearly free and the step control refused good steps: on the ROS depot map, scans from MRPT's
  // ray caster, fits stopped 0.4 deg off, mean NEES 122 against 69 now; CARMEN Orebro 0.051 against 0.043 m.)
  // The predictions of the current iterate are kept: an accepted iterate is the next linearisation point, so its
  // beams are not cast twice; a step-halving trial's go to `trialPred` and become the cache when it is accepted.
  // stride > 1 (the multi-start's quick scores) takes every stride-th beam only and keeps nothing.
  std::vector<BeamPrediction> cached(beams.size()), trialPred(beams.size());
  Pose2 cachedAt{std::numeric_limits<double>::quiet_NaN(), 0, 0};
  const auto cacheHolds = [&](const Pose2& x) { return cachedAt.x == x.x && cachedAt.y == x.y && cachedAt.yaw == x.yaw; };
  // H Pbar H^T of a beam's row H, from the six distinct entries of the symmetric Pbar.
  const double p00 = Pbar(0, 0), p11 = Pbar(1, 1), p22 = Pbar(2, 2), p01 = 0.5 * (Pbar(0, 1) + Pbar(1, 0)),
               p02 = 0.5 * (Pbar(0, 2) + Pbar(2, 0)), p12 = 0.5 * (Pbar(1, 2) + Pbar(2, 1));
  const auto hph = [&](const Eigen::RowVector3d& H) {
    const double a = H(0), b = H(1), g = H(2);
    return a * (a * p00 + 2 * (b * p01 + g * p02)) + b * (b * p11 + 2 * g * p12) + g * g * p22;
  };
  const size_t msStride = size_t(std::max(1, c.searchBeamStride));
  // Endpoints behind a surface as seen from the sensor, flagged at the iteration's start (after the multi-start):
  // the field rises along the ray (the nearest free space is beyond the endpoint) and one cell back along the ray
  // lies inside an obstacle (a negative sample of the field). The ray would have crossed that obstacle; Thrun's
  // field, which scores endpoints without their rays (Probabilistic Robotics 6.4), fits the far face of a thick
  // wall as well as the near one. Walls one or two cells thick (no negative sample) never reject a beam. Flagged
  // beams are left out of the update and of the step control's cost; the multi-start's scores keep them (charging
  // them the gate there made the real logs worse), and the endpoint offset's learning at the posterior, where the
  // flags of the start no longer hold, takes every beam. `J`, the cost at x, loses the flagged beams' terms.
  std::vector<uint8_t> behind(beams.size(), 0);
  // Beam i's ray direction (ux, uy) in the world at pose x (cx, sx: cos and sin of its heading) and the point
  // (px, py) one cell back from the endpoint along it.
  struct RayBack {
    double ux, uy, px, py;
  };
  const auto rayBack = [&](const Pose2& x, double cx, double sx, size_t i) {
    const double back = lf_->resolution();
    const double ux = cx * dir[i].x() - sx * dir[i].y(), uy = sx * dir[i].x() + cx * dir[i].y();
    return RayBack{ux, uy, x.x + cx * local[i].x() - sx * local[i].y() - back * ux,
                   x.y + sx * local[i].x() + cx * local[i].y() - back * uy};
  };
  const auto flagBehind = [&](const Pose2& x, double& J) {
    const bool useCache = cacheHolds(x);
    const double cx = std::cos(x.yaw), sx = std::sin(x.yaw);
    for (size_t i = 0; i < beams.size(); ++i) {
      if (meas[i] != BeamStatus::Used) continue;
      if (!useCache) cached[i] = predict(x, i);
      const BeamPrediction& bp = cached[i];
      if (bp.status != BeamStatus::Used) continue;
      const RayBack r = rayBack(x, cx, sx, i);
      if (!(bp.H(0) * r.ux + bp.H(1) * r.uy > 0)) continue;  // else the point one cell back along the ray:
      if (!lf_->insideObstacle(r.px, r.py)) continue;
      behind[i] = 1;
      const double e = zMeas[i] - bp.predicted;  // less the beam's term in the cost (as cost() takes it)
      J -= std::min(e * e / R0[i], gate);
    }
    cachedAt = x;
  };
  int costBeams = 0, costInliers = 0;  // of the last cost evaluation: beams with a prediction, inside the gate
  // `strided`, when given with stride 1, receives the same cost over every msStride-th beam (what cost(x, msStride)
  // returns), from the same predictions.
  auto cost = [&](const Pose2& x, size_t stride = 1, double* strided = nullptr, bool trial = false) {
    int nBeams = 0, nInliers = 0;  // in registers (the stores to `cached` may alias the captured counters)
    const Eigen::Vector3d d = poseError(x, xbar);
    double J = d.dot(Pinv * d), Js = J;
    if (stride == 1 && !trial) cachedAt = x;
    std::vector<BeamPrediction>& keep = trial ? trialPred : cached;
    for (size_t i = 0; i < beams.size(); i += stride) {
      if (meas[i] != BeamStatus::Used || behind[i]) continue;
      const BeamPrediction bp = predict(x, i);
      if (stride == 1) keep[i] = bp;
      // Beams without a prediction do not count, except when x puts the sensor inside an obstacle or off the map:
      // those cost the gate, so that such a pose (where no beam can be predicted) is never the cheapest.
      double term = bp.status == BeamStatus::PredictedOutside ? gate : 0.0;
      if (bp.status == BeamStatus::Used) {
        const double e = zMeas[i] - bp.predicted;
        term = std::min(e * e / R0[i], gate);
        ++nBeams;
        nInliers += e * e < gate * (R0[i] + hph(bp.H));  // inside the innovation gate
      }
      J += term;
      if (strided && i % msStride == 0) Js += term;
    }
    if (strided) *strided = Js;
    costBeams = nBeams, costInliers = nInliers;
    return J;
  };

  // The scan's information from its own residuals and the surfaces' offsets, at the final iterate x (see
  // ScanInformation): the score's variance sum (H_i^T e_i)(H_i^T e_i)^T from the residuals (White's
  // heteroscedasticity-consistent estimator: what the residuals show, independent from scan to scan), and
  // sigma_map^2 sum_w h_w h_w^T over the runs w of beams on one straight surface (h_w = sum of their H_i^T): one
  // offset per surface, which every scan of it repeats (sigma_map learnt below, or mapErrorStd). Fused with the
  // prior by split covariance intersection (the map's part correlated).
  std::optional<Eigen::Matrix3d> PdepPost;  // set when the split fusion gave the posterior
  const auto scanInformation = [&](Pose2& x, Eigen::Matrix3d& Aout) {
    const bool useCache = cacheHolds(x);
    const double cx = std::cos(x.yaw), sx = std::sin(x.yaw), res = lf_->resolution();
    // Upper triangles as scalars (g: G, b: Bind, d: Bdep; 00 01 02 11 12 22), the score, the current run's sum.
    double g[6] = {0, 0, 0, 0, 0, 0}, bi[6] = {0, 0, 0, 0, 0, 0}, bd[6] = {0, 0, 0, 0, 0, 0}, sc[3] = {0, 0, 0};
    double w0 = 0, w1 = 0, w2 = 0, lx = 0, ly = 0, lnx = 0, lny = 0, ln2 = 0;  // run sum; last endpoint, normal
    const auto addOuter = [](double* m, double a, double b, double cc, double f) {
      m[0] += f * a * a, m[1] += f * a * b, m[2] += f * a * cc, m[3] += f * b * b, m[4] += f * b * cc, m[5] += f * cc * cc;
    };
    int n = 0;
    // Per run: beams, sum of e, sum of e^2 (the one-way random-effects ANOVA below).
    double rn = 0, rs = 0, rss = 0, ssw = 0, ssb = 0, sumE = 0, sumN2 = 0, rpx = 0, rpy = 0;
    int runs = 0, dfw = 0;
    std::vector<SurfaceRun>& scanRuns = runsScratch_;
    scanRuns.clear();
    const bool collectRuns = c.mapErrorStd < 0 && runPhase_ < 2;  // (see the persistent offsets below)
    const double inverseBlock = 0.5 / res;
    const auto closeRun = [&] {
      if (rn <= 0) return;
      ssw += rss - rs * rs / rn, dfw += int(rn) - 1;
      ssb += rs * rs / rn, sumN2 += rn * rn, ++runs;
      if (collectRuns) {
        const double mx = rpx / rn, my = rpy / rn;
        scanRuns.push_back({runBlock(mx, my, inverseBlock), float(mx), float(my), float(rs / rn), int(rn)});
      }
      rn = rs = rss = rpx = rpy = 0;
    };
    for (size_t i = 0; i < beams.size(); ++i) {
      if (meas[i] != BeamStatus::Used || behind[i]) continue;
      const BeamPrediction bp = useCache ? cached[i] : predict(x, i);
      if (bp.status != BeamStatus::Used) continue;
      const double e = zMeas[i] - bp.predicted, S = hph(bp.H) + R0[i];
      if (!std::isfinite(e) || e * e > gate * S) continue;
      ++n;
      sumE += e;
      const double h0 = bp.H(0), h1 = bp.H(1), h2 = bp.H(2);
      addOuter(g, h0, h1, h2, 1.0);
      addOuter(bi, h0, h1, h2, e * e);
      sc[0] += h0 * e, sc[1] += h1 * e, sc[2] += h2 * e;
      // A run of beams on one straight surface: the field's gradients (the normals) within 30 deg, each endpoint
      // within two cells of the line through the previous one along the run's first normal.
      const double px = x.x + cx * local[i].x() - sx * local[i].y(), py = x.y + sx * local[i].x() + cx * local[i].y();
      const double dot = h0 * lnx + h1 * lny, n2 = h0 * h0 + h1 * h1;
      const bool same = n > 1 && dot > 0 && dot * dot > 0.75 * n2 * ln2 &&
                        std::abs(lnx * (px - lx) + lny * (py - ly)) < 2 * res * std::sqrt(ln2);
      if (!same) {
        addOuter(bd, w0, w1, w2, 1.0);
        w0 = w1 = w2 = 0;
        lnx = h0, lny = h1, ln2 = n2;
        closeRun();
      }
      w0 += h0, w1 += h1, w2 += h2;
      rn += 1, rs += e, rss += e * e, rpx += px, rpy += py;
      lx = px, ly = py;
    }
    if (n < c.minBeams) return;
    addOuter(bd, w0, w1, w2, 1.0);
    closeRun();
    // The surfaces' offsets learnt from the data: a one-way random-effects ANOVA over the runs (e = u_w + eps,
    // u_w a run's offset; method of moments, E[MSB] = sigma_eps^2 + n0 sigma_u^2, Searle, Casella & McCulloch,
    // "Variance Components", 1992, 3.5), what the runs' means scatter beyond their beams' own scatter, the pose
    // having absorbed 3 of the runs' degrees of freedom; each scan's unbiased estimate (within +-4 cell^2 / 12)
    // joins a slow average (0.9 / 0.1) that starts at cell^2 / 12 and is kept >= 0.
    if (c.mapErrorStd < 0) {
      const double N = n, cell2 = res * res / 12.0;
      if (mapVar_ < 0) mapVar_ = cell2;
      if (runs > 4 && dfw > 0) {
        const double msw = ssw / dfw, msb = (ssb - sumE * sumE / N) / (runs - 4);
        const double n0 = (N - sumN2 / N) / (runs - 1);
        const double v = std::clamp((msb - msw) / n0, -4 * cell2, 4 * cell2);
        mapVar_ = std::max(0.0, 0.9 * mapVar_ + 0.1 * v);
      }
      // Which part of that repeats in the next scan: the product of a surface's centred offsets in two
      // consecutive scans estimates the offsets' covariance from scan to scan (the lag-1 autocovariance, method of
      // moments). A map drawn or built from scans has its own offsets, which persist; a ray caster that samples its
      // rays in steps (MRPT's) adds offsets that change with every move of the sensor and so do not. One scan in
      // four keeps its runs (sorted by the block of 2 x 2 cells of their mean endpoint), the next one pairs each of
      // its runs with the nearest kept one within two cells (the run's own tolerance; the 3 x 3 blocks around it);
      // the other two skip this (a slow average of a property of the map; 0.8 % more instructions on Intel).
      // With their offsets o, o' (centred by each scan's mean residual m, m') and weight w: the sum of
      // w (o - m)(o' - m'), over the sum of w.
      const double mean = sumE / N;
      if (persistVar_ < 0) persistVar_ = mapVar_;
      const auto byBlock = [](const SurfaceRun& a, const SurfaceRun& b) { return a.block < b.block; };
      if (runPhase_ == 0) {
        std::sort(scanRuns.begin(), scanRuns.end(), byBlock);
        keptRuns_.swap(scanRuns);
        keptMean_ = mean;
      } else if (runPhase_ == 1) {
        const double near2 = 4 * res * res;
        double cross = 0, wsum = 0;
        for (const SurfaceRun& r : scanRuns) {
          const SurfaceRun* best = nullptr;
          double bestD2 = near2;
          for (int dx = -1; dx <= 1; ++dx) {
            const int64_t column = r.block + dx * kBlockColumn;
            auto q = std::lower_bound(keptRuns_.begin(), keptRuns_.end(), SurfaceRun{column - 1, 0, 0, 0, 0}, byBlock);
            for (; q != keptRuns_.end() && q->block <= column + 1; ++q) {
              const double d2 = (q->x - r.x) * (q->x - r.x) + (q->y - r.y) * (q->y - r.y);
              if (d2 < bestD2) bestD2 = d2, best = &*q;
            }
          }
          if (!best) continue;
          const double w = std::min(r.beams, best->beams);
          cross += w * (r.offset - mean) * (best->offset - keptMean_), wsum += w;
        }
        // A running mean of the pairings (the start, mapVar_, counting as one) until it weighs 0.1, then a slow
        // average as above.
        if (wsum > 0) {
          const double a = std::max(0.1, 1.0 / (++pairings_ + 1));
          persistVar_ = std::clamp((1 - a) * persistVar_ + a * cross / wsum, 0.0, mapVar_);
        }
      }
      runPhase_ = (runPhase_ + 1) % 4;
    }
    const auto full = [](const double* m) {
      Eigen::Matrix3d M;
      M << m[0], m[1], m[2], m[1], m[3], m[4], m[2], m[4], m[5];
      return M;
    };
    ScanInformation si;
    si.G = full(g), si.Bind = full(bi), si.Bdep = full(bd);
    si.score = {sc[0], sc[1], sc[2]};
    si.Bdep *= c.mapErrorStd >= 0 ? c.mapErrorStd * c.mapErrorStd : std::min(persistVar_, mapVar_);
    si.Bind += c.residualStdFloor * c.residualStdFloor * si.G;
    const SplitFusion f = splitCovarianceIntersection(P_ - Pdep_, Pdep_, poseError(xbar, x), si);
    if (!f.ok) return;
    x = boxPlus(x, f.dx);
    Aout = f.P.inverse();
    PdepPost = f.Pdep;
  };

  Pose2 xi = xbar;
  double Ji = std::numeric_limits<double>::quiet_NaN(), JbarStrided = Ji;
  const double convTol = c.convergence;
  if (extraStart && onlyExtraStart) {
    xi = *extraStart;
    st.startedAtExtra = true;
  }
  if (c.yawSearch > 0 || extraStart) Ji = cost(xi, 1, &JbarStrided);
  // Multi-start in heading (and position): keep the start with the lowest cost — only when the prior fits
  // poorly (fewer than searchInlierFraction of the predicted beams inside the gate), or an extra start is given.
  if (!onlyExtraStart && (extraStart || (c.yawSearch > 0 && (c.searchInlierFraction > 1 || costBeams == 0 ||
                                         costInliers < c.searchInlierFraction * costBeams)))) {
    // The starts span the unscaled motion noise's sigmas when an adaptive scale below 1 has narrowed the prior:
    // the scale fits the prior to the odometry's usual error, the starts are there for its rare large ones.
    const double spread = 1 / std::sqrt(std::min(1.0, motionScale_));
    const double sYaw = spread * std::sqrt(std::max(Pbar(2, 2), 0.0));
    const double sX = spread * std::sqrt(std::max(Pbar(0, 0), 0.0)), sY = spread * std::sqrt(std::max(Pbar(1, 1), 0.0));
    double Jbest = JbarStrided;
    bool moved = false;
    const auto consider = [&](const Pose2& xs) {  // true when xs is the cheapest start so far
      const double Js = cost(xs, msStride);
      if (!(Js < Jbest)) return false;
      Jbest = Js;
      xi = xs;
      moved = true;
      return true;
    };
    for (int m = 1; m <= c.yawSearch; ++m)
      for (int sg : {-1, 1})
        for (int axis = 0; axis < (c.positionSearch ? 3 : 1); ++axis) {
          Pose2 xs = xbar;
          if (axis == 0) xs.yaw = wrapAngle(xbar.yaw + sg * m * sYaw);
          if (axis == 1) xs.x += sg * m * sX;
          if (axis == 2) xs.y += sg * m * sY;
          consider(xs);
        }
    if (extraStart) st.startedAtExtra = consider(*extraStart);
    if (msStride == 1) Ji = Jbest;
    else if (moved) Ji = cost(xi);
  }
  if (field && c.rejectBehindSurface) flagBehind(xi, Ji);
  Eigen::Matrix3d A = Pinv;
  const int iters = std::max(1, c.iterations);
  std::array<int, size_t(BeamStatus::kCount)> counts{};
  int used = 0;
  for (int it = 0; it < iters; ++it) {
    counts.fill(0);
    used = 0;
    Eigen::Matrix3d Ai = Pinv;
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    double nuRnu = 0;
    const Eigen::Vector3d dPrior = poseError(xbar, xi);  // xbar - x_i
    const bool useCache = cacheHolds(xi);
    for (size_t i = 0; i < beams.size(); ++i) {
      if (meas[i] != BeamStatus::Used || behind[i]) {
        ++counts[size_t(behind[i] ? BeamStatus::BehindSurface : meas[i])];
        continue;
      }
      const BeamPrediction bp = useCache ? cached[i] : predict(xi, i);
      if (bp.status != BeamStatus::Used) {
        ++counts[size_t(bp.status)];
        continue;
      }
      const double R = R0[i];
      // Innovation relative to the prior, linearised at x_i.
      const double nu = zMeas[i] - bp.predicted - bp.H.dot(dPrior);
      const double S = hph(bp.H) + R;
      if (!std::isfinite(nu) || nu * nu > gate * S) {
        ++counts[size_t(BeamStatus::Gated)];
        continue;
      }
      Ai.noalias() += bp.H.transpose() * bp.H / R;
      b.noalias() += bp.H.transpose() * (nu / R);
      nuRnu += nu * nu / R;
      ++used;
    }
    counts[size_t(BeamStatus::Used)] = used;
    if (used < c.minBeams) break;
    Eigen::LDLT<Eigen::Matrix3d> ldlt(Ai);
    if (ldlt.info() != Eigen::Success) break;
    const Eigen::Vector3d dx = ldlt.solve(b);
    if (!dx.allFinite()) break;
    if (it == 0) {
      st.nis = nuRnu - b.dot(dx);  // at the prior only when the search kept it
      st.dof = used;
      if (!std::isfinite(Ji)) Ji = cost(xi);
    }
    // Candidate, with step halving until the cost decreases (not below the convergence step: a smaller step would
    // end the iteration anyway).
    const Pose2 xc = boxPlus(xbar, dx);
    const Eigen::Vector3d step = poseError(xc, xi);
    bool accepted = false;
    Pose2 xn = xc;
    const double stepNorm = step.norm();
    for (double f = 1.0; f >= 0.124 && (f == 1.0 || f * stepNorm >= convTol); f *= 0.5) {
      xn = boxPlus(xi, f * step);
      const double Jn = cost(xn, 1, nullptr, true);
      if (Jn <= Ji) {
        Ji = Jn;
        cached.swap(trialPred);
        cachedAt = xn;
        accepted = true;
        break;
      }
    }
    A = Ai;
    st.applied = true;
    st.iterations = it + 1;
    if (!accepted) break;
    const double change = poseError(xn, xi).norm();
    xi = xn;
    if (change < convTol) break;
  }
  if (st.applied && std::isfinite(Ji)) {
    // The fit's cost without its prior term (Ji: the cost at xi), each beam flagged behind a surface charged its
    // depth behind the near face as its residual, as the correlative search scores it (CorrelativeMatcher::rayScore):
    // such an endpoint contradicts the pose (a fit to the far faces of thick walls flags a third of the beams and
    // costs little on the rest).
    const Eigen::Vector3d d = poseError(xi, xbar);
    st.fitCost = Ji - d.dot(Pinv * d);
    st.fitBeams = used;
    const double cx = std::cos(xi.yaw), sx = std::sin(xi.yaw);
    for (size_t i = 0; i < beams.size(); ++i) {
      if (!behind[i]) continue;  // (only the likelihood field flags beams; its predictions are always usable)
      const RayBack r = rayBack(xi, cx, sx, i);
      const double depth = lf_->resolution() - std::min(0.0, lf_->value(r.px, r.py));
      st.fitCost += std::min(depth * depth / R0[i], gate);
      ++st.fitBeams;
    }
  }
  const Pose2 xFit = xi;  // the scan's fit (the predictions of the cache)
  if (field && st.applied && c.scanInformation == ScanInformationModel::Residuals && used >= c.minBeams)
    scanInformation(xi, A);
  st.byStatus = counts;
  st.used = counts[size_t(BeamStatus::Used)];
  st.rejected = int(beams.size()) - st.used;
  st.applied = st.applied && adoptPosterior(xi, A, PdepPost ? &*PdepPost : nullptr);
  // Likelihood field: where the endpoints lie relative to the field's zero level (centres of the border cells) is
  // learnt from the data — maps from scans put them about there, exact simulators on the cell face half a cell
  // out, a map built from a noisy laser's scans more than a cell in front of them — as a slow average of the used
  // beams' field values at the estimate, within [-1.5, 0.5] cells (from the
  // predictions at the scan's fit, moved to first order by the split fusion's small step).
  if (field && st.applied && c.learnFieldBias && st.used >= c.minBeams) {
    // With the range bias as well (learnRangeBias): an endpoint whose range is d too long lies d cos(theta) deeper
    // behind its surface (theta the incidence, c = cos(theta) = -grad f . u along the unit ray u), whereas an offset
    // of the surfaces moves every endpoint alike, so the field values f_i = b - d c_i are regressed on (1, -c_i).
    // A ray caster that samples its ray in steps (MRPT's COccupancyGridMap2D::laserScanSimulator, 0.8 cell) stops
    // inside the first occupied cell: ranges too long by ~0.4 cell, which the offset alone fits for one incidence
    // only (the front walls, seen face on by a forward-looking scan, then pull the pose back along its heading).
    double sum = 0;
    int n = 0;
    // For the range bias: the normal equations of f_u = b - d c + H dx over the used beams, the pose's correction
    // dx a nuisance (H = d f / d pose): its columns are projected out (Frisch-Waugh-Lovell), so that what the pose
    // explains -- a start still off, a wrong basin -- is not taken for a range bias.
    // Their Gram matrix: the sum of v v^T over the beams, v = (H, 1, -c, f_u) (the lower triangle).
    double G[6][6] = {};
    const bool useCache = cacheHolds(xFit);
    const Eigen::Vector3d dFit = poseError(x_, xFit);
    const double cx = std::cos(x_.yaw), sx = std::sin(x_.yaw);
    for (size_t i = 0; i < beams.size(); ++i) {
      if (meas[i] != BeamStatus::Used) continue;
      const bool fromCache = useCache && !behind[i];
      const BeamPrediction bp = fromCache ? cached[i] : predict(x_, i);
      const double f = fromCache ? bp.predicted + bp.H.dot(dFit) : bp.predicted;
      if (!(std::abs(f - fieldBias_) * std::abs(f - fieldBias_) <= gate * R0[i])) continue;
      sum += f, ++n;
      if (!c.learnRangeBias) continue;
      const double ux = cx * dir[i].x() - sx * dir[i].y(), uy = sx * dir[i].x() + cx * dir[i].y();
      const double ci = -(bp.H(0) * ux + bp.H(1) * uy);
      const double fu = f - rangeBias_ * ci;  // the value at the uncorrected range
      const double v[6] = {bp.H(0), bp.H(1), bp.H(2), 1.0, -ci, fu};
      for (int r = 0; r < 6; ++r)
        for (int q = 0; q <= r; ++q) G[r][q] += v[r] * v[q];
    }
    if (n >= c.minBeams) {
      // Beyond the zero level (positive) the surface stays inside its border cell: at most half a cell; before it
      // (negative) a map built from noisy scans has grown its walls toward the free space: up to 1.5 cells.
      const double res = lf_->resolution();
      double b = sum / n;
      Eigen::Matrix3d HtH;
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q <= r; ++q) HtH(r, q) = HtH(q, r) = G[r][q];
      if (c.learnRangeBias && HtH.determinant() > 0) {
        Eigen::Matrix<double, 3, 2> HtX;
        Eigen::Vector3d Htf;
        for (int r = 0; r < 3; ++r) HtX(r, 0) = G[3][r], HtX(r, 1) = G[4][r], Htf(r) = G[5][r];
        const Eigen::Matrix2d XtX{{G[3][3], G[4][3]}, {G[4][3], G[4][4]}};
        const Eigen::Vector2d Xtf(G[5][3], G[5][4]);
        // Recursive least squares with forgetting over the scans (memory about 1 / (1 - kForget) scans), each
        // scan weighing in by what its incidences tell beyond the pose; a weak prior d ~ N(0, (cell / 2)^2) in
        // units of the field's variance holds d at 0 until the scans say otherwise.
        constexpr double kForget = 0.99;
        const Eigen::Matrix3d HtHinv = HtH.inverse();
        rbA_ = kForget * rbA_ + (XtX - HtX.transpose() * HtHinv * HtX);
        rbY_ = kForget * rbY_ + (Xtf - HtX.transpose() * HtHinv * Htf);
        Eigen::Matrix2d A = rbA_;
        A(1, 1) += fieldStd * fieldStd / (0.25 * res * res);
        A(0, 0) += 1e-9;
        const Eigen::Vector2d bd = A.inverse() * rbY_;
        if (bd.allFinite()) {
          rangeBias_ = std::clamp(bd(1), -res, res);
          b = bd(0);
        } else {  // never happens on finite data; start the normal equations again
          rbA_.setZero();
          rbY_.setZero();
        }
      }
      fieldBias_ = std::clamp(0.9 * fieldBias_ + 0.1 * b, -1.5 * res, 0.5 * res);
    }
  }
  watch(st);
  return st;
}

UpdateStats EkfLocalizer::updateLandmarks(const std::vector<RangeBearingObs>& obsIn, const Pose2& sensorPose,
                                          double rangeStd, double bearingStd, std::vector<int>* association) {
  UpdateStats st;
  if (!lm_ || obsIn.empty()) return st;
  const LandmarkModelConfig& c = cfg_.landmarks;
  std::vector<RangeBearingObs> obs;
  for (const auto& o : obsIn)
    if (usable(o)) obs.push_back(o);
  const double sr = (c.useObservationNoise && rangeStd > 0) ? rangeStd : c.rangeStd;
  const double sb = (c.useObservationNoise && bearingStd > 0) ? bearingStd : deg2rad(c.bearingStdDeg);
  // Per observation noise (the range's growing with the range when rangeStdRel > 0).
  const ReadingNoise noise = readingNoise(obs, sr, sb, c.rangeStdRel, c.useObservationNoise);
  const std::vector<Eigen::Matrix2d>& R = noise.each;
  const Eigen::Matrix2d& Rmean = noise.mean;
  AssociationProblem ap{x_, P_, sensorPose, Rmean, lm_, obs, c.gateProb};
  std::vector<int> assoc(obs.size(), -1);
  if (c.association == Association::Known) {
    for (size_t j = 0; j < obs.size(); ++j) assoc[j] = lm_->indexOf(obs[j].id);
  } else if (c.association == Association::NearestNeighbour) {
    assoc = associateNearestNeighbour(ap);
  } else {
    assoc = associateJcbb(ap);
  }
  if (association) {
    association->assign(obsIn.size(), -1);
    // Map back (obs filtered only by validity, keep order).
    size_t j = 0;
    for (size_t i = 0; i < obsIn.size(); ++i)
      if (usable(obsIn[i])) (*association)[i] = assoc[j++];
  }
  // Known ids: still gate each pairing individually (a wrong id must not pull the estimate).
  const double gate = chi2Quantile(c.gateProb, 2);
  std::vector<size_t> js;
  for (size_t j = 0; j < obs.size(); ++j) {
    if (assoc[j] < 0) continue;
    if (c.association == Association::Known && individualDistance(ap, j, size_t(assoc[j]), &R[j]) > gate) continue;
    js.push_back(j);
  }
  st.used = int(js.size());
  st.rejected = int(obsIn.size()) - st.used;
  if (js.empty()) return st;

  const Pose2 xbar = x_;
  const Eigen::Matrix3d Pinv = P_.inverse();
  Pose2 xi = xbar;
  Eigen::Matrix3d A = Pinv;
  std::vector<Eigen::Matrix2d> Rinv(obs.size());
  for (size_t j : js) Rinv[j] = R[j].inverse();
  for (int it = 0; it < std::max(1, c.iterations); ++it) {
    A = Pinv;
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    double nuRnu = 0;
    const Eigen::Vector3d dPrior = poseError(xbar, xi);
    for (size_t j : js) {
      const Landmark& m = lm_->landmarks[size_t(assoc[j])];
      Eigen::Matrix<double, 2, 3> H;
      const Eigen::Vector2d zp = predictRangeBearing(xi, sensorPose, m.x, m.y, &H);
      Eigen::Vector2d nu = rangeBearingInnovation(obs[j], zp) - H * dPrior;
      nu(1) = wrapAngle(nu(1));
      const Eigen::Matrix2d& Ri = Rinv[j];
      A.noalias() += H.transpose() * Ri * H;
      b.noalias() += H.transpose() * Ri * nu;
      nuRnu += nu.dot(Ri * nu);
    }
    const Eigen::Vector3d dx = A.ldlt().solve(b);
    if (!dx.allFinite()) break;
    if (it == 0) {
      st.nis = nuRnu - b.dot(dx);
      st.dof = 2 * int(js.size());
    }
    const Pose2 xn = boxPlus(xbar, dx);
    const double change = poseError(xn, xi).norm();
    xi = xn;
    st.applied = true;
    st.iterations = it + 1;
    if (change < 1e-6) break;
  }
  st.applied = st.applied && adoptPosterior(xi, A);
  watch(st);
  return st;
}

}  // namespace amr::localization
