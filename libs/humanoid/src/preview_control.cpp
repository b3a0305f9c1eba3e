// Preview control of the ZMP on the cart-table model: S. Kajita et al., "Biped walking pattern generation
// by using preview control of zero-moment point", ICRA 2003, eqs. (5)-(8), with the gains of Katayama et
// al.'s augmented system (state: tracking error and state increments), obtained from the discrete
// algebraic Riccati equation  P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA  iterated to convergence (Eigen).
//   x(k+1) = A x(k) + B u(k),  p(k) = C x(k),  x = (c, c', c''), u = c''',  C = (1, 0, -h/g).
#include <chrono>
#include <cmath>

#include <Eigen/Dense>

#include "amr/core/error.hpp"
#include "amr/humanoid/gait.hpp"

namespace amr::humanoid {

PreviewGains previewGains(double dt, double comHeight, double gravity, double qe, double r, double preview) {
  if (!(dt > 0)) throw BadInput("--dt must be > 0");
  if (!(comHeight > 0)) throw BadInput("--com-height must be > 0");
  if (!(qe > 0) || !(r > 0)) throw BadInput("--qe and --r must be > 0");
  if (!(preview >= dt)) throw BadInput("--preview (--horizon) must be at least --dt");
  Eigen::Matrix3d A;
  A << 1, dt, dt * dt / 2, 0, 1, dt, 0, 0, 1;
  const Eigen::Vector3d B(dt * dt * dt / 6, dt * dt / 2, dt);
  const Eigen::RowVector3d C(1, 0, -comHeight / gravity);
  // Augmented system on (e, dx): e(k+1) = e(k) + C A dx(k) + C B du(k) - dp_ref(k+1).
  Eigen::Matrix4d At = Eigen::Matrix4d::Zero();
  At(0, 0) = 1;
  At.block<1, 3>(0, 1) = C * A;
  At.block<3, 3>(1, 1) = A;
  Eigen::Vector4d Bt;
  Bt(0) = C * B;
  Bt.tail<3>() = B;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = qe;
  Eigen::Matrix4d P = Q;
  PreviewGains g;
  for (int it = 1; it <= 2000000; ++it) {
    const double s = r + Bt.dot(P * Bt);
    const Eigen::Vector4d PB = P * Bt;
    const Eigen::Matrix4d Pn = Q + At.transpose() * (P - PB * PB.transpose() / s) * At;
    const double change = (Pn - P).norm() / Pn.norm();
    P = Pn;
    g.riccatiIterations = it;
    if (change < 1e-15) break;
  }
  const double s = r + Bt.dot(P * Bt);
  const Eigen::RowVector4d K = (Bt.transpose() * P * At) / s;  // du = -K (e, dx)
  g.Gi = K(0);
  g.Gx = K.tail<3>().transpose();
  // Preview gains: Gd(j) = (R + B'PB)^-1 B' X(j), X(1) = P I, X(j+1) = Ac' X(j), Ac = A - B K.
  const Eigen::Matrix4d Ac = At - Bt * K;
  Eigen::Vector4d X = P * Eigen::Vector4d::UnitX();
  const int n = int(std::lround(preview / dt));
  for (int j = 1; j <= n; ++j) {
    g.Gd.push_back(Bt.dot(X) / s);
    X = Ac.transpose() * X;
  }
  return g;
}

GaitResult runPreviewControl(const FootstepPlan& plan, const GaitOptions& opt) {
  const GaitParams& gp = plan.params();
  const PreviewGains g = previewGains(opt.dt, gp.comHeight, gp.gravity, opt.qe, opt.r, opt.horizon);
  const double dt = opt.dt;
  Eigen::Matrix3d A;
  A << 1, dt, dt * dt / 2, 0, 1, dt, 0, 0, 1;
  const Eigen::Vector3d B(dt * dt * dt / 6, dt * dt / 2, dt);
  const Eigen::RowVector3d C(1, 0, -gp.comHeight / gp.gravity);
  const int N = int(std::floor(plan.duration() / dt + 1e-9)) + 1, NL = int(g.Gd.size());
  // The law is run in coordinates relative to the start (the truncated preview gains do not sum to
  // Gx(0), so absolute coordinates would start with a jerk proportional to the distance from the origin).
  const ZmpKey z0 = plan.zmpRef(0);
  const Eigen::Vector2d origin(z0.x, z0.y);
  std::vector<Eigen::Vector2d> ref(N + NL + 1);
  for (int k = 0; k < int(ref.size()); ++k) {
    const ZmpKey z = plan.zmpRef(k * dt);
    ref[k] = Eigen::Vector2d(z.x, z.y) - origin;
  }
  GaitResult res;
  res.startup = std::min(plan.placements()[0].tEnd, plan.placements()[1].tEnd);
  Eigen::Matrix<double, 3, 2> X = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::RowVector2d sumE = Eigen::RowVector2d::Zero();
  bool pushed = false;
  for (int k = 0; k < N; ++k) {
    const double t = k * dt;
    if (opt.push && !pushed && t >= opt.push->t - 1e-12) {
      X(1, 0) += opt.push->vx;
      X(1, 1) += opt.push->vy;
      pushed = true;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const Eigen::RowVector2d p = C * X;
    sumE += p - ref[k].transpose();
    Eigen::RowVector2d u = -g.Gi * sumE - g.Gx.transpose() * X;
    for (int j = 1; j <= NL; ++j) u += g.Gd[j - 1] * ref[k + j].transpose();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    GaitSample s;
    s.t = t;
    s.c = X.row(0).transpose() + origin;
    s.cd = X.row(1).transpose();
    s.cdd = X.row(2).transpose();
    s.z = p.transpose() + origin;
    s.zref = ref[k] + origin;
    s.solveMs = ms;
    annotate(plan, s);
    res.samples.push_back(s);
    if ((s.c - s.z).norm() > opt.divergence) {
      res.diverged = true;
      res.divergedAt = t;
      break;
    }
    X = A * X + B * u;
  }
  return res;
}

}  // namespace amr::humanoid
