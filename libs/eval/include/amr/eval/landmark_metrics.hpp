#pragma once
// Landmark map accuracy: RMSE of estimated landmark positions against surveyed ones, with id
// correspondence, or (unknown ids) mutual nearest neighbours within a gate after an ICP-style
// alignment (nearest neighbours + umeyamaSE2, iterated).
#include <vector>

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
};

struct LandmarkMetrics {
  size_t matched = 0, missing = 0, spurious = 0;
  double rmse = 0, mean = 0, max = 0;
  Pose2 alignment;
  double scale = 1;  ///< the similarity's scale (withScale), estimate to truth
  std::vector<std::pair<size_t, size_t>> pairs;  ///< (estimate index, truth index)
};

LandmarkMetrics evaluateLandmarks(const std::vector<Landmark>& est, const std::vector<Landmark>& gt,
                                  const LandmarkOptions& opt = {});

}  // namespace amr::eval
