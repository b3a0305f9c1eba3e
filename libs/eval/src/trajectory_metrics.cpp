// ATE and RPE as defined by Sturm et al., IROS 2012 (TUM RGB-D benchmark), in SE(2):
//   ATE_i = |trans(G_i^-1 S E_i)| after the alignment S (umeyama_alignment.cpp),
//   RPE_i = (G_i^-1 G_j)^-1 (E_i^-1 E_j), j the first pose `delta` metres (or frames) after i.
#include "amr/eval/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "amr/core/error.hpp"
#include "amr/core/time_matching.hpp"

namespace amr::eval {

Alignment parseAlignment(const std::string& s) {
  if (s == "se2") return Alignment::SE2;
  if (s == "none") return Alignment::None;
  throw BadInput("--align: '" + s + "' is not one of se2, none");
}

std::vector<std::pair<size_t, size_t>> associateByTime(const std::vector<StampedPose2>& est,
                                                       const std::vector<StampedPose2>& gt, double maxDt) {
  std::vector<double> te(est.size()), tg(gt.size());
  for (size_t i = 0; i < est.size(); ++i) te[i] = est[i].t;
  for (size_t i = 0; i < gt.size(); ++i) tg[i] = gt[i].t;
  return associateNearest(te, tg, maxDt, "matching the estimate to the ground truth by time");
}

namespace {
double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0 : std::sqrt(s / double(v.size()));
}
}  // namespace

TrajectoryMetrics evaluateTrajectory(const std::vector<StampedPose2>& est, const std::vector<StampedPose2>& gt,
                                     const TrajectoryOptions& opt) {
  const auto pairs = associateByTime(est, gt, opt.maxDt);
  if (pairs.size() < 2)
    throw BadInput("only " + std::to_string(pairs.size()) + " poses associate by timestamp within " +
                   std::to_string(opt.maxDt) + " s (see --max-dt)");
  TrajectoryMetrics m;
  m.matched = pairs.size();
  std::vector<Eigen::Vector2d> src, dst;
  for (auto [e, g] : pairs) {
    src.push_back({est[e].pose.x, est[e].pose.y});
    dst.push_back({gt[g].pose.x, gt[g].pose.y});
  }
  m.alignment = opt.align == Alignment::SE2 ? umeyamaSE2(src, dst) : Pose2{};
  for (auto [e, g] : pairs) {
    const Pose2 a = m.alignment.compose(est[e].pose);
    m.alignedEstimate.push_back(a);
    m.matchedTruth.push_back(gt[g].pose);
    m.t.push_back(gt[g].t);
    m.ateErrors.push_back(std::hypot(a.x - gt[g].pose.x, a.y - gt[g].pose.y));
  }
  auto sorted = m.ateErrors;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  m.ateRmse = rms(sorted);
  for (double x : sorted) m.ateMean += x;
  m.ateMean /= double(n);
  m.ateMedian = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  m.ateMax = sorted.back();
  // RPE over the matched sequence (alignment-invariant).
  std::vector<double> cum(n, 0.0);
  for (size_t i = 1; i < n; ++i)
    cum[i] = cum[i - 1] + std::hypot(m.matchedTruth[i].x - m.matchedTruth[i - 1].x,
                                     m.matchedTruth[i].y - m.matchedTruth[i - 1].y);
  std::vector<double> et, er;
  size_t j = 0;
  for (size_t i = 0; i < n; ++i) {
    if (opt.rpeInFrames) {
      j = i + size_t(std::max(1.0, std::round(opt.rpeDelta)));
      if (j >= n) break;
    } else {
      j = std::max(j, i + 1);
      while (j < n && cum[j] - cum[i] < opt.rpeDelta) ++j;
      if (j >= n) break;
    }
    const Pose2 dg = m.matchedTruth[i].between(m.matchedTruth[j]);
    const Pose2 de = m.alignedEstimate[i].between(m.alignedEstimate[j]);
    const Pose2 err = dg.between(de);
    et.push_back(std::hypot(err.x, err.y));
    er.push_back(rad2deg(std::abs(err.yaw)));
  }
  m.rpePairs = et.size();
  m.rpeTransRmse = rms(et);
  m.rpeRotRmseDeg = rms(er);
  return m;
}

}  // namespace amr::eval
