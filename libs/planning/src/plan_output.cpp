// Plan outputs (run-log conventions: atomic files; see docs/planning.md).
#include "amr/planning/plan_output.hpp"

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
  // C-space obstacles (grown by the robot radius) tinted.
  if (cs.robotRadius > 0) {
    const double s = canvas.scale();
    for (int r = 0; r < cs.height; ++r)
      for (int c = 0; c < cs.width; ++c) {
        if (cs.freeMask[cs.idx(c, r)] || cs.map.isOccupied(c, r)) continue;
        const cv::Point2d a = canvas.toPixel(cs.toWorld({double(c), double(r)}).x, cs.toWorld({double(c), double(r)}).y);
        const cv::Rect box(int(std::floor(a.x)), int(std::floor(a.y - s)), std::max(1, int(std::ceil(s))),
                           std::max(1, int(std::ceil(s))));
        const cv::Rect clip = box & cv::Rect(0, 0, img.cols, img.rows);
        if (clip.area() > 0) img(clip) = img(clip) * 0.6 + cv::Scalar(120, 120, 200) * 0.4;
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
  if (!plan.tree.empty()) legend.push_back({"tree / roadmap edges", cv::Scalar(230, 170, 90)});
  if (plan.found && !plan.rawWaypoints.empty()) legend.push_back({"raw path", cv::Scalar(90, 160, 250)});
  if (!plan.cells.empty()) legend.push_back({"cells", cv::Scalar(200, 160, 60)});
  if (!plan.channel.empty()) legend.push_back({"channel", cv::Scalar(120, 230, 120)});
  canvas.legend(legend);
  canvas.save(png);
}

}  // namespace amr::planning
