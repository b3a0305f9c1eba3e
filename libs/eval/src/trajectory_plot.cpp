// Picture of a trajectory evaluation, drawn with OpenCV: paths (left), ATE over time (right).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "amr/core/atomic_file.hpp"
#include "amr/eval/trajectory_metrics.hpp"

namespace amr::eval {

void plotTrajectories(const TrajectoryMetrics& m, const std::filesystem::path& png, const std::string& title) {
  const int W = 700, H = 700, PW = 600, M = 50;
  cv::Mat img(H, W + PW, CV_8UC3, cv::Scalar(255, 255, 255));
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto* v : {&m.alignedEstimate, &m.matchedTruth})
    for (const auto& p : *v) {
      xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
      ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
    }
  const double span = std::max({xmax - xmin, ymax - ymin, 1e-6});
  const double s = double(W - 2 * M) / span;
  auto px = [&](const Pose2& p) {
    return cv::Point(int(M + (p.x - xmin) * s), int(H - M - (p.y - ymin) * s));
  };
  auto draw = [&](const std::vector<Pose2>& v, const cv::Scalar& c, int th) {
    for (size_t i = 1; i < v.size(); ++i) cv::line(img, px(v[i - 1]), px(v[i]), c, th, cv::LINE_AA);
  };
  draw(m.matchedTruth, cv::Scalar(60, 160, 60), 2);
  draw(m.alignedEstimate, cv::Scalar(40, 40, 220), 1);
  cv::putText(img, "ground truth", {M, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(60, 160, 60), 1, cv::LINE_AA);
  cv::putText(img, "estimate (aligned)", {M + 130, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(40, 40, 220), 1,
              cv::LINE_AA);
  // 1 m scale bar, or a round length that fits.
  double bar = 1;
  while (bar * s > 200) bar /= 10;
  while (bar * s < 20) bar *= 10;
  cv::line(img, {M, H - 20}, {M + int(bar * s), H - 20}, cv::Scalar(0, 0, 0), 3);
  char buf[160];
  std::snprintf(buf, sizeof buf, "%g m", bar);
  cv::putText(img, buf, {M + int(bar * s) + 8, H - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1);
  // Error over time.
  const int x0 = W + 60, x1 = W + PW - 20, y0 = H - M, y1 = M;
  cv::rectangle(img, {x0, y1}, {x1, y0}, cv::Scalar(0, 0, 0), 1);
  const double t0 = m.t.front(), t1 = std::max(m.t.back(), t0 + 1e-9);
  const double emax = std::max(m.ateMax, 1e-9) * 1.1;
  for (size_t i = 1; i < m.t.size(); ++i) {
    auto q = [&](size_t k) {
      return cv::Point(int(x0 + (m.t[k] - t0) / (t1 - t0) * (x1 - x0)), int(y0 - m.ateErrors[k] / emax * (y0 - y1)));
    };
    cv::line(img, q(i - 1), q(i), cv::Scalar(200, 60, 0), 1, cv::LINE_AA);
  }
  std::snprintf(buf, sizeof buf, "ATE (m) over time, max %.3g m", m.ateMax);
  cv::putText(img, buf, {x0, y1 - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(buf, sizeof buf, "%.1f s", t1 - t0);
  cv::putText(img, buf, {x1 - 50, y0 + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(buf, sizeof buf, "ATE rmse %.4g m, RPE %.4g m / %.4g deg, %zu poses", m.ateRmse, m.rpeTransRmse,
                m.rpeRotRmseDeg, m.matched);
  cv::putText(img, title + ": " + buf, {M, H - 45 > 40 ? 45 : 45}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  AtomicPath tmp(png);
  cv::imwrite(tmp.temp().string(), img);
  tmp.commit();
}

}  // namespace amr::eval
