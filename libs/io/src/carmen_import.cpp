// CARMEN log import (ODOM / FLASER / RLASER lines, Radish "corrected" logs). Odometry increments
// come from successive ODOM lines only: an ODOM line with timestamp 0 follows each FLASER and
// re-bases the odometry onto the corrected pose, so it contributes no increment.
#include <cmath>

#include "amr/core/error.hpp"
#include "amr/io/importers.hpp"
#include "amr/io/text_lines.hpp"

namespace amr::io {

namespace {
struct LaserLine {
  std::vector<float> ranges;
  Pose2 pose;
  double t = 0;
};

LaserLine parseLaser(const TextLines& src, const std::vector<std::string>& f) {
  if (f.size() < 2) src.fail(f[0] + " has no beam count");
  const double nd = parseField(src, f[1], "beam count");
  if (nd < 1 || nd > 100000 || nd != std::floor(nd)) src.fail(f[0] + ": bad beam count '" + f[1] + "'");
  const size_t n = size_t(nd);
  // tag n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp [hostname logger_timestamp]
  const size_t need = 2 + n + 7;
  if (f.size() < need)
    src.fail(f[0] + " has " + std::to_string(f.size()) + " fields, expected at least " + std::to_string(need) +
             " for " + std::to_string(n) + " beams");
  LaserLine l;
  l.ranges.resize(n);
  for (size_t i = 0; i < n; ++i) l.ranges[i] = float(parseField(src, f[2 + i], "range"));
  l.pose = {parseField(src, f[2 + n], "x"), parseField(src, f[3 + n], "y"), wrapAngle(parseField(src, f[4 + n], "theta"))};
  l.t = parseField(src, f[8 + n], "ipc_timestamp");
  return l;
}
}  // namespace

ImportedLog importCarmen(const std::filesystem::path& file, const CarmenOptions& opt) {
  double maxRange = opt.maxRange;
  if (maxRange <= 0) {  // auto: the largest reading marks "no return"
    TextLines src(file);
    std::string line;
    double mx = 0;
    while (src.next(line)) {
      const auto f = splitFields(line);
      if (f.empty() || (f[0] != "FLASER" && f[0] != "RLASER")) continue;
      for (float r : parseLaser(src, f).ranges) mx = std::max(mx, double(r));
    }
    maxRange = 0.999 * mx;
  }
  ImportedLog out;
  TextLines src(file);
  std::string line;
  double frontOffset = 0, rearOffset = 0;
  std::optional<Pose2> lastOdo;
  Pose2 inc;
  bool haveInc = false;
  std::vector<RangeScan> rear;
  auto makeScan = [&](const LaserLine& l, double yaw, double offset) {
    RangeScan s;
    s.t = l.t;
    const size_t n = l.ranges.size();
    const double fov = kPi;
    s.sensorPose = {std::cos(yaw) * offset, std::sin(yaw) * offset, yaw};
    const bool odd = n % 2 == 1;
    s.angleIncrement = odd ? fov / double(n - 1) : fov / double(n);
    s.angleStart = -0.5 * fov + (!odd && opt.centredBeams ? 0.5 * s.angleIncrement : 0.0);
    s.maxRange = float(maxRange);
    s.rangeStd = 0.01;
    s.ranges = l.ranges;
    s.valid.resize(n);
    for (size_t i = 0; i < n; ++i) s.valid[i] = l.ranges[i] > 0 && l.ranges[i] < maxRange;
    return s;
  };
  while (src.next(line)) {
    const auto f = splitFields(line);
    if (f.empty() || f[0][0] == '#') continue;
    const std::string& tag = f[0];
    if (tag == "PARAM") {
      if (f.size() >= 3 && f[1] == "robot_frontlaser_offset") frontOffset = parseField(src, f[2], "value");
      if (f.size() >= 3 && f[1] == "robot_rearlaser_offset") rearOffset = parseField(src, f[2], "value");
    } else if (tag == "ODOM") {
      if (f.size() < 8)
        src.fail("ODOM has " + std::to_string(f.size()) + " fields, expected at least 8 (ODOM x y theta tv rv accel ts)");
      const Pose2 p{parseField(src, f[1], "x"), parseField(src, f[2], "y"), wrapAngle(parseField(src, f[3], "theta"))};
      const double ts = parseField(src, f[7], "ipc_timestamp");
      if (ts != 0 && lastOdo) {
        inc = inc.compose(lastOdo->between(p));
        haveInc = true;
      }
      lastOdo = p;  // timestamp 0: re-based onto the corrected pose, no motion
    } else if (tag == "FLASER") {
      const auto l = parseLaser(src, f);
      RawlogStep s;
      s.t = l.t;
      OdometryIncrement oi;
      oi.delta = haveInc ? inc : Pose2{};
      s.odometry = oi;
      s.scans.push_back(makeScan(l, 0.0, frontOffset));
      for (auto& r : rear) s.scans.push_back(std::move(r));
      rear.clear();
      out.steps.push_back(std::move(s));
      // The logged laser pose is the corrected one: the robot is `frontOffset` behind it.
      out.reference.push_back({l.t, l.pose.compose({-frontOffset, 0, 0})});
      inc = {};
      haveInc = false;
    } else if (tag == "RLASER") {
      rear.push_back(makeScan(parseLaser(src, f), kPi, rearOffset));
    }
  }
  if (out.steps.empty()) throwBadInput(file.string(), "no FLASER line: not a CARMEN laser log");
  out.notes.push_back("max range (no-return threshold) " + std::to_string(maxRange) + " m");
  return out;
}

}  // namespace amr::io
