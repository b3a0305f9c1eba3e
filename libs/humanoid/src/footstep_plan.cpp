// Footstep timeline, support polygon, ZMP reference and swing-foot trajectories.
// ZMP reference: at the stance sole's centre in single support, moving linearly between the sole centres
// in double support (Kajita et al., "Biped walking pattern generation by using preview control of
// zero-moment point", ICRA 2003, Fig. 5). Swing foot: quintic blend s = 10t^3 - 15t^4 + 6t^5 in the plane
// (zero velocity and acceleration at both ends) and height 64 h t^3 (1 - t)^3 (zero velocity at both ends).
#include "amr/humanoid/footstep_plan.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"

namespace amr::humanoid {

double GaitParams::omega() const { return std::sqrt(gravity / comHeight); }

std::array<Eigen::Vector2d, 4> soleCorners(const Pose2& pose, double length, double width) {
  std::array<Eigen::Vector2d, 4> c;
  const double hx = length / 2, hy = width / 2;
  const double lx[4] = {-hx, hx, hx, -hx}, ly[4] = {-hy, -hy, hy, hy};
  for (int i = 0; i < 4; ++i) pose.transformPoint(lx[i], ly[i], c[i].x(), c[i].y());
  return c;
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

double signedDistance(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  // Inside: the smallest distance to an edge line; outside: the distance to the nearest edge segment.
  bool inside = true;
  double dmin = 1e300;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    const double side = (e.x() * (q.y() - a.y()) - e.y() * (q.x() - a.x())) / len;  // > 0 left of the edge
    if (side < 0) inside = false;
    const double s = std::clamp((q - a).dot(e) / (len * len), 0.0, 1.0);
    dmin = std::min(dmin, (a + s * e - q).norm());
  }
  return inside ? dmin : -dmin;
}

namespace {

// Penetration depth of two convex quadrilaterals by the separating-axis test (<= 0: apart or touching).
double penetration(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  double depth = 1e300;
  for (const auto* poly : {&a, &b})
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % 4] - (*poly)[i];
      const Eigen::Vector2d u = Eigen::Vector2d(-e.y(), e.x()).normalized();
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (int k = 0; k < 4; ++k) {
        amin = std::min(amin, u.dot(a[k]));
        amax = std::max(amax, u.dot(a[k]));
        bmin = std::min(bmin, u.dot(b[k]));
        bmax = std::max(bmax, u.dot(b[k]));
      }
      depth = std::min(depth, std::min(amax, bmax) - std::max(amin, bmin));
    }
  return depth;
}

double lerpAngle(double a, double b, double s) { return wrapAngle(a + s * wrapAngle(b - a)); }

std::string num(double v) {
  std::ostringstream ss;
  ss.precision(3);
  ss << v;
  return ss.str();
}

}  // namespace

FootstepPlan::FootstepPlan(const GaitParams& p, const Pose2& left0, const Pose2& right0,
                           const std::vector<Footstep>& steps, const std::string& source)
    : p_(p), steps_(steps.size()) {
  if (!(p.comHeight > 0)) throw BadInput("--com-height must be > 0 (got " + num(p.comHeight) + ")");
  if (!(p.ssTime > 0) || !(p.dsTime > 0)) throw BadInput("--ss-time and --ds-time must be > 0");
  if (!(p.footLength > 0) || !(p.footWidth > 0)) throw BadInput("--foot-size must be > 0");
  if (!(p.initTime >= p.dsTime)) throw BadInput("--init-time must be >= --ds-time");
  if (!(p.endTime >= 0)) throw BadInput("--end-time must be >= 0");
  auto fail = [&](size_t i, const std::string& what) {
    throwBadInput(source, "step " + std::to_string(i + 1) + " (" + footName(steps[i].foot) + " at t=" +
                              num(steps[i].tStart) + " s): " + what);
  };
  Pose2 cur[2] = {left0, right0};
  size_t open[2];
  placements_.push_back({Foot::Left, left0, 0, 0});
  placements_.push_back({Foot::Right, right0, 0, 0});
  open[0] = 0;
  open[1] = 1;
  if (penetration(soleCorners(left0, p.footLength, p.footWidth), soleCorners(right0, p.footLength, p.footWidth)) >
      1e-9)
    throwBadInput(source, "the initial stance has overlapping feet");
  const Pose2 mid0{(left0.x + right0.x) / 2, (left0.y + right0.y) / 2, lerpAngle(right0.yaw, left0.yaw, 0.5)};
  if (steps.empty()) {
    duration_ = p.initTime;
    keys_ = {{0, mid0.x, mid0.y, mid0.yaw}, {duration_, mid0.x, mid0.y, mid0.yaw}};
    placements_[0].tEnd = placements_[1].tEnd = duration_;
    return;
  }
  double lastLanding = 0;
  for (size_t i = 0; i < steps.size(); ++i) {
    const Footstep& s = steps[i];
    if (i > 0 && s.foot == steps[i - 1].foot) fail(i, "the same foot steps twice in a row (feet must alternate)");
    const double lift = s.tStart - p.ssTime;
    const double earliest = i == 0 ? p.dsTime : lastLanding + p.dsTime;
    if (lift < earliest - 1e-9)
      fail(i, "lands too early: it needs " + num(p.ssTime) + " s of single support after " + num(p.dsTime) +
                  " s of double support (earliest touch-down t=" + num(earliest + p.ssTime) + " s)");
    const int sw = int(s.foot), st = 1 - sw;
    const Pose2& stance = cur[st];
    const Pose2 d = stance.between(s.pose);
    const double side = s.foot == Foot::Left ? 1.0 : -1.0;
    if (std::abs(d.x) > p.maxStepLength + 1e-9)
      fail(i, "step length " + num(std::abs(d.x)) + " m exceeds --max-step-length " + num(p.maxStepLength));
    if (side * d.y > p.maxStepWidth + 1e-9)
      fail(i, "step width " + num(side * d.y) + " m exceeds --max-step-width " + num(p.maxStepWidth));
    if (side * d.y <= 0) fail(i, "the foot crosses to the other side of the stance foot");
    if (std::abs(d.yaw) > p.maxRotation + 1e-9)
      fail(i, "rotation " + num(std::abs(d.yaw)) + " rad exceeds --max-rotation " + num(p.maxRotation));
    if (penetration(soleCorners(stance, p.footLength, p.footWidth),
                    soleCorners(s.pose, p.footLength, p.footWidth)) > 1e-9)
      fail(i, "the sole overlaps the stance foot");
    // ZMP: from the previous reference point to the stance sole during the double support before lift-off.
    if (i == 0) {
      keys_.push_back({0, mid0.x, mid0.y, mid0.yaw});
      keys_.push_back({lift - p.dsTime, mid0.x, mid0.y, mid0.yaw});
    } else {
      keys_.push_back({lastLanding, keys_.back().x, keys_.back().y, keys_.back().yaw});
    }
    keys_.push_back({lift, stance.x, stance.y, stance.yaw});
    keys_.push_back({s.tStart, stance.x, stance.y, stance.yaw});
    placements_[open[sw]].tEnd = lift;
    placements_.push_back({s.foot, s.pose, s.tStart, 0});
    open[sw] = placements_.size() - 1;
    cur[sw] = s.pose;
    lastLanding = s.tStart;
  }
  // Final double support: to the mid-point of the feet, then stand.
  const Pose2 midN{(cur[0].x + cur[1].x) / 2, (cur[0].y + cur[1].y) / 2, lerpAngle(cur[1].yaw, cur[0].yaw, 0.5)};
  keys_.push_back({lastLanding + p.dsTime, midN.x, midN.y, midN.yaw});
  duration_ = lastLanding + p.dsTime + p.endTime;
  keys_.push_back({duration_, midN.x, midN.y, midN.yaw});
  placements_[open[0]].tEnd = placements_[open[1]].tEnd = duration_;
}

ZmpKey FootstepPlan::zmpRef(double t) const {
  if (t <= keys_.front().t) return {t, keys_.front().x, keys_.front().y, keys_.front().yaw};
  if (t >= keys_.back().t) return {t, keys_.back().x, keys_.back().y, keys_.back().yaw};
  const auto it = std::upper_bound(keys_.begin(), keys_.end(), t, [](double v, const ZmpKey& k) { return v < k.t; });
  const ZmpKey& b = *it;
  const ZmpKey& a = *(it - 1);
  const double s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 1.0;
  return {t, a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), lerpAngle(a.yaw, b.yaw, s)};
}

Support FootstepPlan::support(double t) const {
  bool on[2] = {false, false};
  for (const auto& f : placements_)
    if (t >= f.tStart && t <= f.tEnd) on[int(f.foot)] = true;
  if (on[0] && on[1]) return Support::Double;
  return on[0] ? Support::Left : Support::Right;
}

FootState FootstepPlan::foot(Foot f, double t) const {
  const Footstep* prev = nullptr;
  for (const auto& s : placements_) {
    if (s.foot != f) continue;
    if (t >= s.tStart && t <= s.tEnd) return {s.pose.x, s.pose.y, 0, s.pose.yaw};
    if (s.tStart > t) {
      const double tau = (t - prev->tEnd) / (s.tStart - prev->tEnd);
      const double b = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
      const double z = 64 * p_.stepHeight * std::pow(tau * (1 - tau), 3);
      return {prev->pose.x + b * (s.pose.x - prev->pose.x), prev->pose.y + b * (s.pose.y - prev->pose.y), z,
              lerpAngle(prev->pose.yaw, s.pose.yaw, b)};
    }
    prev = &s;
  }
  return {prev->pose.x, prev->pose.y, 0, prev->pose.yaw};
}

std::vector<Eigen::Vector2d> FootstepPlan::supportPolygon(double t) const {
  std::vector<Eigen::Vector2d> pts;
  for (const auto& f : placements_)
    if (t >= f.tStart && t <= f.tEnd)
      for (const auto& c : soleCorners(f.pose, p_.footLength, p_.footWidth)) pts.push_back(c);
  return convexHull(pts);
}

double FootstepPlan::margin(double t, double x, double y) const {
  return signedDistance(supportPolygon(t), {x, y});
}

Pose2 FootstepPlan::body(double t) const {
  const FootState l = foot(Foot::Left, t), r = foot(Foot::Right, t);
  return {(l.x + r.x) / 2, (l.y + r.y) / 2, lerpAngle(r.yaw, l.yaw, 0.5)};
}

}  // namespace amr::humanoid
