#pragma once
// A picture of a map to draw results on (paths, roadmaps, cells, ellipses), with a scale bar,
// saved as PNG atomically. Every app's picture starts from one of these.
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "amr/maps/occupancy_grid.hpp"

namespace amr::maps {

class MapCanvas {
 public:
  /// `scale` pixels per cell (0 = choose so the longer side is about 1000 px, at least 1).
  explicit MapCanvas(const OccupancyGrid& grid, double scale = 0);

  cv::Mat& image() { return img_; }
  double scale() const { return scale_; }
  /// World point -> pixel (sub-pixel precision).
  cv::Point2d toPixel(double x, double y) const;
  cv::Point toPixelInt(double x, double y) const;

  void polyline(const std::vector<cv::Point2d>& worldPts, const cv::Scalar& bgr, int thickness = 2);
  void line(double x0, double y0, double x1, double y1, const cv::Scalar& bgr, int thickness = 1);
  void circle(double x, double y, double radiusPx, const cv::Scalar& bgr, int thickness = -1);
  /// Covariance ellipse of a 2x2 covariance [sxx sxy; sxy syy] at `sigmas` standard deviations.
  void ellipse(double x, double y, double sxx, double sxy, double syy, double sigmas, const cv::Scalar& bgr,
               int thickness = 1);
  void text(const std::string& s, cv::Point px, const cv::Scalar& bgr, double size = 0.5);
  /// Legend entries stacked in the top-left corner.
  void legend(const std::vector<std::pair<std::string, cv::Scalar>>& entries);
  /// A scale bar of a round length in the bottom-left corner.
  void scaleBar();
  /// Writes PNG atomically (adds the scale bar if not yet drawn).
  void save(const std::filesystem::path& png);

  static cv::Scalar color(const std::string& name);

 private:
  const OccupancyGrid* grid_;
  double scale_;
  cv::Mat img_;
  bool scaleBarDrawn_ = false;
};

/// Renders the map alone (with a scale bar) to PNG.
void renderMap(const OccupancyGrid& grid, const std::filesystem::path& png, double scale = 0);

}  // namespace amr::maps
