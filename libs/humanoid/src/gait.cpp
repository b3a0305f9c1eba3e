// Common parts of the gait generators: dispatch, per-sample annotation and the run's metrics.
#include "amr/humanoid/gait.hpp"

#include <algorithm>
#include <cmath>

#include "amr/core/error.hpp"

namespace amr::humanoid {

GaitResult runGait(const FootstepPlan& plan, const GaitOptions& opt) {
  if (!(opt.dt > 0) || opt.dt > 0.1) throw BadInput("--dt must be in (0, 0.1] s");
  if (!(opt.horizon >= opt.dt)) throw BadInput("--horizon must be at least --dt");
  if (opt.tail != "anticipative" && opt.tail != "truncated")
    throw BadInput("--tail must be 'anticipative' or 'truncated'");
  if (opt.method == "preview") return runPreviewControl(plan, opt);
  if (opt.method == "ismpc") return runIsMpc(plan, opt);
  throw BadInput("--method must be 'preview' or 'ismpc' (got '" + opt.method + "')");
}

void annotate(const FootstepPlan& plan, GaitSample& s) {
  s.margin = plan.margin(s.t, s.z.x(), s.z.y());
  s.support = plan.support(s.t);
  s.left = plan.foot(Foot::Left, s.t);
  s.right = plan.foot(Foot::Right, s.t);
}

nlohmann::json gaitMetrics(const FootstepPlan& plan, const GaitResult& r) {
  double minMargin = 1e300, minMarginT = 0, e2 = 0, emax = 0, emaxAll = 0, xu = 0, cz = 0;
  size_t ne = 0;
  std::vector<double> ms;
  const double w = plan.params().omega();
  for (const auto& s : r.samples) {
    if (s.margin < minMargin) {
      minMargin = s.margin;
      minMarginT = s.t;
    }
    const double e = (s.z - s.zref).norm();
    emaxAll = std::max(emaxAll, e);
    if (s.t >= r.startup) {
      e2 += e * e;
      emax = std::max(emax, e);
      ++ne;
    }
    xu = std::max(xu, s.cd.norm() / w);
    cz = std::max(cz, (s.c - s.z).norm());
    ms.push_back(s.solveMs);
  }
  std::sort(ms.begin(), ms.end());
  double mean = 0;
  for (double v : ms) mean += v;
  mean /= std::max<size_t>(1, ms.size());
  const auto pct = [&](double q) { return ms.empty() ? 0.0 : ms[std::min(ms.size() - 1, size_t(q * ms.size()))]; };
  nlohmann::json m = {{"min_zmp_margin_m", minMargin},
                      {"min_zmp_margin_t", minMarginT},
                      {"zmp_tracking_rms_m", ne ? std::sqrt(e2 / ne) : 0.0},
                      {"zmp_tracking_max_m", emax},
                      {"zmp_tracking_max_all_m", emaxAll},
                      {"startup_s", r.startup},
                      {"max_com_xu_dist_m", xu},
                      {"max_com_zmp_dist_m", cz},
                      {"solve_ms_mean", mean},
                      {"solve_ms_p99", pct(0.99)},
                      {"solve_ms_max", ms.empty() ? 0.0 : ms.back()},
                      {"steps", plan.stepCount()},
                      {"duration_s", plan.duration()},
                      {"samples", r.samples.size()},
                      {"diverged", r.diverged},
                      {"infeasible_steps", r.infeasibleSteps},
                      {"qp_iterations_mean", r.meanQpIterations},
                      {"qp_active_mean", r.meanActive}};
  if (r.diverged) m["diverged_at_s"] = r.divergedAt;
  return m;
}

}  // namespace amr::humanoid
