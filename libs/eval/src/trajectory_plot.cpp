// Picture of a trajectory evaluation through the plotting layer (amr/core/plot.hpp): the paths over each other
// (left, one scale on both axes) and the ATE over time (right).
#include <cstdio>

#include "amr/core/plot.hpp"
#include "amr/eval/trajectory_metrics.hpp"

namespace amr::eval {

void plotTrajectories(const TrajectoryMetrics& m, const std::filesystem::path& png, const std::string& title) {
  Figure paths;
  paths.kind = Figure::Kind::Line;
  paths.title = "paths";
  paths.xlabel = "x (m)";
  paths.ylabel = "y (m)";
  paths.equalAspect = true;
  auto path = [](const std::vector<Pose2>& v, const std::string& label, const std::string& color, double width) {
    Figure::Series s;
    s.label = label;
    s.color = color;
    s.width = width;
    for (const auto& p : v) s.x.push_back(p.x), s.y.push_back(p.y);
    return s;
  };
  paths.series = {path(m.matchedTruth, "ground truth", "tab:green", 2.0),
                  path(m.alignedEstimate, "estimate (aligned)", "tab:red", 1.0)};
  Figure err;
  err.kind = Figure::Kind::Line;
  char buf[160];
  std::snprintf(buf, sizeof buf, "ATE over time (max %.3g m)", m.ateMax);
  err.title = buf;
  err.xlabel = "t (s)";
  err.ylabel = "position error (m)";
  Figure::Series e;
  e.color = "tab:blue";
  e.width = 1.0;
  const double t0 = m.t.empty() ? 0 : m.t.front();
  for (size_t i = 0; i < m.t.size(); ++i) e.x.push_back(m.t[i] - t0), e.y.push_back(m.ateErrors[i]);
  err.series = {e};
  Figure f;
  f.file = png.filename().string();
  std::snprintf(buf, sizeof buf, ": ATE rmse %.4g m, RPE %.4g m / %.4g deg, %zu poses", m.ateRmse, m.rpeTransRmse,
                m.rpeRotRmseDeg, m.matched);
  f.title = title + buf;
  f.panels = {paths, err};
  f.columns = 2;
  f.width = 13;
  f.height = 6;
  renderFigures({f}, png.parent_path().empty() ? std::filesystem::path(".") : png.parent_path());
}

}  // namespace amr::eval
