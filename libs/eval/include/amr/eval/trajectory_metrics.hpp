#pragma once
// Trajectory accuracy: association by timestamp, ATE after an optional SE(2) alignment, RPE
// (Sturm et al., "A Benchmark for the Evaluation of RGB-D SLAM Systems", IROS 2012).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "amr/core/pose2.hpp"

namespace amr::eval {

enum class Alignment { None, SE2 };
Alignment parseAlignment(const std::string& s);  ///< "se2" | "none"; BadInput otherwise

/// Least-squares rigid transform T (rotation + translation, no scale) minimising
/// sum |T(src_i) - dst_i|^2 (Umeyama, IEEE PAMI 13(4), 1991, restricted to 2-D, no scale).
Pose2 umeyamaSE2(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& dst);

/// A similarity transform: p -> rigid (scale p), i.e. scale R p + t.
struct Similarity2 {
  Pose2 rigid;
  double scale = 1;
  Eigen::Vector2d apply(double x, double y) const;
};
/// Least-squares similarity (rotation, translation and scale; Umeyama 1991, eq. 40-42).
Similarity2 umeyamaSim2(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& dst);

/// Pairs (estimate index, ground-truth index) whose stamps differ by at most maxDt, each estimate
/// to its nearest ground-truth stamp, each ground-truth pose used once (greedy by |dt|).
std::vector<std::pair<size_t, size_t>> associateByTime(const std::vector<StampedPose2>& est,
                                                       const std::vector<StampedPose2>& gt, double maxDt);

struct TrajectoryOptions {
  Alignment align = Alignment::SE2;
  double maxDt = 0.02;      ///< s, association tolerance
  double rpeDelta = 1.0;    ///< RPE step: metres travelled (rpeInFrames false) or frames
  bool rpeInFrames = false;
};

struct TrajectoryMetrics {
  size_t matched = 0;
  double ateRmse = 0, ateMean = 0, ateMedian = 0, ateMax = 0;
  double rpeTransRmse = 0, rpeRotRmseDeg = 0;
  size_t rpePairs = 0;
  Pose2 alignment;                 ///< applied to the estimate
  std::vector<double> t;           ///< matched stamps (ground truth)
  std::vector<double> ateErrors;   ///< per matched pose, m
  std::vector<Pose2> alignedEstimate, matchedTruth;
};

/// Throws BadInput when fewer than 2 poses associate.
TrajectoryMetrics evaluateTrajectory(const std::vector<StampedPose2>& est, const std::vector<StampedPose2>& gt,
                                     const TrajectoryOptions& opt = {});

/// Writes a PNG: both paths over each other (left) and the ATE over time (right).
void plotTrajectories(const TrajectoryMetrics& m, const std::filesystem::path& png, const std::string& title);

}  // namespace amr::eval
