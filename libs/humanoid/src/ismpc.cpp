// Intrinsically stable MPC (IS-MPC): N. Scianca, D. De Simone, L. Lanari, G. Oriolo, "MPC for humanoid
// gait generation: stability and feasibility", IEEE T-RO 36(4), 2020. LIP with the ZMP z as a state and
// its velocity zdot as the input (piecewise constant over delta):
//   cost        sum_i zdot_i^2 + beta (z_{i+1} - m_{i+1})^2      (m: centre of the moving ZMP box)
//   ZMP         R(theta_i)' (z_i - m_i) within the sole shrunk by a margin, i = 1..C
//   stability   sum_{i<C} e^{-i w d} (1 - e^{-w d}) / w zdot_i = x_u - z - tail,   x_u = c + c'/w
//               tail = the same sum over i >= C of the plan's ZMP velocities (anticipative) or 0 (truncated)
// one QP per control step (GoldfarbIdnaniQp, the Hessian and the equalities factorised once; when the
// constraints conflict, the stability constraint becomes a stiff penalty), the first input applied with
// the exact LIP solution over delta.
#include <chrono>
#include <cmath>

#include <Eigen/Dense>

#include "amr/core/error.hpp"
#include "amr/humanoid/gait.hpp"
#include "amr/humanoid/qp_solver.hpp"

namespace amr::humanoid {

GaitResult runIsMpc(const FootstepPlan& plan, const GaitOptions& opt) {
  const GaitParams& gp = plan.params();
  const double d = opt.dt, w = gp.omega();
  const int C = int(std::lround(opt.horizon / d));
  if (C < 1) throw BadInput("--horizon must be at least --dt");
  if (!(opt.beta >= 0)) throw BadInput("--beta must be >= 0");
  const double hx = gp.footLength / 2 - opt.zmpMargin, hy = gp.footWidth / 2 - opt.zmpMargin;
  if (!(hx > 0 && hy > 0)) throw BadInput("--zmp-margin leaves no room in the sole");
  // z_i = z0 + d * sum_{j<i} zdot_j  (i = 1..C): z = z0 + P zdot.
  const Eigen::MatrixXd P = d * Eigen::MatrixXd::Ones(C, C).triangularView<Eigen::Lower>().toDenseMatrix();
  const Eigen::MatrixXd Hax = 2 * (Eigen::MatrixXd::Identity(C, C) + opt.beta * P.transpose() * P);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2 * C, 2 * C);
  H.topLeftCorner(C, C) = Hax;
  H.bottomRightCorner(C, C) = Hax;
  GoldfarbIdnaniQp qp(H);
  const double a1 = (1 - std::exp(-w * d)) / w;
  Eigen::RowVectorXd stab(C);
  for (int i = 0; i < C; ++i) stab(i) = std::exp(-i * w * d) * a1;

  const int N = int(std::floor(plan.duration() / d + 1e-9)) + 1;
  // The plan's ZMP reference on the sampling grid, long enough for the tail.
  int tailLen = 0;
  while (std::exp(-(C + tailLen) * w * d) > 1e-13 && tailLen < 100000) ++tailLen;
  std::vector<ZmpKey> ref(N + C + tailLen + 2);
  for (int k = 0; k < int(ref.size()); ++k) ref[k] = plan.zmpRef(k * d);

  GaitResult res;
  res.startup = std::min(plan.placements()[0].tEnd, plan.placements()[1].tEnd);
  Eigen::Vector2d c(ref[0].x, ref[0].y), cd = Eigen::Vector2d::Zero(), z = c;
  Eigen::MatrixXd Aeq(2, 2 * C), Ain(4 * C, 2 * C);
  Eigen::VectorXd beq(2), bin(4 * C), g(2 * C);
  const Eigen::MatrixXd noRows(0, 2 * C);
  const Eigen::VectorXd noRhs(0);
  Aeq.setZero();
  Ain.setZero();  // only the lower-triangular blocks are rewritten each step
  Aeq.block(0, 0, 1, C) = stab;
  Aeq.block(1, C, 1, C) = stab;
  qp.setEqualities(Aeq);
  // Fallback when ZMP and stability constraints conflict (e.g. after a strong push): the stability
  // constraint as a stiff penalty rho |Aeq u - beq|^2, the ZMP constraints kept.
  const double rho = 1e6;
  const GoldfarbIdnaniQp soft(H + 2 * rho * Aeq.transpose() * Aeq);
  bool pushed = false;
  double iterSum = 0, activeSum = 0;
  for (int k = 0; k < N; ++k) {
    const double t = k * d;
    if (opt.push && !pushed && t >= opt.push->t - 1e-12) {
      cd += Eigen::Vector2d(opt.push->vx, opt.push->vy);
      pushed = true;
    }
    const auto t0 = std::chrono::steady_clock::now();
    Eigen::VectorXd mx(C), my(C);
    for (int i = 0; i < C; ++i) {
      mx(i) = ref[k + i + 1].x;
      my(i) = ref[k + i + 1].y;
    }
    g.head(C) = 2 * opt.beta * P.transpose() * (Eigen::VectorXd::Constant(C, z.x()) - mx);
    g.tail(C) = 2 * opt.beta * P.transpose() * (Eigen::VectorXd::Constant(C, z.y()) - my);
    // Rows 4i..4i+3: s a'(z_i - m_i) <= half for the box axes a = (cos, sin), (-sin, cos); z_i = z0 + P_i u.
    Eigen::Matrix<double, Eigen::Dynamic, 2> coef(4 * C, 2);
    for (int i = 0; i < C; ++i) {
      const ZmpKey& m = ref[k + i + 1];
      const double co = std::cos(m.yaw), si = std::sin(m.yaw);
      const double ax[2] = {co, -si}, ay[2] = {si, co}, half[2] = {hx, hy};
      for (int a = 0; a < 2; ++a)
        for (int sgn = 0; sgn < 2; ++sgn) {
          const double s = sgn == 0 ? 1.0 : -1.0;
          const int row = 4 * i + 2 * a + sgn;
          coef(row, 0) = s * ax[a] * d;
          coef(row, 1) = s * ay[a] * d;
          bin(row) = half[a] - s * (ax[a] * (z.x() - m.x) + ay[a] * (z.y() - m.y));
        }
    }
    for (int j = 0; j < C; ++j) {  // column j: samples i >= j (column-major, contiguous)
      Ain.col(j).segment(4 * j, 4 * (C - j)) = coef.col(0).segment(4 * j, 4 * (C - j));
      Ain.col(C + j).segment(4 * j, 4 * (C - j)) = coef.col(1).segment(4 * j, 4 * (C - j));
    }
    double tail[2] = {0, 0};
    if (opt.tail == "anticipative")
      for (int i = C; i < C + tailLen; ++i) {
        const double wi = std::exp(-i * w * d) * a1 / d;
        tail[0] += wi * (ref[k + i + 1].x - ref[k + i].x);
        tail[1] += wi * (ref[k + i + 1].y - ref[k + i].y);
      }
    const Eigen::Vector2d xu = c + cd / w;
    beq << xu.x() - z.x() - tail[0], xu.y() - z.y() - tail[1];
    QpResult sol = opt.stability ? qp.solve(g, beq, Ain, bin) : qp.solve(g, noRows, noRhs, Ain, bin);
    bool feasible = sol.feasible;
    if (!feasible) {
      ++res.infeasibleSteps;
      sol = soft.solve(g - 2 * rho * Aeq.transpose() * beq, noRows, noRhs, Ain, bin);
    }
    iterSum += sol.iterations;
    activeSum += sol.active.size();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!sol.feasible) throw std::runtime_error("IS-MPC: the QP failed at t=" + std::to_string(t));
    GaitSample s;
    s.t = t;
    s.c = c;
    s.cd = cd;
    s.cdd = w * w * (c - z);
    s.z = z;
    s.zref = {ref[k].x, ref[k].y};
    s.solveMs = ms;
    s.qpFeasible = feasible;
    annotate(plan, s);
    res.samples.push_back(s);
    if ((c - z).norm() > opt.divergence) {
      res.diverged = true;
      res.divergedAt = t;
      break;
    }
    // Exact LIP solution over delta with a constant ZMP velocity.
    const Eigen::Vector2d u(sol.x(0), sol.x(C));
    const Eigen::Vector2d e0 = c - z, ed0 = cd - u;
    const double ch = std::cosh(w * d), sh = std::sinh(w * d);
    const Eigen::Vector2d e1 = e0 * ch + ed0 * sh / w, ed1 = e0 * w * sh + ed0 * ch;
    z += u * d;
    c = z + e1;
    cd = u + ed1;
  }
  res.meanQpIterations = iterSum / std::max(1, N);
  res.meanActive = activeSum / std::max(1, N);
  return res;
}

}  // namespace amr::humanoid
