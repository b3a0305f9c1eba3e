// Victoria Park (Guivant & Nebot 2001) in the iSAM text format: ODOMETRY i j dx dy dth + upper
// triangle of its noise; LANDMARK i l x y + noise (Cartesian, robot frame). One step per pose
// node; landmark observations become range = hypot(x, y), bearing = atan2(y, x) with GTSAM's
// conversion of the nominal noise: sigma_r = sqrt(cxx), sigma_b = sqrt(cxx / 10).
#include <cmath>

#include "amr/core/error.hpp"
#include "amr/io/importers.hpp"
#include "amr/io/text_lines.hpp"

namespace amr::io {

ImportedLog importVictoriaPark(const std::filesystem::path& file, const VictoriaParkOptions& opt) {
  ImportedLog out;
  TextLines src(file);
  std::string line;
  long current = -1;
  RawlogStep step;
  auto newStep = [&](long id) {
    if (current >= 0) out.steps.push_back(std::move(step));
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
  if (current >= 0) out.steps.push_back(std::move(step));
  if (out.steps.empty()) throwBadInput(file.string(), "no ODOMETRY/LANDMARK records");
  return out;
}

}  // namespace amr::io
