#pragma once
// Landmark map accuracy: RMSE of estimated landmark positions against surveyed ones, with id
// correspondence, or (unknown ids) mutual nearest neighbours within a gate after an ICP-style
// alignment (nearest neighbours + umeyamaSE2, iterated); and OSPA, which needs no ids (ospa.hpp).
#include <optional>
#include <vector>

#include "amr/eval/ospa.hpp"
#include "amr/eval/trajectory_metrics.hpp"
#include "amr/core/landmark.hpp"

namespace amr::eval {

struct LandmarkOptions {
  Alignment align = Alignment::SE2;
  bool useIds = true;   ///< false: associate by nearest neighbour
  double gate = 1.0;    ///< m, largest distance of a nearest-neighbour match
  /// With align = SE2: also fit a scale (a similarity, umeyamaSim2), so that a map whose shape is right but whose
  /// scale is off (a range scale error) is told apart from one whose shape is wrong. Known ids only.
  bool withScale = false;
  /// A given estimate-to-truth transform instead of the fitted one, e.g. the path's ATE alignment: the map lives
  /// in the path's frame, and that alignment needs no landmark correspondences (align is then ignored).
  std::optional<Pose2> transform;
  double ospaCutoff = 1.0;  ///< m, OSPA's c (order 2)
};

struct LandmarkMetrics {
  size_t matched = 0, missing = 0, spurious = 0;
  double rmse = 0, mean = 0, max = 0;
  Pose2 alignment;
  double scale = 1;  ///< the similarity's scale (withScale), estimate to truth
  std::vector<std::pair<size_t, size_t>> pairs;  ///< (estimate index, truth index)
  OspaMetrics ospa;  ///< of the aligned map, without ids: duplicates and spurious landmarks count
};

LandmarkMetrics evaluateLandmarks(const std::vector<Landmark>& est, const std::vector<Landmark>& gt,
                                  const LandmarkOptions& opt = {});

}  // namespace amr::eval
