#pragma once
// Synthetic worlds for the localization tests (seeded).
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "amr/maps/ray_casting.hpp"
#include "amr/localization/landmark_model.hpp"
#include "amr/localization/scan_model.hpp"
#include "amr/maps/occupancy_grid.hpp"

namespace amr::localization::synth {

/// 20 landmarks (ids 100..119) on a staggered 5 x 4 grid over a 20 m x 12 m area.
inline LandmarkMap gridLandmarks() {
  LandmarkMap m;
  int id = 100;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j) m.landmarks.push_back({id++, 2.0 + 4.0 * i + 0.7 * (j % 2), 1.0 + 3.5 * j});
  return m;
}

/// The heading change of a tour step over gridLandmarks()'s 20 m x 12 m area: `turn`, or 0.2 rad when the point 1 m
/// ahead of `truth` lies outside the area (the tour bends back in).
inline double turnInsideLandmarkArea(const Pose2& truth, double turn) {
  const Pose2 ahead = truth.compose(Pose2{1.0, 0, 0});
  return ahead.x > 20 || ahead.x < 0 || ahead.y > 12 || ahead.y < 0 ? 0.2 : turn;
}

/// Range-bearing readings (sigmas sR, sB) of the landmarks within 6 m and +-90 deg of the sensor at `truth`; ids
/// kept when `knownIds`, else -1; `truthIdx` (if given) gets each reading's landmark index.
inline std::vector<RangeBearingObs> observeLandmarks(const Pose2& truth, const Pose2& sensor, const LandmarkMap& map,
                                                     double sR, double sB, std::mt19937& rng, bool knownIds = true,
                                                     std::vector<int>* truthIdx = nullptr) {
  std::normal_distribution<double> N(0, 1);
  std::vector<RangeBearingObs> obs;
  if (truthIdx) truthIdx->clear();
  for (size_t l = 0; l < map.landmarks.size(); ++l) {
    const Eigen::Vector2d z = predictRangeBearing(truth, sensor, map.landmarks[l].x, map.landmarks[l].y);
    if (z(0) > 6 || std::abs(z(1)) > kPi / 2) continue;
    obs.push_back({knownIds ? map.landmarks[l].id : -1, z(0) + sR * N(rng), wrapAngle(z(1) + sB * N(rng))});
    if (truthIdx) truthIdx->push_back(int(l));
  }
  return obs;
}

/// Fills the cells whose centres are inside the polygon-free rectangle [x0,x1]x[y0,y1] with value v.
inline void fillRect(maps::OccupancyGrid& g, double x0, double y0, double x1, double y1, int8_t v) {
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c) {
      double x, y;
      g.cellCenter(c, r, x, y);
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1) g.at(c, r) = v;
    }
}
/// A thick segment.
inline void fillSegment(maps::OccupancyGrid& g, double x0, double y0, double x1, double y1, double halfWidth) {
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c) {
      double x, y;
      g.cellCenter(c, r, x, y);
      const double dx = x1 - x0, dy = y1 - y0, L2 = dx * dx + dy * dy;
      double t = ((x - x0) * dx + (y - y0) * dy) / L2;
      t = std::max(0.0, std::min(1.0, t));
      if (std::hypot(x - x0 - t * dx, y - y0 - t * dy) <= halfWidth) g.at(c, r) = maps::OccupancyGrid::kOccupied;
    }
}

/// A 20 m x 14 m room (5 cm cells, origin (-1,-1)) with walls, boxes, a diagonal wall, unknown outside.
inline maps::OccupancyGrid roomMap() {
  maps::OccupancyGrid g(440, 320, 0.05, Pose2{-1, -1, 0}, maps::OccupancyGrid::kUnknown);
  fillRect(g, -0.2, -0.2, 20.2, 14.2, maps::OccupancyGrid::kOccupied);
  fillRect(g, 0, 0, 20, 14, maps::OccupancyGrid::kFree);
  fillRect(g, 4, 3, 5, 5, maps::OccupancyGrid::kOccupied);
  fillRect(g, 12, 8, 14, 9, maps::OccupancyGrid::kOccupied);
  fillRect(g, 15, 2, 15.3, 6, maps::OccupancyGrid::kOccupied);
  fillSegment(g, 7, 10, 10, 12.5, 0.1);
  fillRect(g, 2, 9, 2.4, 9.4, maps::OccupancyGrid::kOccupied);
  return g;
}

/// A scan simulated by our own caster at pose x (sensor at the robot origin), Gaussian noise sigma.
inline Scan simulateScan(const RayCaster& rc, const Pose2& x, int beams, double fov, double maxRange, double sigma,
                         std::mt19937& rng) {
  Scan s;
  s.angleStart = -fov / 2;
  s.angleIncrement = fov / (beams - 1);
  s.maxRange = maxRange;
  std::normal_distribution<double> n(0, sigma);
  for (int k = 0; k < beams; ++k) {
    const RayHit h = rc.cast(x.x, x.y, x.yaw + s.angleStart + k * s.angleIncrement, maxRange);
    double r = h.result == RayResult::Hit ? h.range + n(rng) : maxRange;
    s.ranges.push_back(float(std::min(r, maxRange)));
  }
  return s;
}

/// Beams of `s` (taken at robot pose x, sensor at the origin) that meet one of the discs (centre, radius) not in the
/// map first are shortened to it (people around the robot); returns how many.
inline int occludeByDiscs(Scan& s, const Pose2& x, const std::vector<std::array<double, 3>>& discs) {
  int n = 0;
  for (size_t b = 0; b < s.ranges.size(); ++b) {
    const double a = x.yaw + s.angleStart + double(b) * s.angleIncrement, ux = std::cos(a), uy = std::sin(a);
    double best = s.ranges[b];
    for (const auto& d : discs) {  // ray-disc intersection
      const double ox = x.x - d[0], oy = x.y - d[1];
      const double bb = ox * ux + oy * uy, disc = bb * bb - (ox * ox + oy * oy - d[2] * d[2]);
      if (disc > 0 && -bb - std::sqrt(disc) > 0) best = std::min(best, -bb - std::sqrt(disc));
    }
    if (best < s.ranges[b]) s.ranges[b] = float(best), ++n;
  }
  return n;
}

}  // namespace amr::localization::synth
