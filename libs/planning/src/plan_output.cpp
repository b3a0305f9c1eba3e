// Plan outputs (run-log conventions: atomic files; see docs/planning.md).
#include "amr/planning/plan_output.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "amr/core/csv.hpp"
#include "amr/maps/map_canvas.hpp"

namespace amr::planning {

nlohmann::json planToJson(const CSpace& cs, const Plan& plan, const std::string& method) {
  nlohmann::json j;
  j["method"] = method;
  j["found"] = plan.found;
  if (!plan.found) j["reason"] = plan.reason;
  nlohmann::json wp = nlohmann::json::array();
  for (const auto& p : plan.waypoints) {
    const Point w = cs.toWorld(p);
    wp.push_back({w.x, w.y});
  }
  j["waypoints"] = wp;
  if (!plan.headings.empty()) {
    const double yaw = cs.map.origin().yaw;
    nlohmann::json h = nlohmann::json::array();
    for (double t : plan.headings) h.push_back(std::atan2(std::sin(t + yaw), std::cos(t + yaw)));
    j["headings"] = h;
  }
  if (!plan.controls.empty()) {  // v in m/s
    nlohmann::json c = nlohmann::json::array();
    for (const auto& u : plan.controls) c.push_back({{"v", u.v * cs.resolution}, {"omega", u.omega}, {"duration", u.duration}});
    j["controls"] = c;
  }
  j["length"] = plan.found ? pathLength(plan.waypoints) * cs.resolution : 0.0;
  j["min_clearance"] = plan.found ? minClearance(cs, plan.waypoints) * cs.resolution : 0.0;
  j["time_ms"] = plan.timeMs;
  j["robot_radius"] = cs.robotRadius;
  j["stats"] = plan.stats;
  return j;
}

void writePlanCsv(const CSpace& cs, const Plan& plan, const std::filesystem::path& file) {
  CsvWriter w(file, {"i", "x", "y", "s", "clearance"});
  double s = 0;
  for (size_t i = 0; i < plan.waypoints.size(); ++i) {
    if (i > 0) s += dist(plan.waypoints[i - 1], plan.waypoints[i]) * cs.resolution;
    const Point p = cs.toWorld(plan.waypoints[i]);
    w.row({double(i), p.x, p.y, s, cs.clearanceAt(plan.waypoints[i]) * cs.resolution});
  }
  w.commit();
}

void drawPlan(const CSpace& cs, const Plan& plan, const Query& q, const std::filesystem::path& png) {
  maps::MapCanvas canvas(cs.map);
  cv::Mat& img = canvas.image();
  auto cellRect = [&](int c, int r) {  // adjacent cells share pixel borders: no gaps
    const Point w0 = cs.toWorld({double(c), double(r)}), w1 = cs.toWorld({double(c + 1), double(r + 1)});
    const cv::Point2d a = canvas.toPixel(w0.x, w0.y), b = canvas.toPixel(w1.x, w1.y);
    const int x0 = int(std::floor(std::min(a.x, b.x))), x1 = int(std::floor(std::max(a.x, b.x)));
    const int y0 = int(std::floor(std::min(a.y, b.y))), y1 = int(std::floor(std::max(a.y, b.y)));
    return cv::Rect(x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0)) & cv::Rect(0, 0, img.cols, img.rows);
  };
  auto blend = [&](int c, int r, const cv::Scalar& colour, double alpha) {
    const cv::Rect clip = cellRect(c, r);
    if (clip.area() == 0) return;
    cv::Mat roi = img(clip);
    cv::addWeighted(roi, 1 - alpha, cv::Mat(roi.size(), roi.type(), colour), alpha, 0, roi);
  };
  // C-space obstacles (grown by the robot radius) tinted.
  if (cs.robotRadius > 0) {
    for (int r = 0; r < cs.height; ++r)
      for (int c = 0; c < cs.width; ++c) {
        if (cs.freeMask[cs.idx(c, r)] || cs.map.isOccupied(c, r)) continue;
        blend(c, r, cv::Scalar(120, 120, 200), 0.4);
      }
  }
  // Potential (or navigation function) as a heat map: blue low, red high, clipped at the 95th percentile.
  if (!plan.heat.empty()) {
    std::vector<float> vals;
    for (float v : plan.heat)
      if (std::isfinite(v)) vals.push_back(v);
    if (!vals.empty()) {
      std::sort(vals.begin(), vals.end());
      const float lo = vals.front(), hi = std::max(vals[size_t(0.95 * double(vals.size() - 1))], lo + 1e-6f);
      cv::Mat level(1, 256, CV_8U), colours;
      for (int i = 0; i < 256; ++i) level.at<uint8_t>(0, i) = uint8_t(i);
      cv::applyColorMap(level, colours, cv::COLORMAP_JET);
      for (int r = 0; r < cs.height; ++r)
        for (int c = 0; c < cs.width; ++c) {
          const float v = plan.heat[cs.idx(c, r)];
          if (!std::isfinite(v)) continue;
          const int k = int(std::clamp((v - lo) / (hi - lo), 0.0f, 1.0f) * 255);
          const cv::Vec3b col = colours.at<cv::Vec3b>(0, k);
          blend(c, r, cv::Scalar(col[0], col[1], col[2]), 0.6);
        }
    }
  }
  auto world = [&](const Polyline& p) {
    std::vector<cv::Point2d> out;
    for (const auto& g : p) {
      const Point w = cs.toWorld(g);
      out.push_back({w.x, w.y});
    }
    return out;
  };
  const int thin = 1;
  for (const auto& c : plan.channel) {
    std::vector<cv::Point> px;
    for (const auto& g : c) {
      const Point w = cs.toWorld(g);
      px.push_back(canvas.toPixelInt(w.x, w.y));
    }
    cv::Mat overlay = img.clone();
    cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{px}, cv::Scalar(120, 230, 120));
    cv::addWeighted(overlay, 0.5, img, 0.5, 0, img);
  }
  for (const auto& c : plan.cells) canvas.polyline(world(c), cv::Scalar(200, 160, 60), thin);
  for (const auto& r : plan.roadmap) canvas.polyline(world(r), cv::Scalar(220, 80, 200), thin);
  for (const auto& t : plan.tree) canvas.polyline(world(t), cv::Scalar(230, 170, 90), thin);
  if (plan.found && !plan.rawWaypoints.empty()) canvas.polyline(world(plan.rawWaypoints), cv::Scalar(90, 160, 250), 1);
  if (plan.found) canvas.polyline(world(plan.waypoints), cv::Scalar(30, 30, 230), 2);
  const Point s = cs.toWorld(q.start), g = cs.toWorld(q.goal);
  canvas.circle(s.x, s.y, 5, cv::Scalar(0, 170, 0));
  canvas.circle(g.x, g.y, 5, cv::Scalar(0, 0, 200));
  std::vector<std::pair<std::string, cv::Scalar>> legend{{"start", cv::Scalar(0, 170, 0)}, {"goal", cv::Scalar(0, 0, 200)}};
  if (plan.found) legend.push_back({"path", cv::Scalar(30, 30, 230)});
  if (!plan.roadmap.empty()) legend.push_back({"roadmap (GVD arcs)", cv::Scalar(220, 80, 200)});
  if (!plan.heat.empty()) legend.push_back({"potential (blue low, red high)", cv::Scalar(0, 160, 255)});
  if (!plan.tree.empty()) legend.push_back({"tree / roadmap edges", cv::Scalar(230, 170, 90)});
  if (plan.found && !plan.rawWaypoints.empty()) legend.push_back({"raw path", cv::Scalar(90, 160, 250)});
  if (!plan.cells.empty()) legend.push_back({"cells", cv::Scalar(200, 160, 60)});
  if (!plan.channel.empty()) legend.push_back({"channel", cv::Scalar(120, 230, 120)});
  canvas.legend(legend);
  canvas.save(png);
}

}  // namespace amr::planning
