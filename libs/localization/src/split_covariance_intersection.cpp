// Split covariance intersection in information form (see the header for the references).
#include "amr/localization/split_covariance_intersection.hpp"

#include <Eigen/LU>
#include <cmath>

namespace amr::localization {

namespace {
struct Terms {
  bool ok = false;
  Eigen::Matrix3d Y1, GBinv, Y;  // prior's information, G B_w^-1, fused information
  double det = 0;  // of Y
};
// The two informations for weight w: Y1 = (Pdep / w + Pind)^-1 and Y2 = G (Bdep / (1 - w) + Bind)^-1 G.
Terms terms(const Eigen::Matrix3d& Pind, const Eigen::Matrix3d& Pdep, const ScanInformation& s, double w) {
  Terms t;
  const Eigen::Matrix3d P1 = Pdep / w + Pind, B = s.Bdep / (1 - w) + s.Bind;
  const double d1 = P1.determinant(), d2 = B.determinant();
  if (!(d1 > 0) || !(d2 > 0)) return t;  // both are sums of PSD matrices: singular (or NaN) is the only failure
  t.Y1 = P1.inverse();
  t.GBinv = s.G * B.inverse();
  t.Y = t.Y1 + t.GBinv * s.G;
  t.Y = 0.5 * (t.Y + t.Y.transpose());
  t.det = t.Y.determinant();
  t.ok = std::isfinite(t.det) && t.det > 0;
  return t;
}
}  // namespace

SplitFusion splitCovarianceIntersection(const Eigen::Matrix3d& Pind, const Eigen::Matrix3d& Pdep,
                                        const Eigen::Vector3d& dPrior, const ScanInformation& scan) {
  SplitFusion f;
  // w maximises det of the fused information (golden section over (0, 1)).
  constexpr double kEps = 1e-6, kPhi = 0.6180339887498949;
  double lo = kEps, hi = 1 - kEps;
  double a = hi - kPhi * (hi - lo), b = lo + kPhi * (hi - lo);
  Terms ta = terms(Pind, Pdep, scan, a), tb = terms(Pind, Pdep, scan, b);
  for (int k = 0; k < 12 && ta.ok && tb.ok; ++k) {  // w to within 0.003 (det is flat at its maximum)
    if (ta.det > tb.det) {
      hi = b, b = a, tb = ta;
      a = hi - kPhi * (hi - lo), ta = terms(Pind, Pdep, scan, a);
    } else {
      lo = a, a = b, ta = tb;
      b = lo + kPhi * (hi - lo), tb = terms(Pind, Pdep, scan, b);
    }
  }
  const Terms t = terms(Pind, Pdep, scan, 0.5 * (lo + hi));
  if (!t.ok) return f;
  f.P = t.Y.inverse();
  f.P = 0.5 * (f.P + f.P.transpose());
  f.dx = f.P * (t.Y1 * dPrior + t.GBinv * scan.score);
  // The independent part of the fused error: P (Y1 Pind Y1 + G B^-1 Bind B^-1 G) P; the rest is correlated.
  const Eigen::Matrix3d Pi = f.P * (t.Y1 * Pind * t.Y1 + t.GBinv * scan.Bind * t.GBinv.transpose()) * f.P;
  f.Pdep = f.P - 0.5 * (Pi + Pi.transpose());
  f.ok = f.dx.allFinite() && f.P.allFinite() && f.Pdep.allFinite();
  return f;
}

}  // namespace amr::localization
