#pragma once
// Matching poses by time: the one routine every tool uses (from-rawlog --poses, amr-eval, --gt).
// A matching that maps several queries onto one reference instant (constant, repeated or low-precision
// timestamps) is refused with BadInput instead of silently producing a wrong result.
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "amr/core/pose2.hpp"

namespace amr {

struct TimeMatchOptions {
  double snapDt = 0;  ///< a query this close to a reference sample takes it as is (the nearest such query only)
  double maxGap = std::numeric_limits<double>::infinity();  ///< no interpolation across wider reference gaps
  double extrapolate = 0;  ///< a query up to this far outside the reference span takes its end sample
};

/// A query's place among the reference samples: between a and b at fraction u (a == b: sample a itself).
struct TimeMatch {
  size_t a = 0, b = 0;
  double u = 0;
};

/// Matches each query time into the reference times (which must increase strictly; equal or decreasing
/// reference times throw BadInput naming `what`). Each reference sample is taken as is by at most one query;
/// queries that cannot interpolate (outside the span, across a gap wider than maxGap) get nullopt.
/// Throws BadInput when two matched queries share one time (a many-to-one matching), e.g. when every
/// step of a log carries the same timestamp.
std::vector<std::optional<TimeMatch>> matchTimes(const std::vector<double>& query, const std::vector<double>& ref,
                                                 const TimeMatchOptions& opt, const std::string& what);

/// Linear interpolation of x, y and the wrapped heading.
Pose2 interpolatePose(const Pose2& a, const Pose2& b, double u);

/// The trajectory's pose at each query time (rows sorted by time, matchTimes, then interpolatePose).
std::vector<std::optional<Pose2>> posesAtTimes(const std::vector<double>& query, const std::vector<StampedPose2>& traj,
                                               const TimeMatchOptions& opt, const std::string& what);

/// One-to-one pairs (query index, reference index) with |dt| <= maxDt, each query to its nearest reference
/// sample, greedy by |dt| (a reference sample serves one query). Repeated times among the queries or among
/// the references that would be matched throw BadInput naming `what` (they cannot be ordered).
std::vector<std::pair<size_t, size_t>> associateNearest(const std::vector<double>& query,
                                                        const std::vector<double>& ref, double maxDt,
                                                        const std::string& what);

}  // namespace amr
