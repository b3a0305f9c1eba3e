#pragma once
// CoM generation on the linear inverted pendulum (LIP) c'' = omega^2 (c - z), omega^2 = g / h:
// Kajita's preview control and IS-MPC, run over a footstep plan, with the run's metrics.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "amr/humanoid/footstep_plan.hpp"

namespace amr::humanoid {

/// Preview-control gains of the cart-table model (Kajita et al. 2003, Katayama's augmented system):
///   u(k) = -Gi sum_{i<=k} e(i) - Gx x(k) + sum_{j=1..N} Gd(j) p_ref(k+j),   x = (c, c', c''), u = c'''.
struct PreviewGains {
  double Gi = 0;
  Eigen::Vector3d Gx = Eigen::Vector3d::Zero();
  std::vector<double> Gd;  ///< Gd(1) = Gi
  int riccatiIterations = 0;
};
PreviewGains previewGains(double dt, double comHeight, double gravity, double qe, double r, double preview);

struct Push {
  double t = 0, vx = 0, vy = 0;  ///< CoM velocity added at time t
};

struct GaitOptions {
  std::string method = "preview";  ///< preview | ismpc
  double dt = 0.005;               ///< control sampling time (s)
  double horizon = 1.6;            ///< preview length / MPC horizon (s)
  double qe = 1, r = 1e-6;         ///< preview control weights
  double beta = 100;               ///< IS-MPC: weight of the ZMP's distance to the box centre (cost: zdot^2)
  double zmpMargin = 0.01;         ///< IS-MPC: the ZMP box is the sole shrunk by this on every side (m)
  bool stability = true;           ///< IS-MPC: the stability constraint (off: plain ZMP-velocity MPC)
  std::string tail = "anticipative";  ///< IS-MPC tail: anticipative (plan's ZMP beyond the horizon) | truncated
  std::optional<Push> push;
  double divergence = 1.0;  ///< stop when |c - z| exceeds this (m)
};

struct GaitSample {
  double t = 0;
  Eigen::Vector2d c, cd, cdd, z, zref;
  double margin = 0;
  Support support = Support::Double;
  FootState left, right;
  double solveMs = 0;
  bool qpFeasible = true;
};

struct GaitResult {
  std::vector<GaitSample> samples;
  bool diverged = false;
  double divergedAt = 0;
  int infeasibleSteps = 0;
  double meanQpIterations = 0, meanActive = 0;  ///< IS-MPC: per QP
  double startup = 0;  ///< end of the start-up phase (first lift-off), for the tracking figures
};

GaitResult runPreviewControl(const FootstepPlan& plan, const GaitOptions& opt);
GaitResult runIsMpc(const FootstepPlan& plan, const GaitOptions& opt);
/// Dispatches on opt.method; throws BadInput on an unknown method or bad sampling settings.
GaitResult runGait(const FootstepPlan& plan, const GaitOptions& opt);

/// min ZMP margin, ZMP tracking error rms/max (whole run and after start-up), boundedness max |c - x_u|,
/// solve time mean/p99/max, step count, duration.
nlohmann::json gaitMetrics(const FootstepPlan& plan, const GaitResult& r);

/// Fills margin, support and feet of a sample from the plan.
void annotate(const FootstepPlan& plan, GaitSample& s);

}  // namespace amr::humanoid
