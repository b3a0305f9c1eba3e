// CARMEN log import (ODOM / FLASER / RLASER lines, Radish "corrected" logs). Odometry increments
// come from successive ODOM lines only: the ODOM line right after each FLASER repeats its corrected
// pose and re-bases the odometry onto it, so it contributes no increment (recognised by its pose, not
// by its timestamp, which some logs garble). Timestamps that cannot order the scans (constant, zero,
// repeated at low precision, decreasing, denormal garbage) are replaced by t = k x a nominal period.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstdlib>

#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr/io/importers.hpp"
#include "amr/io/text_lines.hpp"

namespace amr::io {

namespace {
// Any number strtod reads, denormals and underflow to 0 included (std::stod rejects those as out of
// range); infinities, NaN, overflow and trailing garbage are refused naming the line.
double parseNumber(const TextLines& src, const std::string& s, const char* what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  const bool underflow = errno == ERANGE && std::abs(v) <= 1.0;
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) || (errno == ERANGE && !underflow))
    src.fail(std::string("field ") + what + " '" + s + "' is not a number");
  return v;
}

struct LaserLine {
  std::vector<float> ranges;
  Pose2 pose;
  double t = 0;
};

LaserLine parseLaser(const TextLines& src, const std::vector<std::string>& f) {
  if (f.size() < 2) src.fail(f[0] + " has no beam count");
  const double nd = parseNumber(src, f[1], "beam count");
  if (nd < 1 || nd > 100000 || nd != std::floor(nd)) src.fail(f[0] + ": bad beam count '" + f[1] + "'");
  const size_t n = size_t(nd);
  // tag n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp [hostname logger_timestamp]
  const size_t need = 2 + n + 7;
  if (f.size() < need)
    src.fail(f[0] + " has " + std::to_string(f.size()) + " fields, expected at least " + std::to_string(need) +
             " for " + std::to_string(n) + " beams");
  LaserLine l;
  l.ranges.resize(n);
  for (size_t i = 0; i < n; ++i) l.ranges[i] = float(parseNumber(src, f[2 + i], "range"));
  l.pose = {parseNumber(src, f[2 + n], "x"), parseNumber(src, f[3 + n], "y"), wrapAngle(parseNumber(src, f[4 + n], "theta"))};
  l.t = parseNumber(src, f[8 + n], "ipc_timestamp");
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
  Pose2 lastLaser;
  bool afterLaser = false;  // a FLASER since the last ODOM line
  size_t noMotion = 0;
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
      if (f.size() >= 3 && f[1] == "robot_frontlaser_offset") frontOffset = parseNumber(src, f[2], "value");
      if (f.size() >= 3 && f[1] == "robot_rearlaser_offset") rearOffset = parseNumber(src, f[2], "value");
    } else if (tag == "ODOM") {
      if (f.size() < 8)
        src.fail("ODOM has " + std::to_string(f.size()) + " fields, expected at least 8 (ODOM x y theta tv rv accel ts)");
      const Pose2 p{parseNumber(src, f[1], "x"), parseNumber(src, f[2], "y"), wrapAngle(parseNumber(src, f[3], "theta"))};
      parseNumber(src, f[7], "ipc_timestamp");
      const bool rebase = afterLaser && std::abs(p.x - lastLaser.x) < 1e-6 && std::abs(p.y - lastLaser.y) < 1e-6 &&
                          std::abs(wrapAngle(p.yaw - lastLaser.yaw)) < 1e-6;
      if (!rebase && lastOdo) {
        inc = inc.compose(lastOdo->between(p));
        haveInc = true;
      }
      lastOdo = p;  // a re-base: the corrected pose, no motion
      afterLaser = false;
    } else if (tag == "FLASER") {
      const auto l = parseLaser(src, f);
      RawlogStep s;
      s.t = l.t;
      OdometryIncrement oi;
      oi.delta = haveInc ? inc : Pose2{};
      noMotion += !haveInc && !out.steps.empty();
      s.odometry = oi;
      s.scans.push_back(makeScan(l, 0.0, frontOffset));
      for (auto& r : rear) s.scans.push_back(std::move(r));
      rear.clear();
      out.steps.push_back(std::move(s));
      // The logged laser pose is the corrected one: the robot is `frontOffset` behind it.
      out.reference.push_back({l.t, l.pose.compose({-frontOffset, 0, 0})});
      inc = {};
      haveInc = false;
      lastLaser = l.pose;
      afterLaser = true;
    } else if (tag == "RLASER") {
      rear.push_back(makeScan(parseLaser(src, f), kPi, rearOffset));
    }
  }
  if (out.steps.empty()) throwBadInput(file.string(), "no FLASER line: not a CARMEN laser log");
  // Step times: kept when they increase; a few out-of-order scans (Intel: 4 of 910, by 0.05-0.9 s) are put
  // half-way between their neighbours; when many do not increase (constant, zero, low precision) every
  // scan k gets t = k x nominalPeriod. The reference poses follow.
  size_t notIncreasing = 0;
  for (size_t k = 1; k < out.steps.size(); ++k) notIncreasing += !(out.steps[k].t > out.steps[k - 1].t);
  if (notIncreasing > 0) {
    const double t0 = out.steps.front().t;
    const bool constant = std::all_of(out.steps.begin(), out.steps.end(), [&](const RawlogStep& s) { return s.t == t0; });
    const bool few = !constant && notIncreasing * 100 <= out.steps.size();
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", t0);
    const std::string what = constant ? std::string("all ") + b
                                      : std::to_string(notIncreasing) + " of " + std::to_string(out.steps.size() - 1) +
                                            " FLASER timestamps do not increase";
    if (few) {
      for (size_t k = 1; k < out.steps.size(); ++k) {
        double& t = out.steps[k].t;
        const double prev = out.steps[k - 1].t;
        if (t > prev) continue;
        const double next = k + 1 < out.steps.size() ? out.steps[k + 1].t : prev + 2 * opt.nominalPeriod;
        t = next > prev ? 0.5 * (prev + next) : prev + 1e-3;
      }
      out.notes.push_back(file.filename().string() + ": " + what +
                          ": each such scan's time set half-way between its neighbours (also for the reference poses)");
    } else {
      for (size_t k = 0; k < out.steps.size(); ++k) out.steps[k].t = double(k) * opt.nominalPeriod;
      out.notes.push_back(file.filename().string() + ": the FLASER timestamps cannot order the scans (" + what +
                          "): synthesised monotone times t = k x " + formatNumber(opt.nominalPeriod) +
                          " s (scan k), also for the reference poses");
    }
    for (size_t k = 0; k < out.steps.size(); ++k) {
      for (auto& sc : out.steps[k].scans) sc.t = out.steps[k].t;
      out.reference[k].t = out.steps[k].t;
    }
  }
  if (noMotion * 2 > out.steps.size())
    out.notes.push_back(file.filename().string() + ": " + std::to_string(noMotion) + " of " +
                        std::to_string(out.steps.size() - 1) +
                        " scans have no odometry motion before them (the log's ODOM lines only re-base onto the "
                        "corrected poses): their increments are zero");
  out.notes.push_back("max range (no-return threshold) " + std::to_string(maxRange) + " m");
  return out;
}

}  // namespace amr::io
