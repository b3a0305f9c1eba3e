#pragma once
// Simulated datasets: a unicycle touring the free space of a map, with noisy odometry and either
// ray-cast laser scans or range-bearing landmark observations. Deterministic for a given seed
// (own Gaussian sampler over std::mt19937_64, so the bytes do not depend on the C++ library).
#include <cstdint>
#include <random>
#include <vector>

#include "amr/core/landmark.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/maps/occupancy_grid.hpp"
#include "amr/core/random.hpp"

namespace amr::io {

/// The simulators' seeded generator (same engine and conversions as amr::Random, so same seed, same bytes).
using Rng = amr::Random;

struct TourOptions {
  double dt = 0.2;           ///< s per step
  double speed = 0.5;        ///< m/s cruise
  double maxTurnRate = 1.0;  ///< rad/s
  double clearance = 0.35;   ///< wanted distance to obstacles (reduced on tight maps)
};

/// `steps + 1` poses (the start and one per step) of a unicycle following shortest paths
/// (A* over cells with enough clearance, cost favouring the middle of corridors) between
/// random reachable goals with a pure-pursuit controller. Throws BadInput when the map has no
/// free space.
std::vector<Pose2> generateTour(const maps::OccupancyGrid& grid, size_t steps, Rng& rng, const TourOptions& opt = {});

struct OdometryNoise {
  double stdXY = 0.02;    ///< m per step
  double stdYaw = 0.0087; ///< rad per step
  /// Systematic error: each increment reports scaleTranslation x its distance and scaleRotation x its turn, the
  /// chord turned by half the extra turn (an arc's geometry), before the noise. 1, 1: none.
  double scaleTranslation = 1, scaleRotation = 1;
};

struct LaserSimOptions {
  size_t steps = 500;
  int beams = 361;
  double fov = kPi;        ///< rad
  double maxRange = 30;
  double rangeStd = 0.01;
  OdometryNoise odo;
  Pose2 sensorPose;        ///< on the robot
  uint64_t seed = 1;
  double t0 = 1700000000.0;
  TourOptions tour;
};

using amr::Landmark;  // moved to amr/core/landmark.hpp

struct LandmarkSimOptions {
  size_t steps = 500;
  double maxRange = 6;
  double fov = kPi;
  double rangeStd = 0.05;
  double bearingStd = 0.0175;  ///< rad
  bool knownIds = true;
  OdometryNoise odo;
  Pose2 sensorPose;
  uint64_t seed = 1;
  double t0 = 1700000000.0;
  TourOptions tour;
};

struct SimulatedLog {
  std::vector<RawlogStep> steps;
  std::vector<StampedPose2> truth;     ///< true pose at each step's time
  std::vector<StampedPose2> odometry;  ///< dead reckoning from the noisy increments
};

SimulatedLog simulateLaser(const maps::OccupancyGrid& map, const LaserSimOptions& opt);
/// Tours the rectangle `area` (xmin, xmax, ymin, ymax) among the landmarks.
SimulatedLog simulateLandmarks(const std::vector<Landmark>& landmarks, const double area[4],
                               const LandmarkSimOptions& opt);

/// N landmarks uniform in the area, ids 0..N-1.
std::vector<Landmark> randomLandmarks(size_t n, const double area[4], Rng& rng);

using amr::readLandmarksCsv;  // Landmark CSV "id,x,y": amr/core/landmark.hpp
using amr::writeLandmarksCsv;

}  // namespace amr::io
