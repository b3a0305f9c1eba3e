#pragma once
// Occupancy grid mapping with known poses (log-odds inverse sensor model).
#include <vector>

#include "amr/io/rawlog_reader.hpp"
#include "amr/maps/occupancy_grid.hpp"

namespace amr::io {

struct OccupancyMappingOptions {
  double resolution = 0.05;
  double logOddsHit = 0.85;    ///< added to the endpoint cell (p = 0.70)
  double logOddsMiss = -0.2;   ///< added to the cells the beam crosses (p = 0.45; weaker than a hit)
  double clampMin = -5, clampMax = 5;
  double maxRange = 0;         ///< beams longer than this are not used (0: each scan's maxRange)
  double margin = 1.0;         ///< m of unknown border around what was seen
  double freeShort = 0.1;      ///< m before the endpoint where the beam stops clearing (wall thickness)
  double occupiedProb = 0.65;  ///< output: p >= this -> occupied (100)
  double freeProb = 0.35;      ///< output: p <= this -> free (0), else unknown
  bool trinary = true;         ///< false: cells get round(100 p), untouched ones -1
};

class OccupancyMapper {
 public:
  /// A grid covering [xmin, xmax] x [ymin, ymax] (plus the margin).
  OccupancyMapper(double xmin, double ymin, double xmax, double ymax, const OccupancyMappingOptions& opt = {});
  /// Integrates one scan taken with the robot at `robot`.
  void integrate(const Pose2& robot, const RangeScan& scan);
  maps::OccupancyGrid grid() const;
  const std::vector<float>& logOdds() const { return logOdds_; }
  size_t beamsUsed() const { return beams_; }

 private:
  OccupancyMappingOptions opt_;
  maps::OccupancyGrid frame_;  // geometry only
  std::vector<float> logOdds_;
  std::vector<uint8_t> touched_;
  size_t beams_ = 0;
};

/// Steps paired with robot poses (same length). Steps' scans only; bounds found from the scans.
maps::OccupancyGrid buildOccupancyMap(const std::vector<RawlogStep>& steps, const std::vector<Pose2>& poses,
                                      const OccupancyMappingOptions& opt = {}, size_t* beamsUsed = nullptr);

/// For each step, the pose at its time from a stamped trajectory (amr::posesAtTimes: the nearest sample
/// within maxDt, else linear interpolation between neighbours); steps outside the trajectory get no pose.
/// Steps sharing one time (a many-to-one matching) or repeated trajectory times throw BadInput.
std::vector<std::optional<Pose2>> posesAtSteps(const std::vector<RawlogStep>& steps,
                                               const std::vector<StampedPose2>& traj, double maxDt = 0.05);

/// Share of valid beams (within maxRange, 0 = the scan's) whose endpoint falls on an occupied cell.
double endpointHitRatio(const maps::OccupancyGrid& map, const std::vector<RawlogStep>& steps,
                        const std::vector<Pose2>& poses, double maxRange = 0);

}  // namespace amr::io
