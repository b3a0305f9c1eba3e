#include "amr/maps/map_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"

namespace amr::maps {

MapCanvas::MapCanvas(const OccupancyGrid& grid, double scale) : grid_(&grid), scale_(scale) {
  if (scale_ <= 0) {
    const int longer = std::max(grid.width(), grid.height());
    scale_ = std::max(1.0, std::floor(1000.0 / std::max(1, longer)));
    if (longer > 2000) scale_ = 2000.0 / longer;  // very large maps: downscale
  }
  const int w = std::max(1, int(std::lround(grid.width() * scale_)));
  const int h = std::max(1, int(std::lround(grid.height() * scale_)));
  cv::Mat cells(grid.height(), grid.width(), CV_8UC3);
  for (int r = 0; r < grid.height(); ++r) {
    auto* p = cells.ptr<cv::Vec3b>(grid.height() - 1 - r);
    for (int c = 0; c < grid.width(); ++c) {
      const int8_t v = grid.at(c, r);
      const uint8_t g = v < 0 ? 190 : static_cast<uint8_t>(255 - std::lround(v * 2.55));
      p[c] = v < 0 ? cv::Vec3b(200, 190, 185) : cv::Vec3b(g, g, g);
    }
  }
  cv::resize(cells, img_, cv::Size(w, h), 0, 0, scale_ >= 1 ? cv::INTER_NEAREST : cv::INTER_AREA);
}

cv::Point2d MapCanvas::toPixel(double x, double y) const {
  double gx, gy;
  grid_->worldToGrid(x, y, gx, gy);
  return {gx * scale_, (grid_->height() - gy) * scale_};
}

cv::Point MapCanvas::toPixelInt(double x, double y) const {
  const auto p = toPixel(x, y);
  return {int(std::lround(p.x)), int(std::lround(p.y))};
}

void MapCanvas::polyline(const std::vector<cv::Point2d>& pts, const cv::Scalar& bgr, int thickness) {
  if (pts.size() < 2) return;
  constexpr int kShift = 4;
  std::vector<cv::Point> px;
  px.reserve(pts.size());
  for (const auto& p : pts) {
    const auto q = toPixel(p.x, p.y);
    px.emplace_back(int(std::lround(q.x * (1 << kShift))), int(std::lround(q.y * (1 << kShift))));
  }
  cv::polylines(img_, px, false, bgr, thickness, cv::LINE_AA, kShift);
}

void MapCanvas::line(double x0, double y0, double x1, double y1, const cv::Scalar& bgr, int thickness) {
  cv::line(img_, toPixelInt(x0, y0), toPixelInt(x1, y1), bgr, thickness, cv::LINE_AA);
}

void MapCanvas::circle(double x, double y, double radiusPx, const cv::Scalar& bgr, int thickness) {
  cv::circle(img_, toPixelInt(x, y), std::max(1, int(std::lround(radiusPx))), bgr, thickness, cv::LINE_AA);
}

void MapCanvas::ellipse(double x, double y, double sxx, double sxy, double syy, double sigmas,
                        const cv::Scalar& bgr, int thickness) {
  // Eigen-decomposition of the 2x2 covariance.
  const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double l1 = std::max(0.0, tr / 2 + disc), l2 = std::max(0.0, tr / 2 - disc);
  const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy) - grid_->origin().yaw;
  const double px = scale_ / grid_->resolution();
  const cv::Size axes(std::max(1, int(std::lround(sigmas * std::sqrt(l1) * px))),
                      std::max(1, int(std::lround(sigmas * std::sqrt(l2) * px))));
  cv::ellipse(img_, toPixelInt(x, y), axes, -angle * 180.0 / 3.14159265358979, 0, 360, bgr, thickness,
              cv::LINE_AA);
}

void MapCanvas::text(const std::string& s, cv::Point px, const cv::Scalar& bgr, double size) {
  cv::putText(img_, s, px, cv::FONT_HERSHEY_SIMPLEX, size, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
  cv::putText(img_, s, px, cv::FONT_HERSHEY_SIMPLEX, size, bgr, 1, cv::LINE_AA);
}

void MapCanvas::legend(const std::vector<std::pair<std::string, cv::Scalar>>& entries) {
  int y = 20;
  for (const auto& [label, col] : entries) {
    cv::rectangle(img_, cv::Point(8, y - 10), cv::Point(22, y + 2), col, -1);
    text(label, cv::Point(28, y), cv::Scalar(0, 0, 0));
    y += 20;
  }
}

void MapCanvas::scaleBar() {
  scaleBarDrawn_ = true;
  const double pxPerMetre = scale_ / grid_->resolution();
  const double target = 0.2 * img_.cols / pxPerMetre;  // about a fifth of the width
  const double mag = std::pow(10.0, std::floor(std::log10(std::max(target, 1e-9))));
  double len = mag;
  for (double f : {2.0, 5.0, 10.0})
    if (f * mag <= target) len = f * mag;
  const int barPx = std::max(1, int(std::lround(len * pxPerMetre)));
  const int x0 = 12, y0 = img_.rows - 14;
  cv::rectangle(img_, cv::Point(x0 - 4, y0 - 22), cv::Point(x0 + barPx + 4, y0 + 6), cv::Scalar(255, 255, 255), -1);
  cv::rectangle(img_, cv::Point(x0, y0 - 3), cv::Point(x0 + barPx, y0 + 3), cv::Scalar(0, 0, 0), -1);
  text(formatNumber(len) + " m", cv::Point(x0, y0 - 8), cv::Scalar(0, 0, 0), 0.45);
}

void MapCanvas::save(const std::filesystem::path& png) {
  if (!scaleBarDrawn_) scaleBar();
  AtomicPath tmp(png);
  bool ok = false;
  try {
    ok = cv::imwrite(tmp.temp().string(), img_);
  } catch (const cv::Exception&) {
  }
  if (!ok) throwBadInput(png.string(), "cannot write PNG");
  tmp.commit();
}

cv::Scalar MapCanvas::color(const std::string& name) {
  static const std::map<std::string, cv::Scalar> k = {
      {"red", {40, 40, 220}},   {"green", {60, 170, 40}},   {"blue", {200, 90, 20}},
      {"orange", {0, 140, 255}}, {"magenta", {180, 40, 180}}, {"cyan", {200, 190, 0}},
      {"gray", {120, 120, 120}}, {"black", {0, 0, 0}},       {"yellow", {0, 200, 230}}};
  const auto it = k.find(name);
  return it == k.end() ? cv::Scalar(0, 0, 0) : it->second;
}

void renderMap(const OccupancyGrid& grid, const std::filesystem::path& png, double scale) {
  MapCanvas canvas(grid, scale);
  canvas.save(png);
}

}  // namespace amr::maps
