// Occupancy grid mapping with known poses: Thrun, Burgard, Fox, "Probabilistic Robotics" (2005),
// Table 9.1 (log-odds update l += inverse_sensor_model - l0) with the inverse range sensor model of
// Table 9.2 simplified to "cells crossed by the beam: miss, endpoint cell: hit". The beam's cells
// are traversed with Bresenham's line algorithm (IBM Systems Journal 4(1), 1965).
#include "amr/io/occupancy_mapping.hpp"

#include <algorithm>
#include <cmath>

#include "amr/core/error.hpp"
#include "amr/core/time_matching.hpp"

namespace amr::io {

namespace {
template <class F>
void bresenham(int x0, int y0, int x1, int y1, F visit) {  // visits every cell but the last
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  while (x0 != x1 || y0 != y1) {
    visit(x0, y0);
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}
double beamMax(const RangeScan& s, double opt) { return opt > 0 ? std::min(opt, double(s.maxRange)) : s.maxRange; }
}  // namespace

OccupancyMapper::OccupancyMapper(double xmin, double ymin, double xmax, double ymax, const OccupancyMappingOptions& opt)
    : opt_(opt) {
  if (!(opt.resolution > 0)) throw BadInput("--resolution must be > 0");
  xmin -= opt.margin, ymin -= opt.margin, xmax += opt.margin, ymax += opt.margin;
  const int w = std::max(1, int(std::ceil((xmax - xmin) / opt.resolution)));
  const int h = std::max(1, int(std::ceil((ymax - ymin) / opt.resolution)));
  if (double(w) * double(h) > double(maps::OccupancyGrid::kMaxCells))
    throw BadInput("map of " + std::to_string(w) + " x " + std::to_string(h) + " cells is too large (raise --resolution)");
  frame_ = maps::OccupancyGrid(w, h, opt.resolution, {xmin, ymin, 0}, maps::OccupancyGrid::kUnknown);
  logOdds_.assign(frame_.size(), 0.0f);
  touched_.assign(frame_.size(), 0);
}

void OccupancyMapper::integrate(const Pose2& robot, const RangeScan& scan) {
  const Pose2 sensor = robot.compose(scan.sensorPose);
  int c0, r0;
  frame_.worldToCell(sensor.x, sensor.y, c0, r0);
  const double maxR = beamMax(scan, opt_.maxRange);
  const int w = frame_.width(), h = frame_.height();
  const float lo = float(opt_.clampMin), hi = float(opt_.clampMax);
  const float miss = float(opt_.logOddsMiss), hitL = float(opt_.logOddsHit);
  auto inside = [&](int c, int r) { return c >= 0 && r >= 0 && c < w && r < h; };
  auto add = [&](size_t i, float l) {
    logOdds_[i] = std::min(hi, std::max(lo, logOdds_[i] + l));
    touched_[i] = 1;
  };
  // Beam directions by rotation of the first one (one sin/cos per scan, not per beam).
  const double a0 = sensor.yaw + scan.angleStart;
  const double cInc = std::cos(scan.angleIncrement), sInc = std::sin(scan.angleIncrement);
  double ca = std::cos(a0), sa = std::sin(a0);
  for (size_t b = 0; b < scan.ranges.size(); ++b) {
    if (b) {
      const double nc = ca * cInc - sa * sInc;
      sa = sa * cInc + ca * sInc;
      ca = nc;
    }
    const double r = scan.ranges[b];
    if (!scan.valid[b] || !(r > 0) || r >= maxR) continue;
    int c1, r1, cf, rf;
    const double rFree = std::max(0.0, r - opt_.freeShort);
    frame_.worldToCell(sensor.x + r * ca, sensor.y + r * sa, c1, r1);
    frame_.worldToCell(sensor.x + rFree * ca, sensor.y + rFree * sa, cf, rf);
    if (inside(c0, r0) && inside(cf, rf)) {
      // Both ends inside the rectangle: so is the whole segment; walk indices unchecked.
      const int dx = std::abs(cf - c0), dy = -std::abs(rf - r0);
      const int sx = c0 < cf ? 1 : -1, sy = r0 < rf ? 1 : -1;
      const ptrdiff_t stepY = ptrdiff_t(sy) * w;
      int err = dx + dy, x = c0, y = r0;
      size_t i = size_t(r0) * size_t(w) + size_t(c0);
      while (x != cf || y != rf) {
        add(i, miss);
        const int e2 = 2 * err;
        if (e2 >= dy) err += dy, x += sx, i += sx;
        if (e2 <= dx) err += dx, y += sy, i += stepY;
      }
    } else {
      bresenham(c0, r0, cf, rf, [&](int c, int rr) {
        if (inside(c, rr)) add(size_t(rr) * size_t(w) + size_t(c), miss);
      });
    }
    if (inside(c1, r1)) add(size_t(r1) * size_t(w) + size_t(c1), hitL);
    ++beams_;
  }
}

maps::OccupancyGrid OccupancyMapper::grid() const {
  maps::OccupancyGrid g = frame_;
  const double lo = std::log(opt_.occupiedProb / (1 - opt_.occupiedProb));
  const double lf = std::log(opt_.freeProb / (1 - opt_.freeProb));
  for (size_t i = 0; i < g.size(); ++i) {
    if (!touched_[i]) continue;
    const double l = logOdds_[i];
    if (opt_.trinary)
      g.cells()[i] = l >= lo ? maps::OccupancyGrid::kOccupied : l <= lf ? maps::OccupancyGrid::kFree
                                                                         : maps::OccupancyGrid::kUnknown;
    else
      g.cells()[i] = int8_t(std::lround(100.0 * (1.0 - 1.0 / (1.0 + std::exp(l)))));
  }
  return g;
}

maps::OccupancyGrid buildOccupancyMap(const std::vector<RawlogStep>& steps, const std::vector<Pose2>& poses,
                                      const OccupancyMappingOptions& opt, size_t* beamsUsed) {
  if (steps.size() != poses.size()) throw std::invalid_argument("buildOccupancyMap: steps and poses differ in length");
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  for (size_t k = 0; k < steps.size(); ++k)
    for (const auto& s : steps[k].scans) {
      const Pose2 sensor = poses[k].compose(s.sensorPose);
      xmin = std::min(xmin, sensor.x), xmax = std::max(xmax, sensor.x);
      ymin = std::min(ymin, sensor.y), ymax = std::max(ymax, sensor.y);
      const double maxR = beamMax(s, opt.maxRange);
      for (size_t b = 0; b < s.ranges.size(); ++b) {
        const double r = s.ranges[b];
        if (!s.valid[b] || !(r > 0) || r >= maxR) continue;
        const double a = sensor.yaw + s.angleStart + double(b) * s.angleIncrement;
        const double x = sensor.x + r * std::cos(a), y = sensor.y + r * std::sin(a);
        xmin = std::min(xmin, x), xmax = std::max(xmax, x);
        ymin = std::min(ymin, y), ymax = std::max(ymax, y);
      }
    }
  if (xmin > xmax) throw BadInput("no laser scan with a pose to map");
  OccupancyMapper m(xmin, ymin, xmax, ymax, opt);
  for (size_t k = 0; k < steps.size(); ++k)
    for (const auto& s : steps[k].scans) m.integrate(poses[k], s);
  if (beamsUsed) *beamsUsed = m.beamsUsed();
  return m.grid();
}

std::vector<std::optional<Pose2>> posesAtSteps(const std::vector<RawlogStep>& steps,
                                               const std::vector<StampedPose2>& traj, double maxDt) {
  std::vector<double> t(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) t[k] = steps[k].t;
  TimeMatchOptions opt;
  opt.snapDt = maxDt;
  return posesAtTimes(t, traj, opt, "matching the rawlog's steps to the poses by time");
}

double endpointHitRatio(const maps::OccupancyGrid& map, const std::vector<RawlogStep>& steps,
                        const std::vector<Pose2>& poses, double maxRange) {
  size_t n = 0, hit = 0;
  for (size_t k = 0; k < steps.size(); ++k)
    for (const auto& s : steps[k].scans) {
      const Pose2 sensor = poses[k].compose(s.sensorPose);
      const double maxR = beamMax(s, maxRange);
      for (size_t b = 0; b < s.ranges.size(); ++b) {
        const double r = s.ranges[b];
        if (!s.valid[b] || !(r > 0) || r >= maxR) continue;
        const double a = sensor.yaw + s.angleStart + double(b) * s.angleIncrement;
        int c, rr;
        map.worldToCell(sensor.x + r * std::cos(a), sensor.y + r * std::sin(a), c, rr);
        ++n;
        hit += map.inside(c, rr) && map.isOccupied(c, rr);
      }
    }
  return n ? double(hit) / double(n) : 0.0;
}

}  // namespace amr::io
