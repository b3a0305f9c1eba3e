// UTIAS MRCLAM import (Leung et al., IJRR 30(8), 2011). Odometry records are velocity commands
// (v, w) holding until the next record; a unicycle integrates them exactly (circular arcs) between
// step times. Steps are placed at each distinct measurement time (and at least every maxStepDt);
// measured barcodes map to subject numbers via Barcodes.dat, landmarks are subjects 6..20.
#include <algorithm>
#include <cmath>
#include <map>

#include "amr/core/error.hpp"
#include "amr/io/importers.hpp"
#include "amr/io/text_lines.hpp"

namespace amr::io {

namespace {
std::vector<std::vector<double>> readTable(const std::filesystem::path& file, size_t cols) {
  TextLines src(file);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (src.next(line)) {
    const auto f = splitFields(line);
    if (f.empty() || f[0][0] == '#') continue;
    if (f.size() != cols)
      src.fail("has " + std::to_string(f.size()) + " fields, expected " + std::to_string(cols));
    std::vector<double> r;
    for (const auto& s : f) r.push_back(parseField(src, s, "value"));
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throwBadInput(file.string(), "no data rows");
  return rows;
}

/// Pose after moving with (v, w) for dt from p (exact unicycle arc).
Pose2 integrate(const Pose2& p, double v, double w, double dt) {
  if (std::abs(w) < 1e-9) return p.compose({v * dt, 0, 0});
  const double th = w * dt, r = v / w;
  return p.compose({r * std::sin(th), r * (1 - std::cos(th)), th});
}
}  // namespace

ImportedLog importMrclam(const std::filesystem::path& dir, const MrclamOptions& opt) {
  if (!std::filesystem::is_directory(dir)) throwBadInput(dir.string(), "not a directory");
  if (opt.robot < 1 || opt.robot > 5) throw BadInput("--robot: must be 1..5, got " + std::to_string(opt.robot));
  const std::string r = "Robot" + std::to_string(opt.robot);
  const auto barcodes = readTable(existingPlainOrGz(dir / "Barcodes.dat"), 2);
  const auto lmRows = readTable(existingPlainOrGz(dir / "Landmark_Groundtruth.dat"), 5);
  // Vicon is optional: several public copies of Datasets 1-5, 8, 9 lack the (large) ground-truth files.
  const auto gtFile = dir / (r + "_Groundtruth.dat");
  const auto gtFound = plainOrGz(gtFile);
  const auto gt = gtFound ? readTable(*gtFound, 4) : std::vector<std::vector<double>>{};
  const auto odo = readTable(existingPlainOrGz(dir / (r + "_Odometry.dat")), 3);
  const auto meas = readTable(existingPlainOrGz(dir / (r + "_Measurement.dat")), 4);

  ImportedLog out;
  if (!gtFound)
    out.notes.push_back(gtFile.filename().string() + " (or .gz) is absent: the import has no Vicon reference poses");
  std::map<int, int> subjectOfBarcode;
  for (const auto& b : barcodes) subjectOfBarcode[int(b[1])] = int(b[0]);
  std::map<int, size_t> landmarkIndex;
  for (const auto& l : lmRows) {
    landmarkIndex[int(l[0])] = out.landmarks.size();
    out.landmarks.push_back({int(l[0]), l[1], l[2]});
  }

  // Step times: distinct measurement stamps, padded so no gap exceeds maxStepDt.
  const double t0 = odo.front()[0], t1 = odo.back()[0];
  std::vector<double> stamps;
  for (const auto& m : meas)
    if (m[0] >= t0 && m[0] <= t1 && (stamps.empty() || m[0] > stamps.back())) stamps.push_back(m[0]);
  std::vector<double> times{t0};
  for (double t : stamps) {
    while (t - times.back() > opt.maxStepDt) times.push_back(times.back() + opt.maxStepDt);
    if (t > times.back()) times.push_back(t);
  }
  while (t1 - times.back() > opt.maxStepDt) times.push_back(times.back() + opt.maxStepDt);

  size_t oi = 0, mi = 0, gi = 0;
  while (mi < meas.size() && meas[mi][0] < t0) ++mi, ++out.dropped;
  double tPrev = t0;
  for (double t : times) {
    RawlogStep s;
    s.t = t;
    // Integrate the commands over [tPrev, t].
    Pose2 d;
    double tc = tPrev;
    while (tc < t) {
      while (oi + 1 < odo.size() && odo[oi + 1][0] <= tc) ++oi;
      const double tNext = oi + 1 < odo.size() ? std::min(t, odo[oi + 1][0]) : t;
      d = integrate(d, odo[oi][1], odo[oi][2], tNext - tc);
      tc = tNext;
    }
    OdometryIncrement inc;
    inc.delta = d;
    s.odometry = inc;
    RangeBearingScan sc;
    sc.t = t;
    sc.maxRange = 0;
    sc.fieldOfView = kPi;
    // Noise of the camera measurements against Vicon over Dataset 6 (robots 1-5, robust sigmas 0.08-0.18 m and
    // 0.3-0.7 deg; plain std 0.12-0.21 m, 0.6-5 deg with outliers).
    sc.rangeStd = 0.15;
    sc.bearingStd = deg2rad(1.0);
    while (mi < meas.size() && meas[mi][0] <= t) {
      const auto& m = meas[mi++];
      auto it = subjectOfBarcode.find(int(m[1]));
      if (it == subjectOfBarcode.end() || !landmarkIndex.count(it->second)) {
        ++out.dropped;  // another robot, or a barcode not in Barcodes.dat
        continue;
      }
      sc.items.push_back({opt.knownIds ? it->second : -1, m[2], wrapAngle(m[3])});
      sc.maxRange = std::max(sc.maxRange, m[2]);
    }
    // Every step carries its (possibly empty) observation: MRPT's kf-slam requires one per sensory frame.
    s.landmarks.push_back(std::move(sc));
    // Vicon pose interpolated at t (when inside the ground-truth span).
    while (gi + 1 < gt.size() && gt[gi + 1][0] < t) ++gi;
    if (gi + 1 < gt.size() && gt[gi][0] <= t) {
      const auto &a = gt[gi], &b = gt[gi + 1];
      const double u = b[0] > a[0] ? (t - a[0]) / (b[0] - a[0]) : 0.0;
      out.reference.push_back({t, {a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]),
                                   wrapAngle(a[3] + u * wrapAngle(b[3] - a[3]))}});
    }
    out.steps.push_back(std::move(s));
    tPrev = t;
  }
  out.dropped += meas.size() - mi;
  return out;
}

}  // namespace amr::io
