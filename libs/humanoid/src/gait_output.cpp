// amr-gait outputs (run-log format, atomic files).
#include "amr/humanoid/gait_output.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/tum.hpp"
#include "amr/io/rawlog_writer.hpp"
#include "amr/maps/map_canvas.hpp"

namespace amr::humanoid {

void writeStepsCsv(const FootstepPlan& plan, const GaitResult& r, const std::filesystem::path& file) {
  CsvWriter w(file, {"t",       "com_x",     "com_y",     "com_z",     "com_vx",    "com_vy",     "com_ax",
                     "com_ay",  "zmp_x",     "zmp_y",     "zmp_ref_x", "zmp_ref_y", "zmp_margin", "support",
                     "xu_x",    "xu_y",      "lfoot_x",   "lfoot_y",   "lfoot_z",   "lfoot_yaw",  "rfoot_x",
                     "rfoot_y", "rfoot_z",   "rfoot_yaw", "qp_feasible", "solve_ms", "step_ms"});
  const double w0 = plan.params().omega(), h = plan.params().comHeight;
  for (const auto& s : r.samples)
    w.row({s.t,        s.c.x(),        s.c.y(),        h,           s.cd.x(),      s.cd.y(),        s.cdd.x(),
           s.cdd.y(),  s.z.x(),        s.z.y(),        s.zref.x(),  s.zref.y(),    s.margin,        double(s.support),
           s.c.x() + s.cd.x() / w0,    s.c.y() + s.cd.y() / w0,     s.left.x,      s.left.y,        s.left.z,
           s.left.yaw, s.right.x,      s.right.y,      s.right.z,   s.right.yaw,   double(s.qpFeasible),
           s.solveMs,  s.solveMs});
  w.commit();
}

void writeFootstepsCsv(const FootstepPlan& plan, const std::filesystem::path& file) {
  CsvWriter w(file, {"t_start", "t_end", "foot", "x", "y", "yaw", "length", "width"});
  const auto& p = plan.params();
  for (const auto& f : plan.placements())
    w.rowText({formatNumber(f.tStart), formatNumber(f.tEnd), footName(f.foot), formatNumber(f.pose.x),
               formatNumber(f.pose.y), formatNumber(f.pose.yaw), formatNumber(p.footLength), formatNumber(p.footWidth)});
  w.commit();
}

namespace {
Pose2 comPose(const FootstepPlan& plan, const GaitSample& s) { return {s.c.x(), s.c.y(), plan.body(s.t).yaw}; }
}  // namespace

void writeComTum(const FootstepPlan& plan, const GaitResult& r, const std::filesystem::path& file) {
  // writeTum holds planar poses (z = 0); the CoM height is constant (run.json config com_height).
  std::vector<StampedPose2> poses;
  for (const auto& s : r.samples) poses.push_back({s.t, comPose(plan, s)});
  writeTum(file, poses);
}

void writeComRawlog(const FootstepPlan& plan, const GaitResult& r, const std::filesystem::path& file, int every) {
  io::RawlogWriter w(file, io::RawlogFormat::SensoryFrames);
  Pose2 prev = r.samples.empty() ? Pose2{} : comPose(plan, r.samples[0]);
  for (size_t i = 0; i < r.samples.size(); i += std::max(1, every)) {
    const Pose2 cur = comPose(plan, r.samples[i]);
    io::RawlogStep step;
    step.t = r.samples[i].t;
    step.odometry = io::OdometryIncrement{prev.between(cur), Eigen::Matrix3d::Identity() * 1e-8};
    w.write(step);
    prev = cur;
  }
  w.commit();
}

void drawTopView(const FootstepPlan& plan, const GaitResult& r, const maps::OccupancyGrid* map,
                 const std::filesystem::path& png) {
  maps::OccupancyGrid blank;
  if (!map) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& f : plan.placements())
      for (const auto& c : soleCorners(f.pose, plan.params().footLength, plan.params().footWidth)) {
        x0 = std::min(x0, c.x());
        y0 = std::min(y0, c.y());
        x1 = std::max(x1, c.x());
        y1 = std::max(y1, c.y());
      }
    for (const auto& s : r.samples) {
      x0 = std::min(x0, s.c.x());
      y0 = std::min(y0, s.c.y());
      x1 = std::max(x1, s.c.x());
      y1 = std::max(y1, s.c.y());
    }
    const double res = 0.005, pad = 0.3, legend = std::max(0.6, 0.25 * (x1 - x0));  // room for the legend on top
    blank = maps::OccupancyGrid(int(std::ceil((x1 - x0 + 2 * pad) / res)),
                                int(std::ceil((y1 - y0 + 2 * pad + legend) / res)), res, Pose2{x0 - pad, y0 - pad, 0}, 0);
    map = &blank;
  }
  maps::MapCanvas canvas(*map);
  const cv::Scalar left(200, 120, 0), right(0, 0, 200), zmp(0, 150, 0), zref(150, 150, 150), com(0, 0, 0);
  for (const auto& f : plan.placements()) {
    const auto c = soleCorners(f.pose, plan.params().footLength, plan.params().footWidth);
    std::vector<cv::Point2d> poly;
    for (int i = 0; i <= 4; ++i) poly.push_back({c[i % 4].x(), c[i % 4].y()});
    canvas.polyline(poly, f.foot == Foot::Left ? left : right, 1);
  }
  std::vector<cv::Point2d> zr, zp, cm;
  for (const auto& s : r.samples) {
    zr.push_back({s.zref.x(), s.zref.y()});
    zp.push_back({s.z.x(), s.z.y()});
    cm.push_back({s.c.x(), s.c.y()});
  }
  canvas.polyline(zr, zref, 1);
  canvas.polyline(zp, zmp, 1);
  canvas.polyline(cm, com, 2);
  canvas.legend({{"left sole", left}, {"right sole", right}, {"ZMP reference", zref}, {"ZMP", zmp}, {"CoM", com}});
  canvas.save(png);
}

void writeJointsCsv(const BipedModel& model, const IkResult& ik, const std::filesystem::path& file) {
  std::vector<std::string> cols{"t", "base_x", "base_y", "base_z", "base_yaw"};
  for (const auto& n : model.jointNames()) cols.push_back(n);
  CsvWriter w(file, cols);
  for (const auto& s : ik.samples) {
    std::vector<double> row{s.t, s.base.x(), s.base.y(), s.base.z(), s.baseYaw};
    for (int j = 0; j < s.q.size(); ++j) row.push_back(s.q(j));
    w.row(row);
  }
  w.commit();
}

void drawTimePlot(const GaitResult& r, const std::filesystem::path& png) {
  const int W = 1200, Hp = 320, pad = 60;
  cv::Mat img(2 * Hp + 40, W, CV_8UC3, cv::Scalar(255, 255, 255));
  if (r.samples.empty()) {
    AtomicPath out(png);
    cv::imwrite(out.temp().string(), img);
    out.commit();
    return;
  }
  const double t0 = r.samples.front().t, t1 = std::max(r.samples.back().t, t0 + 1e-6);
  const cv::Scalar com(0, 0, 0), zmp(0, 150, 0), zref(160, 160, 160);
  for (int axis = 0; axis < 2; ++axis) {
    double lo = 1e300, hi = -1e300;
    for (const auto& s : r.samples)
      for (double v : {s.c(axis), s.z(axis), s.zref(axis)}) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    if (hi - lo < 1e-6) hi = lo + 1e-6;
    const double m = 0.05 * (hi - lo);
    lo -= m;
    hi += m;
    const int top = axis * (Hp + 20) + 20;
    auto px = [&](double t, double v) {
      return cv::Point(int(pad + (t - t0) / (t1 - t0) * (W - 2 * pad)), int(top + Hp - 30 - (v - lo) / (hi - lo) * (Hp - 50)));
    };
    cv::rectangle(img, px(t0, lo), px(t1, hi), cv::Scalar(0, 0, 0), 1);
    for (int k = 0; k <= 4; ++k) {
      const double v = lo + k * (hi - lo) / 4;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.2f", v);
      cv::putText(img, buf, px(t0, v) + cv::Point(-55, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
    }
    for (int k = 0; k <= 10; ++k) {
      const double t = t0 + k * (t1 - t0) / 10;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.1f", t);
      cv::putText(img, buf, px(t, lo) + cv::Point(-10, 15), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
    }
    const std::pair<const char*, cv::Scalar> series[3] = {{"ZMP ref", zref}, {"ZMP", zmp}, {"CoM", com}};
    for (int k = 0; k < 3; ++k) {
      std::vector<cv::Point> pts;
      for (const auto& s : r.samples) pts.push_back(px(s.t, k == 0 ? s.zref(axis) : k == 1 ? s.z(axis) : s.c(axis)));
      cv::polylines(img, pts, false, series[k].second, k == 2 ? 2 : 1, cv::LINE_AA);
      cv::putText(img, series[k].first, cv::Point(W - pad - 240 + 80 * k, top + 14), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                  series[k].second, 1, cv::LINE_AA);
    }
    cv::putText(img, axis == 0 ? "x (m)" : "y (m)", cv::Point(pad + 5, top + 14), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(img, "t (s)", cv::Point(W / 2, 2 * Hp + 35), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  AtomicPath out(png);
  cv::imwrite(out.temp().string(), img);
  out.commit();
}

}  // namespace amr::humanoid
