// Sensor simulation on a tour: odometry increments with an optional systematic scale error (scaledIncrement) and
// additive Gaussian noise per step (covariance diag(sxy^2, sxy^2, syaw^2), stored in the rawlog), laser beams
// ray-cast on the map (amr::maps::RayCaster) with Gaussian range noise, landmarks observed within range and field
// of view with Gaussian range and bearing noise.
#include <cmath>

#include "amr/core/error.hpp"
#include "amr/maps/ray_casting.hpp"
#include "amr/io/simulator.hpp"

namespace amr::io {

namespace {

OdometryIncrement noisyIncrement(const Pose2& a, const Pose2& b, const OdometryNoise& n, Rng& rng) {
  const Pose2 d = scaledIncrement(a.between(b), n.scaleTranslation, n.scaleRotation);
  OdometryIncrement inc;
  inc.delta = {d.x + n.stdXY * rng.normal(), d.y + n.stdXY * rng.normal(), wrapAngle(d.yaw + n.stdYaw * rng.normal())};
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(0, 0) = cov(1, 1) = n.stdXY * n.stdXY;
  cov(2, 2) = n.stdYaw * n.stdYaw;
  inc.covariance = cov;
  return inc;
}

template <class Observe>
SimulatedLog simulate(const std::vector<Pose2>& tour, double t0, double dt, const OdometryNoise& noise, Rng& rng,
                      Observe observe) {
  SimulatedLog log;
  Pose2 odo = tour.front();
  log.steps.reserve(tour.size());
  for (size_t k = 0; k < tour.size(); ++k) {
    RawlogStep s;
    s.t = t0 + dt * double(k);
    s.odometry = noisyIncrement(k ? tour[k - 1] : tour[0], tour[k], noise, rng);
    odo = odo.compose(s.odometry->delta);
    observe(tour[k], s);
    log.truth.push_back({s.t, tour[k]});
    log.odometry.push_back({s.t, odo});
    log.steps.push_back(std::move(s));
  }
  return log;
}

}  // namespace

SimulatedLog simulateLaser(const maps::OccupancyGrid& map, const LaserSimOptions& opt) {
  if (opt.beams < 2) throw BadInput("--beams: need at least 2 beams");
  if (opt.steps == 0) throw BadInput("--steps: need at least 1 step");
  Rng rng(opt.seed);
  const auto tour = generateTour(map, opt.steps - 1, rng, opt.tour);
  const double inc = opt.fov / double(opt.beams - 1);
  const maps::RayCaster caster(map);
  return simulate(tour, opt.t0, opt.tour.dt, opt.odo, rng, [&](const Pose2& robot, RawlogStep& s) {
    RangeScan sc;
    sc.t = s.t;
    sc.sensorPose = opt.sensorPose;
    sc.angleStart = -0.5 * opt.fov;
    sc.angleIncrement = inc;
    sc.maxRange = float(opt.maxRange);
    sc.rangeStd = opt.rangeStd;
    sc.ranges.resize(size_t(opt.beams));
    sc.valid.resize(size_t(opt.beams));
    const Pose2 sensor = robot.compose(opt.sensorPose);
    for (int b = 0; b < opt.beams; ++b) {
      const double r = caster.range(sensor.x, sensor.y, sensor.yaw + sc.angleStart + b * inc, opt.maxRange);
      const double noise = opt.rangeStd * rng.normal();
      const bool valid = r < opt.maxRange;
      sc.ranges[size_t(b)] = valid ? float(std::max(0.0, r + noise)) : float(opt.maxRange);
      sc.valid[size_t(b)] = valid ? 1 : 0;
    }
    s.scans.push_back(std::move(sc));
  });
}

SimulatedLog simulateLandmarks(const std::vector<Landmark>& landmarks, const double area[4],
                               const LandmarkSimOptions& opt) {
  if (!(area[1] > area[0] && area[3] > area[2])) throw BadInput("--area: need xmin < xmax and ymin < ymax");
  if (opt.steps == 0) throw BadInput("--steps: need at least 1 step");
  // An empty room over the area (0.1 m cells); the tour keeps away from its walls.
  const double res = 0.1;
  const int w = std::max(3, int(std::ceil((area[1] - area[0]) / res))),
            h = std::max(3, int(std::ceil((area[3] - area[2]) / res)));
  maps::OccupancyGrid room(w, h, res, {area[0], area[2], 0}, maps::OccupancyGrid::kFree);
  Rng rng(opt.seed);
  TourOptions tour = opt.tour;
  tour.clearance = std::max(tour.clearance, 0.1 * std::min(area[1] - area[0], area[3] - area[2]));
  const auto poses = generateTour(room, opt.steps - 1, rng, tour);
  return simulate(poses, opt.t0, opt.tour.dt, opt.odo, rng, [&](const Pose2& robot, RawlogStep& s) {
    RangeBearingScan sc;
    sc.t = s.t;
    sc.sensorPose = opt.sensorPose;
    sc.rangeStd = opt.rangeStd;
    sc.bearingStd = opt.bearingStd;
    sc.maxRange = opt.maxRange;
    sc.fieldOfView = opt.fov;
    const Pose2 sensor = robot.compose(opt.sensorPose);
    for (const auto& lm : landmarks) {
      const Pose2 rel = sensor.between({lm.x, lm.y, 0});
      const double r = std::hypot(rel.x, rel.y), b = std::atan2(rel.y, rel.x);
      if (r > opt.maxRange || std::abs(b) > 0.5 * opt.fov) continue;
      RangeBearing m;
      m.id = opt.knownIds ? lm.id : -1;
      m.range = std::max(0.0, r + opt.rangeStd * rng.normal());
      m.bearing = wrapAngle(b + opt.bearingStd * rng.normal());
      sc.items.push_back(m);
    }
    s.landmarks.push_back(std::move(sc));
  });
}

std::vector<Landmark> randomLandmarks(size_t n, const double area[4], Rng& rng) {
  std::vector<Landmark> out;
  for (size_t i = 0; i < n; ++i) out.push_back({int(i), rng.uniform(area[0], area[1]), rng.uniform(area[2], area[3])});
  return out;
}

}  // namespace amr::io
