// amr-gait outputs (run-log format, atomic files).
#include "amr/humanoid/gait_output.hpp"

#include <algorithm>
#include <cmath>

#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/plot.hpp"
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
  // Through the plotting layer (matplotlib): x(t) above y(t), each with the ZMP reference, the ZMP and the CoM.
  Figure f;
  f.file = png.filename().string();
  f.title = "CoM and ZMP over time";
  f.columns = 1;
  f.width = 12;
  f.height = 7;
  for (int axis = 0; axis < 2; ++axis) {
    Figure p;
    p.kind = Figure::Kind::Line;
    p.ylabel = axis == 0 ? "x (m)" : "y (m)";
    if (axis == 1) p.xlabel = "t (s)";
    const struct {
      const char* label;
      const char* color;
      const char* style;
      double width;
    } kinds[3] = {{"ZMP reference", "tab:gray", "--", 1.0}, {"ZMP", "tab:green", "-", 1.0}, {"CoM", "black", "-", 2.0}};
    for (int k = 0; k < 3; ++k) {
      Figure::Series s;
      s.label = kinds[k].label;
      s.color = kinds[k].color;
      s.style = kinds[k].style;
      s.width = kinds[k].width;
      for (const auto& x : r.samples) {
        s.x.push_back(x.t);
        s.y.push_back(k == 0 ? x.zref(axis) : k == 1 ? x.z(axis) : x.c(axis));
      }
      p.series.push_back(std::move(s));
    }
    f.panels.push_back(std::move(p));
  }
  renderFigures({f}, png.parent_path().empty() ? std::filesystem::path(".") : png.parent_path());
}

}  // namespace amr::humanoid
