// Footstep planning along a path: body poses every step length along the arc, the heading following the
// chord over a look-ahead distance, the step shortened (bisection) until the turn per step is within the
// rotation limit, in-place turns where even a short step turns too much; feet at +-stepWidth/2 beside the
// body poses, alternating.
#include "amr/humanoid/footstep_planner.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "amr/core/error.hpp"

namespace amr::humanoid {

namespace {

struct Polyline {
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> s;  // cumulative arc length
  explicit Polyline(const std::vector<Eigen::Vector2d>& p) : pts(p) {
    s.push_back(0);
    for (size_t i = 1; i < pts.size(); ++i) s.push_back(s.back() + (pts[i] - pts[i - 1]).norm());
  }
  double length() const { return s.back(); }
  Eigen::Vector2d at(double q) const {
    q = std::clamp(q, 0.0, length());
    const size_t i = std::min<size_t>(std::upper_bound(s.begin(), s.end(), q) - s.begin(), pts.size() - 1);
    if (i == 0) return pts[0];
    const double seg = s[i] - s[i - 1];
    return seg > 0 ? Eigen::Vector2d(pts[i - 1] + (q - s[i - 1]) / seg * (pts[i] - pts[i - 1])) : pts[i];
  }
  // Direction of the chord of length `la` ending at min(q + la, L) (the path's heading looking ahead).
  double heading(double q, double la) const {
    const double b = std::min(q + la, length()), a = std::max(b - la, 0.0);
    const Eigen::Vector2d d = at(b) - at(a);
    return std::atan2(d.y(), d.x());
  }
};

}  // namespace

std::vector<Pose2> bodyPosesAlong(const std::vector<Eigen::Vector2d>& path, double startYaw, const double* goalYaw,
                                  const GaitParams& p) {
  if (!(p.stepLength > 0)) throw BadInput("--step-length must be > 0");
  if (!(p.maxRotation > 0)) throw BadInput("--max-rotation must be > 0");
  const Polyline pl(path);
  std::vector<Pose2> poses{{path[0].x(), path[0].y(), wrapAngle(startYaw)}};
  double s = 0, th = wrapAngle(startYaw);
  const double L = pl.length();
  auto turnToward = [&](double target) {
    const double e = wrapAngle(target - th);
    th = wrapAngle(th + std::clamp(e, -p.maxRotation, p.maxRotation));
  };
  for (int guard = 0; s < L - 1e-9 && guard < 1000000; ++guard) {
    double ds = std::min(p.stepLength, L - s);
    double h = pl.heading(s + ds, p.lookahead);
    while (std::abs(wrapAngle(h - th)) > p.maxRotation && ds > 1e-3) {
      ds *= 0.5;
      h = pl.heading(s + ds, p.lookahead);
    }
    if (std::abs(wrapAngle(h - th)) > p.maxRotation) {  // turn in place first
      turnToward(h);
      ds = 0;
    } else {
      s += ds;
      th = h;
    }
    const Eigen::Vector2d q = pl.at(s);
    poses.push_back({q.x(), q.y(), th});
  }
  if (goalYaw)
    while (std::abs(wrapAngle(*goalYaw - th)) > 1e-9) {
      turnToward(*goalYaw);
      poses.push_back({poses.back().x, poses.back().y, th});
    }
  return poses;
}

FootstepPlan planThroughPoses(const std::vector<Pose2>& poses, const GaitParams& p, const std::string& source) {
  const double hw = p.stepWidth / 2;
  const Pose2 left0 = poses[0].compose({0, hw, 0}), right0 = poses[0].compose({0, -hw, 0});
  // First swing foot: on the side of the first turn (left when walking straight).
  Foot swing = Foot::Left;
  for (const auto& q : poses) {
    const Pose2 d = poses[0].between(q);
    if (std::abs(d.yaw) > 1e-9 || std::abs(d.y) > 1e-9) {
      swing = (d.yaw < -1e-9 || (std::abs(d.yaw) <= 1e-9 && d.y < 0)) ? Foot::Right : Foot::Left;
      break;
    }
  }
  std::vector<Footstep> steps;
  double t = p.initTime + p.ssTime;
  auto place = [&](Foot f, const Pose2& body) {
    steps.push_back({f, body.compose({0, f == Foot::Left ? hw : -hw, 0}), t, 0});
    t += p.dsTime + p.ssTime;
  };
  for (size_t i = 1; i < poses.size(); ++i) {
    place(swing, poses[i]);
    swing = other(swing);
  }
  if (poses.size() > 1) place(swing, poses.back());
  return FootstepPlan(p, left0, right0, steps, source);
}

FootstepPlan planToGoal(const Pose2& start, const Pose2& goal, const GaitParams& p) {
  const Pose2 rel = start.between(goal);
  const Eigen::Vector2d p0(start.x, start.y), p1(goal.x, goal.y);
  const double D = (p1 - p0).norm();
  std::vector<Eigen::Vector2d> path{p0};
  if (D < 1e-9) {
    path.push_back(p0);
  } else if (std::abs(rel.y) < 1e-9 && rel.x > 0 && std::abs(rel.yaw) < 1e-9) {
    path.push_back(p1);
  } else {  // cubic Hermite curve with tangents of the length of the chord
    const Eigen::Vector2d m0 = D * Eigen::Vector2d(std::cos(start.yaw), std::sin(start.yaw));
    const Eigen::Vector2d m1 = D * Eigen::Vector2d(std::cos(goal.yaw), std::sin(goal.yaw));
    const int n = 400;
    for (int i = 1; i <= n; ++i) {
      const double u = double(i) / n, u2 = u * u, u3 = u2 * u;
      path.push_back((2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1);
    }
  }
  const double gy = goal.yaw;
  try {
    return planThroughPoses(bodyPosesAlong(path, start.yaw, &gy, p), p, "--goal");
  } catch (const BadInput&) {
    if (path.size() <= 2) throw;
    // The curve turns tighter than the feet allow (e.g. a goal beside the start): turn in place toward the
    // goal, walk straight, turn in place to the goal heading.
    return planThroughPoses(bodyPosesAlong({p0, p1}, start.yaw, &gy, p), p, "--goal");
  }
}

std::vector<Eigen::Vector2d> readPlanJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throwBadInput(file.string(), "cannot open the plan");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throwBadInput(file.string(), std::string("not JSON: ") + e.what());
  }
  if (j.contains("found") && j["found"].is_boolean() && !j["found"].get<bool>())
    throwBadInput(file.string(), "found: the plan has no path");
  if (!j.contains("waypoints") || !j["waypoints"].is_array()) throwBadInput(file.string(), "waypoints: missing");
  std::vector<Eigen::Vector2d> pts;
  for (const auto& w : j["waypoints"]) {
    if (!w.is_array() || w.size() < 2 || !w[0].is_number() || !w[1].is_number())
      throwBadInput(file.string(), "waypoints: each waypoint must be [x, y]");
    const Eigen::Vector2d q(w[0].get<double>(), w[1].get<double>());
    if (pts.empty() || (q - pts.back()).norm() > 1e-9) pts.push_back(q);
  }
  if (pts.size() < 2)
    throwBadInput(file.string(), "waypoints: a path needs at least two distinct points (got " +
                                     std::to_string(pts.size()) + ")");
  return pts;
}

FootstepPlan planAlongPath(const std::vector<Eigen::Vector2d>& path, const GaitParams& p, const std::string& source) {
  if (path.size() < 2) throwBadInput(source, "a path needs at least two distinct points");
  const Eigen::Vector2d d = path[1] - path[0];
  return planThroughPoses(bodyPosesAlong(path, std::atan2(d.y(), d.x()), nullptr, p), p, source);
}

FootstepPlan readFootstepsCsv(const std::filesystem::path& file, const GaitParams& p) {
  std::ifstream in(file);
  const std::string name = file.string();
  if (!in) throwBadInput(name, "cannot open the footstep file");
  std::string line;
  long lineNo = 0;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) {
      c.erase(0, c.find_first_not_of(" \t\r"));
      c.erase(c.find_last_not_of(" \t\r") + 1);
      cells.push_back(c);
    }
    return cells;
  };
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++lineNo;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    header = split(line);
  }
  int col[5];
  const char* names[5] = {"t_start", "foot", "x", "y", "yaw"};
  for (int k = 0; k < 5; ++k) {
    const auto it = std::find(header.begin(), header.end(), names[k]);
    if (it == header.end()) throwBadInput(name, 1, std::string("header lacks the column '") + names[k] + "'");
    col[k] = int(it - header.begin());
  }
  bool haveInit[2] = {false, false};
  Pose2 init[2];
  std::vector<Footstep> steps;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto c = split(line);
    if (c.size() < header.size()) throwBadInput(name, lineNo, "expected " + std::to_string(header.size()) + " fields");
    double v[5];
    for (int k : {0, 2, 3, 4}) {
      try {
        size_t used = 0;
        v[k] = std::stod(c[col[k]], &used);
        if (used != c[col[k]].size() || !std::isfinite(v[k])) throw 0;
      } catch (...) {
        throwBadInput(name, lineNo, std::string(names[k]) + ": '" + c[col[k]] + "' is not a number");
      }
    }
    std::string f = c[col[1]];
    std::transform(f.begin(), f.end(), f.begin(), ::tolower);
    Foot foot;
    if (f == "l" || f == "left") foot = Foot::Left;
    else if (f == "r" || f == "right") foot = Foot::Right;
    else throwBadInput(name, lineNo, "foot: '" + c[col[1]] + "' is not L or R");
    const Pose2 pose{v[2], v[3], v[4]};
    if (v[0] == 0 && steps.empty()) {
      if (haveInit[int(foot)]) throwBadInput(name, lineNo, "two initial stances (t_start 0) for one foot");
      haveInit[int(foot)] = true;
      init[int(foot)] = pose;
      continue;
    }
    if (!haveInit[0] || !haveInit[1])
      throwBadInput(name, lineNo, "the first rows must give both feet's initial stance (t_start 0)");
    steps.push_back({foot, pose, v[0], 0});
  }
  if (!haveInit[0] || !haveInit[1]) throwBadInput(name, "no initial stance (t_start 0) for both feet");
  return FootstepPlan(p, init[0], init[1], steps, name);
}

}  // namespace amr::humanoid
