// Cost of one EKF-SLAM observation update against the number of landmarks n (50 ... 2000): a map of n
// landmarks is built, then one re-observation is fused repeatedly (best of several repetitions per n; the
// update is O(n^2)). Prints a table (n, state dim, us per update, us / n^2) and writes a log-log PNG (amr/core/plot.hpp) with the
// measured points and an n^2 reference line, plus the least-squares slope of log(time) on log(n).
// usage: bench_slam_scaling [OUT.png]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "amr/core/plot.hpp"
#include "amr/slam/ekf_slam.hpp"

using namespace amr;
using namespace amr::slam;

int main(int argc, char** argv) {
  const std::string png = argc > 1 ? argv[1] : "slam_update_scaling.png";
  const std::vector<int> ns = {50, 100, 200, 300, 500, 700, 1000, 1400, 2000};
  std::vector<double> us;
  std::printf("%6s %6s %12s %14s\n", "n", "dim", "us/update", "ns/(2n+3)^2");
  for (int n : ns) {
    EkfSlam slam;
    slam.reset({0, 0, 0}, Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal());
    // n landmarks on a ring around the robot, 20 per update.
    std::vector<localization::RangeBearingObs> obs;
    for (int i = 0; i < n; ++i) {
      obs.push_back({i, 5.0 + 0.001 * i, -kPi + 2 * kPi * (i + 0.5) / n});
      if (obs.size() == 20 || i == n - 1) {
        slam.update(obs, {}, 0.05, 0.01);
        obs.clear();
      }
    }
    const int reps = std::max(20, 200000000 / (n * n));
    double best = 1e300;
    for (int trial = 0; trial < 5; ++trial) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < reps; ++r) slam.update({{r % n, 5.0 + 0.001 * (r % n), -kPi + 2 * kPi * ((r % n) + 0.5) / n}}, {}, 0.05, 0.01);
      best = std::min(best, std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps);
    }
    const double d = double(slam.stateDim());
    us.push_back(best);
    std::printf("%6d %6d %12.2f %14.3f\n", n, int(d), best, 1000.0 * best / (d * d));
  }
  // Slope of log t on log n.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int k = int(ns.size());
  for (int i = 0; i < k; ++i) {
    const double x = std::log(double(ns[size_t(i)])), y = std::log(us[size_t(i)]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double slope = (k * sxy - sx * sy) / (k * sxx - sx * sx);
  std::printf("log-log slope %.2f (n^2 -> 2)\n", slope);
  // Plot (the plotting layer, log-log): measured points and an n^2 reference through the last one.
  Figure f;
  f.kind = Figure::Kind::Line;
  f.file = std::filesystem::path(png).filename().string();
  char buf[160];
  std::snprintf(buf, sizeof buf, "EKF-SLAM update time vs landmarks (log-log), slope %.2f", slope);
  f.title = buf;
  f.xlabel = "landmarks n";
  f.ylabel = "one update (us)";
  f.logScale = f.logX = true;
  f.width = 7;
  f.height = 5;
  Figure::Series meas, ref;
  meas.label = "measured";
  meas.color = "tab:red";
  meas.style = "o-";
  meas.width = 2;
  ref.label = "n^2";
  ref.color = "tab:green";
  ref.width = 1;
  const double c = us.back() / (double(ns.back()) * ns.back());
  for (int i = 0; i < k; ++i) {
    meas.x.push_back(ns[size_t(i)]);
    meas.y.push_back(us[size_t(i)]);
    ref.x.push_back(ns[size_t(i)]);
    ref.y.push_back(c * ns[size_t(i)] * ns[size_t(i)]);
  }
  f.series = {meas, ref};
  const auto dir = std::filesystem::path(png).parent_path();
  renderFigures({f}, dir.empty() ? std::filesystem::path(".") : dir);
  std::printf("wrote %s\n", png.c_str());
  return 0;
}
