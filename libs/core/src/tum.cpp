#include "amr/core/tum.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"

namespace amr {

std::vector<StampedPose2> readTum(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throwBadInput(file.string(), "cannot open TUM trajectory");
  std::vector<StampedPose2> out;
  std::string line;
  long lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> v;
    double d;
    while (ss >> d) v.push_back(d);
    if (!ss.eof()) throwBadInput(file.string(), lineNo, "not a number in TUM row");
    if (v.size() != 8)
      throwBadInput(file.string(), lineNo,
                    "TUM row has " + std::to_string(v.size()) + " fields, expected 8 (t x y z qx qy qz qw)");
    for (double x : v)
      if (!std::isfinite(x)) throwBadInput(file.string(), lineNo, "non-finite value in TUM row");
    const double qx = v[4], qy = v[5], qz = v[6], qw = v[7];
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    out.push_back({v[0], {v[1], v[2], yaw}});
  }
  return out;
}

void writeTum(const std::filesystem::path& file, const std::vector<StampedPose2>& poses) {
  AtomicFile f(file);
  auto& o = f.stream();
  o << "# t x y z qx qy qz qw\n";
  for (const auto& p : poses) {
    const double h = 0.5 * p.pose.yaw;
    o << formatNumber(p.t) << ' ' << formatNumber(p.pose.x) << ' ' << formatNumber(p.pose.y) << " 0 0 0 "
      << formatNumber(std::sin(h)) << ' ' << formatNumber(std::cos(h)) << '\n';
  }
  f.commit();
}

}  // namespace amr
