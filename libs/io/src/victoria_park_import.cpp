// Victoria Park (Guivant & Nebot 2001) in the iSAM text format: ODOMETRY i j dx dy dth + upper
// triangle of its noise; LANDMARK i l x y + noise (Cartesian, robot frame). One step per pose
// node; landmark observations become range = hypot(x, y), bearing = atan2(y, x) with GTSAM's
// conversion of the nominal noise: sigma_r = sqrt(cxx), sigma_b = sqrt(cxx / 10).
// Step times from the original dead reckoning (aa3_dr.mat): the car model of Guivant & Nebot (2001, eq. 2-3),
// centre speed v_c = v_e / (1 - tan(alpha) H / L) from the encoder speed v_e and steering alpha, heading rate
// v_c tan(alpha) / L, integrated per sample; the steps get the times at which it had driven as far as the
// graph's odometry (arc_length_timing.cpp). Its heading at those times is compared with the graph's as a check.
#include <algorithm>
#include <cmath>

#include "amr/core/error.hpp"
#include "amr/io/arc_length_timing.hpp"
#include "amr/io/importers.hpp"
#include "amr/io/mat_file.hpp"
#include "amr/io/text_lines.hpp"

namespace amr::io {
namespace {

/// Equal-length, finite vectors `names` of a MAT-file; BadInput naming the file and variable otherwise.
std::vector<std::vector<double>> matColumns(const std::filesystem::path& file, const std::vector<std::string>& names) {
  const MatFile m = readMatFile(file);
  std::vector<std::vector<double>> out;
  for (const auto& n : names) {
    out.push_back(m.vector(n));
    if (out.back().size() != out.front().size())
      throwBadInput(m.file, "variable '" + n + "' has " + std::to_string(out.back().size()) + " values, '" + names[0] +
                                "' " + std::to_string(out.front().size()));
    for (size_t i = 0; i < out.back().size(); ++i)
      if (!std::isfinite(out.back()[i]))
        throwBadInput(m.file, "variable '" + n + "' value " + std::to_string(i + 1) + " is not finite");
  }
  if (out.front().size() < 2) throwBadInput(m.file, "variable '" + names[0] + "' has fewer than 2 values");
  return out;
}

void timeSteps(ImportedLog& out, const VictoriaParkOptions& opt) {
  const auto f = opt.deadReckoning.string();
  const auto c = matColumns(opt.deadReckoning, {"time", "speed", "steering"});
  const auto &tm = c[0], &ve = c[1], &al = c[2];
  std::vector<double> t(tm.size()), S(tm.size(), 0.0), heading(tm.size(), 0.0);
  for (size_t i = 0; i < tm.size(); ++i) {
    t[i] = tm[i] / 1000;
    if (i > 0 && !(tm[i] >= tm[i - 1]))
      throwBadInput(f, "variable 'time' decreases at value " + std::to_string(i + 1));
    if (std::abs(al[i]) >= 1.5) throwBadInput(f, "variable 'steering' value " + std::to_string(i + 1) + " beyond 1.5 rad");
  }
  const double L = opt.wheelbase, H = opt.encoderOffset;
  for (size_t i = 1; i < tm.size(); ++i) {
    const double dt = t[i] - t[i - 1], ta = std::tan(al[i - 1]);
    const double vc = ve[i - 1] / (1 - ta * H / L);
    S[i] = S[i - 1] + std::abs(vc) * dt;
    heading[i] = heading[i - 1] + vc * ta / L * dt;
  }
  std::vector<double> s(out.steps.size(), 0.0), graphHeading(out.steps.size(), 0.0);
  for (size_t k = 1; k < out.steps.size(); ++k) {
    const auto& o = out.steps[k].odometry;
    s[k] = s[k - 1] + (o ? std::hypot(o->delta.x, o->delta.y) : 0.0);
    graphHeading[k] = graphHeading[k - 1] + (o ? o->delta.yaw : 0.0);
  }
  const auto times = timesByArcLength(s, t, S);
  std::vector<double> residual;
  for (size_t k = 0; k < out.steps.size(); ++k) {
    out.steps[k].t = times[k];
    for (auto& l : out.steps[k].landmarks) l.t = times[k];
    const size_t i = size_t(std::lower_bound(t.begin(), t.end(), times[k]) - t.begin());
    const size_t j = std::min(i, t.size() - 1);
    const double f2 = j > 0 && t[j] > t[j - 1] ? (times[k] - t[j - 1]) / (t[j] - t[j - 1]) : 1.0;
    const double h = j > 0 ? heading[j - 1] + std::clamp(f2, 0.0, 1.0) * (heading[j] - heading[j - 1]) : heading[0];
    residual.push_back(std::abs(h - graphHeading[k]) * 180 / kPi);
  }
  std::sort(residual.begin(), residual.end());
  const double worst = residual.back();
  out.metrics["timing_distance_graph_m"] = s.back();
  out.metrics["timing_distance_dead_reckoning_m"] = S.back();
  out.metrics["timing_heading_residual_max_deg"] = worst;
  out.metrics["timing_heading_residual_median_deg"] = residual[residual.size() / 2];
  out.notes.push_back("steps timed by distance travelled against " + opt.deadReckoning.filename().string() + ": " +
                      std::to_string(s.back()) + " m (graph) vs " + std::to_string(S.back()) +
                      " m; heading at the step times within " + std::to_string(worst) + " deg of the graph's (median " +
                      std::to_string(residual[residual.size() / 2]) + " deg)");
}

void readGps(ImportedLog& out, const VictoriaParkOptions& opt) {
  const auto c = matColumns(opt.gps, {"timeGps", "Lo_m", "La_m"});
  for (size_t i = 0; i < c[0].size(); ++i) out.reference.push_back({c[0][i] / 1000, {c[1][i], c[2][i], 0}});
  std::stable_sort(out.reference.begin(), out.reference.end(),
                   [](const StampedPose2& a, const StampedPose2& b) { return a.t < b.t; });
  size_t gaps = 0;
  for (size_t i = 1; i < out.reference.size(); ++i) gaps += out.reference[i].t - out.reference[i - 1].t > 2.0;
  out.metrics["gps_fixes"] = double(out.reference.size());
  out.metrics["gps_gaps_over_2s"] = double(gaps);
}

}  // namespace

ImportedLog importVictoriaPark(const std::filesystem::path& file, const VictoriaParkOptions& opt) {
  ImportedLog out;
  TextLines src(file);
  std::string line;
  long current = -1;
  RawlogStep step;
  // Every step carries its (possibly empty) observation: MRPT's kf-slam requires one per sensory frame.
  const auto finish = [&]() {
    if (step.landmarks.empty()) {
      RangeBearingScan sc;
      sc.t = step.t;
      sc.fieldOfView = kPi;
      step.landmarks.push_back(sc);
    }
    out.steps.push_back(std::move(step));
  };
  auto newStep = [&](long id) {
    if (current >= 0) finish();
    step = RawlogStep{};
    step.t = double(out.steps.size() + 1) * opt.dt;
    current = id;
  };
  while (src.next(line)) {
    const auto f = splitFields(line);
    if (f.empty() || f[0][0] == '#') continue;
    if (f[0] == "ODOMETRY") {
      if (f.size() != 12) src.fail("ODOMETRY has " + std::to_string(f.size()) + " fields, expected 12");
      const long i = parseIndexField(src, f[1], "i"), j = parseIndexField(src, f[2], "j");
      if (current < 0) newStep(i);
      if (i != current) src.fail("ODOMETRY from pose " + std::to_string(i) + ", expected the latest pose " +
                                 std::to_string(current));
      newStep(j);
      OdometryIncrement inc;
      inc.delta = {parseField(src, f[3], "dx"), parseField(src, f[4], "dy"), wrapAngle(parseField(src, f[5], "dtheta"))};
      double c[6];
      for (int k = 0; k < 6; ++k) c[k] = parseField(src, f[size_t(6 + k)], "covariance");
      Eigen::Matrix3d C;
      C << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
      inc.covariance = C;
      step.odometry = inc;
    } else if (f[0] == "LANDMARK") {
      if (f.size() != 8) src.fail("LANDMARK has " + std::to_string(f.size()) + " fields, expected 8");
      const long i = parseIndexField(src, f[1], "i");
      if (current < 0) newStep(i);
      if (i != current) src.fail("LANDMARK seen from pose " + std::to_string(i) + ", expected the latest pose " +
                                 std::to_string(current));
      const double x = parseField(src, f[3], "x"), y = parseField(src, f[4], "y");
      const double cxx = parseField(src, f[5], "cxx");
      if (step.landmarks.empty()) {
        RangeBearingScan sc;
        sc.t = step.t;
        sc.rangeStd = std::sqrt(std::max(0.0, cxx));
        sc.bearingStd = std::sqrt(std::max(0.0, cxx / 10));
        sc.fieldOfView = kPi;
        step.landmarks.push_back(sc);
      }
      auto& sc = step.landmarks.back();
      sc.items.push_back({parseIndexField(src, f[2], "l"), std::hypot(x, y), std::atan2(y, x)});
      sc.maxRange = std::max(sc.maxRange, std::hypot(x, y));
    } else {
      src.fail("unknown record '" + f[0] + "' (expected ODOMETRY or LANDMARK)");
    }
  }
  if (current >= 0) finish();
  if (out.steps.empty()) throwBadInput(file.string(), "no ODOMETRY/LANDMARK records");
  if (!opt.deadReckoning.empty()) timeSteps(out, opt);
  if (!opt.gps.empty()) readGps(out, opt);
  return out;
}

}  // namespace amr::io
