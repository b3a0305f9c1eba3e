// Cost of one EKF-SLAM observation update against the number of landmarks n (50 ... 2000): a map of n
// landmarks is built, then one re-observation is fused repeatedly (best of several repetitions per n; the
// update is O(n^2)). Prints a table (n, state dim, us per update, us / n^2) and writes a log-log PNG with the
// measured points and an n^2 reference line, plus the least-squares slope of log(time) on log(n).
// usage: bench_slam_scaling [OUT.png]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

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
  // Plot.
  const int W = 700, H = 500, m = 60;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const double lx0 = std::log10(40.0), lx1 = std::log10(2500.0);
  const double ly0 = std::floor(std::log10(*std::min_element(us.begin(), us.end()))),
               ly1 = std::ceil(std::log10(*std::max_element(us.begin(), us.end())));
  auto P = [&](double n, double t) {
    return cv::Point(int(m + (std::log10(n) - lx0) / (lx1 - lx0) * (W - 2 * m)),
                     int(H - m - (std::log10(t) - ly0) / (ly1 - ly0) * (H - 2 * m)));
  };
  cv::rectangle(img, {m, m}, {W - m, H - m}, cv::Scalar(0, 0, 0), 1);
  for (double e = ly0; e <= ly1; e += 1) {
    cv::line(img, P(40, std::pow(10, e)), P(2500, std::pow(10, e)), cv::Scalar(220, 220, 220), 1);
    cv::putText(img, std::to_string(int(e)) == "0" ? "1 us" : ("1e" + std::to_string(int(e)) + " us"),
                P(40, std::pow(10, e)) + cv::Point(-58, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
  }
  for (int n : {50, 100, 200, 500, 1000, 2000}) {
    cv::line(img, P(n, std::pow(10, ly0)), P(n, std::pow(10, ly1)), cv::Scalar(220, 220, 220), 1);
    cv::putText(img, std::to_string(n), P(n, std::pow(10, ly0)) + cv::Point(-12, 18), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1);
  }
  // n^2 reference through the last point.
  const double c = us.back() / (double(ns.back()) * ns.back());
  cv::line(img, P(50, c * 50 * 50), P(2000, c * 2000 * 2000), cv::Scalar(0, 160, 0), 1, cv::LINE_AA);
  for (int i = 0; i + 1 < k; ++i)
    cv::line(img, P(ns[size_t(i)], us[size_t(i)]), P(ns[size_t(i + 1)], us[size_t(i + 1)]), cv::Scalar(0, 0, 200), 2,
             cv::LINE_AA);
  for (int i = 0; i < k; ++i) cv::circle(img, P(ns[size_t(i)], us[size_t(i)]), 4, cv::Scalar(0, 0, 200), -1);
  char buf[160];
  std::snprintf(buf, sizeof buf, "EKF-SLAM update time vs landmarks (log-log), slope %.2f", slope);
  cv::putText(img, buf, {m, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1);
  cv::putText(img, "red: measured, green: n^2", {m + 10, m + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);
  cv::putText(img, "landmarks n", {W / 2 - 40, H - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);
  cv::imwrite(png, img);
  std::printf("wrote %s\n", png.c_str());
  return 0;
}
