// IS-MPC solve time per control step (QP build + Goldfarb-Idnani solve) at 100 Hz with a 1.6 s horizon
// (160 ZMP-velocity inputs per axis, 640 ZMP rows, 2 stability rows) over a 20-step walk; the preview
// controller's step for comparison. Prints mean / p99 / max per run and the best of `runs` (default 5).
// Usage: bench_humanoid_ismpc [runs] [horizon_s] [ismpc|preview|both]   (one method for callgrind counts)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "amr/humanoid/footstep_planner.hpp"
#include "amr/humanoid/gait.hpp"

using namespace amr::humanoid;

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 5;
  const double horizon = argc > 2 ? std::atof(argv[2]) : 1.6;
  GaitParams p;
  p.comHeight = 0.78;
  const FootstepPlan plan = planToGoal({0, 0, 0}, {3.8, 0, 0}, p);
  std::printf("20-step walk, %zu steps, %.1f s; IS-MPC dt 0.01 s, horizon %.2f s\n", plan.stepCount(),
              plan.duration(), horizon);
  std::printf("%-8s %-4s %10s %10s %10s %8s\n", "method", "run", "mean_ms", "p99_ms", "max_ms", "samples");
  const std::string only = argc > 3 ? argv[3] : "both";
  for (const char* method : {"ismpc", "preview"}) {
    if (only != "both" && only != method) continue;
    double best[3] = {1e300, 1e300, 1e300};
    for (int r = 0; r < runs; ++r) {
      GaitOptions o;
      o.method = method;
      o.dt = std::string(method) == "ismpc" ? 0.01 : 0.005;
      o.horizon = horizon;
      const GaitResult res = runGait(plan, o);
      const auto m = gaitMetrics(plan, res);
      const double v[3] = {m["solve_ms_mean"], m["solve_ms_p99"], m["solve_ms_max"]};
      std::printf("%-8s %-4d %10.4f %10.4f %10.4f %8zu\n", method, r, v[0], v[1], v[2], res.samples.size());
      for (int k = 0; k < 3; ++k) best[k] = std::min(best[k], v[k]);
    }
    std::printf("%-8s best %10.4f %10.4f %10.4f\n", method, best[0], best[1], best[2]);
  }
  return 0;
}
