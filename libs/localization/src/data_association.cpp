// Data association for range-bearing observations, for any state size.
//  - Individual compatibility: D^2_jl = nu^T S^-1 nu <= chi2_2(p), S = H P H^T + R
//    (Probabilistic Robotics, Table 7.3, lines 15-18: maximum likelihood correspondence). H is sparse
//    (robot columns + the landmark's two), so S and the cross terms H_a P H_b^T come from P's blocks.
//  - Nearest neighbour: the closest individually compatible pairs, each landmark used once.
//  - JCBB: J. Neira, J. D. Tardos, "Data association in stochastic mapping using the joint compatibility
//    test", IEEE Trans. Robotics and Automation 17(6), 2001: depth-first search over hypotheses, a pairing
//    is added only if the joint NIS of all pairings stays within chi2_{2k}(p); branches that cannot beat
//    the best number of pairings are pruned. The joint NIS grows incrementally: with L the Cholesky factor
//    of the joint S of the k pairings and y = L^-1 nu, adding pairing n (cross terms C = H_{1..k} P H_n^T)
//    costs one forward substitution, b = L^-1 C, L_nn = chol(S_n - b^T b), y_n = L_nn^-1 (nu_n - b^T y),
//    NIS' = NIS + |y_n|^2 (O(k^2) per node instead of O(k^3)).
//  - New landmark (SLAM): an unassociated observation whose smallest D^2 exceeds chi2_2(p_new) (or that has
//    no candidate) starts a landmark; between the gate and that bound it is left out (ambiguous).
#include "amr/localization/data_association.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <numeric>

#include "amr/core/consistency.hpp"
#include "amr/core/error.hpp"

namespace amr::localization {

Association parseAssociation(const std::string& name) {
  if (name == "known") return Association::Known;
  if (name == "nn") return Association::NearestNeighbour;
  if (name == "jcbb") return Association::Jcbb;
  throw BadInput("association: '" + name + "' is not one of known, nn, jcbb");
}

const char* associationName(Association a) {
  return a == Association::Known ? "known" : a == Association::NearestNeighbour ? "nn" : "jcbb";
}

Eigen::Matrix2d AssociationCovariance::cross(const Pairing& a, const Pairing& b) const {
  if (P3) return a.Hr * (*P3) * b.Hr.transpose();
  const int rd = robotDim;
  const Eigen::MatrixXd& M = *P;
  Eigen::Matrix2d out = a.Hr.leftCols(rd) * M.topLeftCorner(rd, rd) * b.Hr.leftCols(rd).transpose();
  if (b.landmarkCol >= 0) out.noalias() += a.Hr.leftCols(rd) * M.block(0, b.landmarkCol, rd, 2) * b.Hl.transpose();
  if (a.landmarkCol >= 0) {
    out.noalias() += a.Hl * M.block(a.landmarkCol, 0, 2, rd) * b.Hr.leftCols(rd).transpose();
    if (b.landmarkCol >= 0)
      out.noalias() += a.Hl * M.block<2, 2>(a.landmarkCol, b.landmarkCol) * b.Hl.transpose();
  }
  if (a.extraCol >= 0) {  // the extra state's terms: a.He P_e. H_b^T and H_a P_.e b.He^T
    const int e = a.extraCol;
    Eigen::RowVector2d row = M.block(e, 0, 1, rd) * b.Hr.leftCols(rd).transpose();
    if (b.landmarkCol >= 0) row.noalias() += M.block<1, 2>(e, b.landmarkCol) * b.Hl.transpose();
    if (b.extraCol >= 0) row += M(e, b.extraCol) * b.He.transpose();
    out.noalias() += a.He * row;
  }
  if (b.extraCol >= 0) {
    const int e = b.extraCol;
    Eigen::Vector2d col = a.Hr.leftCols(rd) * M.block(0, e, rd, 1);
    if (a.landmarkCol >= 0) col.noalias() += a.Hl * M.block<2, 1>(a.landmarkCol, e);
    out.noalias() += col * b.He.transpose();
  }
  return out;
}

DataAssociator::DataAssociator(AssociationOptions opt) : opt_(opt) {
  const size_t maxDof = 2 * std::max<size_t>(opt_.jcbbMaxObs, 1) + 2;
  gates_.assign(maxDof + 1, 0.0);
  for (size_t d = 1; d <= maxDof; ++d) gates_[d] = chi2Quantile(opt_.gateProb, double(d));
  newGate_ = chi2Quantile(opt_.newLandmarkProb, 2);
}

double DataAssociator::gate(int dof) const {
  if (dof <= 0) return 0;
  if (size_t(dof) < gates_.size()) return gates_[size_t(dof)];
  return chi2Quantile(opt_.gateProb, dof);
}

void DataAssociator::fillDistance(Pairing& p, const AssociationCovariance& c) {
  const Eigen::Matrix2d S = c.innovationCov(p);
  p.d2 = p.nu.dot(S.ldlt().solve(p.nu));
  if (!std::isfinite(p.d2)) p.d2 = std::numeric_limits<double>::infinity();
}

void DataAssociator::markNew(const std::vector<std::vector<Pairing>>& cand, AssociationResult& r) const {
  if (!opt_.newLandmarks) return;
  for (size_t j = 0; j < cand.size(); ++j) {
    if (r.assoc[j] != kUnassociated) continue;
    double best = std::numeric_limits<double>::infinity();
    for (const Pairing& p : cand[j]) best = std::min(best, p.d2);
    if (best > newGate_) r.assoc[j] = kNewLandmark;
  }
}

AssociationResult DataAssociator::nearestNeighbour(const std::vector<std::vector<Pairing>>& cand,
                                                   const AssociationCovariance&) const {
  const double g = gate(2);
  struct Pair {
    double d;
    int j, l;
  };
  std::vector<Pair> pairs;
  int maxL = -1;
  for (size_t j = 0; j < cand.size(); ++j)
    for (const Pairing& p : cand[j])
      if (p.d2 <= g) {
        pairs.push_back({p.d2, int(j), p.landmark});
        maxL = std::max(maxL, p.landmark);
      }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  AssociationResult r;
  r.assoc.assign(cand.size(), kUnassociated);
  std::vector<char> used(size_t(maxL + 1), 0);
  for (const Pair& q : pairs)
    if (r.assoc[size_t(q.j)] < 0 && !used[size_t(q.l)]) {
      r.assoc[size_t(q.j)] = q.l;
      used[size_t(q.l)] = 1;
      r.jointNis += q.d;
      r.dof += 2;
    }
  markNew(cand, r);
  return r;
}

double DataAssociator::jointNis(const std::vector<const Pairing*>& pairs, const AssociationCovariance& c) const {
  const int k = int(pairs.size());
  if (k == 0) return 0;
  Eigen::MatrixXd S(2 * k, 2 * k);
  Eigen::VectorXd nu(2 * k);
  for (int a = 0; a < k; ++a) {
    nu.segment<2>(2 * a) = pairs[size_t(a)]->nu;
    for (int b = 0; b <= a; ++b) {
      const Eigen::Matrix2d C = c.cross(*pairs[size_t(a)], *pairs[size_t(b)]);
      S.block<2, 2>(2 * a, 2 * b) = C;
      S.block<2, 2>(2 * b, 2 * a) = C.transpose();
    }
    S.block<2, 2>(2 * a, 2 * a) += c.R;
  }
  return nu.dot(S.ldlt().solve(nu));
}

namespace {
// Depth-first JCBB with the joint NIS grown level by level (Cholesky rows appended, popped on backtrack).
struct JcbbSearch {
  const DataAssociator& da;
  const AssociationCovariance& cov;
  const std::vector<size_t>& order;                     // observations searched
  const std::vector<std::vector<const Pairing*>>& cand;  // individually compatible pairings, per level
  size_t maxNodes;
  std::vector<const Pairing*> chosen;  // pairings of the current hypothesis (k of them)
  Eigen::MatrixXd L;                   // 2k x 2k lower Cholesky factor of their joint S
  Eigen::VectorXd y;                   // L^-1 nu
  std::vector<int> current, best;
  int bestPairs = -1;
  double bestNis = std::numeric_limits<double>::infinity();
  std::vector<char> used;
  size_t nodes = 0;
  bool limitHit = false;

  // NIS after appending pairing q at level k (rows 2k, 2k+1 of L and y written); +inf if S is not PD.
  double extend(const Pairing& q, int k, double nis) {
    const int n = 2 * k;
    Eigen::Matrix<double, Eigen::Dynamic, 2> C(n, 2);
    for (int a = 0; a < k; ++a) C.middleRows<2>(2 * a) = cov.cross(*chosen[size_t(a)], q);
    Eigen::Matrix2d D = cov.innovationCov(q);
    Eigen::Vector2d r = q.nu;
    if (n > 0) {
      const Eigen::Matrix<double, Eigen::Dynamic, 2> b =
          L.topLeftCorner(n, n).triangularView<Eigen::Lower>().solve(C);
      D.noalias() -= b.transpose() * b;
      r.noalias() -= b.transpose() * y.head(n);
      L.block(n, 0, 2, n) = b.transpose();
    }
    Eigen::LLT<Eigen::Matrix2d> llt(D);
    if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    const Eigen::Matrix2d Lnn = llt.matrixL();
    L.block<2, 2>(n, n) = Lnn;
    const Eigen::Vector2d yn = Lnn.triangularView<Eigen::Lower>().solve(r);
    y.segment<2>(n) = yn;
    return nis + yn.squaredNorm();
  }

  void run(size_t depth, int pairs, double nis) {
    if (++nodes > maxNodes) {  // hard cap on the search
      limitHit = true;
      return;
    }
    if (depth == order.size()) {
      if (pairs > bestPairs || (pairs == bestPairs && nis < bestNis)) {
        bestPairs = pairs;
        bestNis = nis;
        best = current;
      }
      return;
    }
    const size_t j = order[depth];
    for (const Pairing* q : cand[depth]) {
      const size_t l = size_t(q->landmark);
      if (used[l]) continue;
      const double nisNew = extend(*q, pairs, nis);
      if (nisNew <= da.gate(2 * (pairs + 1))) {
        current[j] = q->landmark;
        used[l] = 1;
        chosen.push_back(q);
        run(depth + 1, pairs + 1, nisNew);
        chosen.pop_back();
        used[l] = 0;
        current[j] = kUnassociated;
      }
    }
    // Null hypothesis for j, only if it can still beat the best.
    if (pairs + int(order.size() - depth - 1) >= bestPairs) run(depth + 1, pairs, nis);
  }
};
}  // namespace

AssociationResult DataAssociator::jcbb(const std::vector<std::vector<Pairing>>& cand,
                                       const AssociationCovariance& c, const std::vector<double>* sortKey) const {
  AssociationResult r;
  r.assoc.assign(cand.size(), kUnassociated);
  if (cand.empty()) return r;
  const double g = gate(2);
  // Observations with at least one individually compatible landmark, by sortKey (e.g. range) ascending.
  std::vector<size_t> idx(cand.size());
  std::iota(idx.begin(), idx.end(), 0);
  if (sortKey) std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return (*sortKey)[a] < (*sortKey)[b]; });
  std::vector<size_t> order, rest;
  std::vector<std::vector<const Pairing*>> levels;
  int maxL = -1;
  for (size_t j : idx) {
    std::vector<const Pairing*> ps;
    for (const Pairing& p : cand[j])
      if (p.d2 <= g) {
        ps.push_back(&p);
        maxL = std::max(maxL, p.landmark);
      }
    if (ps.empty()) continue;
    if (order.size() >= opt_.jcbbMaxObs) {
      rest.push_back(j);
      continue;
    }
    std::stable_sort(ps.begin(), ps.end(), [](const Pairing* a, const Pairing* b) { return a->d2 < b->d2; });
    order.push_back(j);
    levels.push_back(std::move(ps));
  }
  JcbbSearch s{*this, c, order, levels, opt_.jcbbMaxNodes, {}, Eigen::MatrixXd(2 * order.size() + 2, 2 * order.size() + 2),
               Eigen::VectorXd(2 * order.size() + 2), std::vector<int>(cand.size(), kUnassociated), {}, -1,
               std::numeric_limits<double>::infinity(), std::vector<char>(size_t(maxL + 1), 0), 0, false};
  s.run(0, 0, 0.0);
  r.nodes = s.nodes;
  r.nodeLimitHit = s.limitHit;
  if (s.bestPairs > 0) {
    r.assoc = s.best;
    r.jointNis = s.bestNis;
    r.dof = 2 * s.bestPairs;
  }
  // Observations beyond jcbbMaxObs: nearest neighbour among the landmarks JCBB left unused.
  if (!rest.empty()) {
    std::vector<char> used(size_t(maxL + 1), 0);
    for (int a : r.assoc)
      if (a >= 0) used[size_t(a)] = 1;
    std::vector<std::vector<Pairing>> sub(cand.size());
    for (size_t j : rest)
      for (const Pairing& p : cand[j])
        if (!used[size_t(p.landmark)]) sub[j].push_back(p);
    const AssociationResult nn = nearestNeighbour(sub, c);
    for (size_t j : rest) r.assoc[j] = nn.assoc[j];
  }
  markNew(cand, r);
  return r;
}

// --- Localization helpers: a known map, the robot's 3x3 covariance, every landmark a candidate. ---

namespace {
Pairing mapPairing(const AssociationProblem& p, size_t j, size_t l) {
  const Landmark& m = p.map->landmarks[l];
  Pairing q;
  q.landmark = int(l);
  const Eigen::Vector2d zp = predictRangeBearing(p.x, p.sensor, m.x, m.y, &q.Hr);
  q.nu = rangeBearingInnovation(p.obs[j], zp);
  q.Hl.setZero();
  return q;
}

AssociationCovariance mapCovariance(const AssociationProblem& p) {
  AssociationCovariance c;
  c.P3 = &p.P;
  c.R = p.R;
  return c;
}

std::vector<std::vector<Pairing>> mapCandidates(const AssociationProblem& p) {
  const AssociationCovariance c = mapCovariance(p);
  std::vector<std::vector<Pairing>> cand(p.obs.size());
  for (size_t j = 0; j < p.obs.size(); ++j)
    for (size_t l = 0; l < p.map->landmarks.size(); ++l) {
      Pairing q = mapPairing(p, j, l);
      DataAssociator::fillDistance(q, c);
      cand[j].push_back(q);
    }
  return cand;
}
}  // namespace

double individualDistance(const AssociationProblem& p, size_t j, size_t l, const Eigen::Matrix2d* R) {
  Pairing q = mapPairing(p, j, l);
  AssociationCovariance c = mapCovariance(p);
  if (R) c.R = *R;
  DataAssociator::fillDistance(q, c);
  return q.d2;
}

std::vector<int> associateNearestNeighbour(const AssociationProblem& p) {
  AssociationOptions o;
  o.gateProb = p.gateProb;
  return DataAssociator(o).nearestNeighbour(mapCandidates(p), mapCovariance(p)).assoc;
}

std::vector<int> associateJcbb(const AssociationProblem& p, size_t maxObs) {
  AssociationOptions o;
  o.gateProb = p.gateProb;
  o.jcbbMaxObs = maxObs;
  std::vector<double> ranges;
  for (const auto& z : p.obs) ranges.push_back(z.range);
  return DataAssociator(o).jcbb(mapCandidates(p), mapCovariance(p), &ranges).assoc;
}

double jointNis(const AssociationProblem& p, const std::vector<int>& assoc, int* dof) {
  std::vector<Pairing> qs;
  for (size_t j = 0; j < assoc.size(); ++j)
    if (assoc[j] >= 0) qs.push_back(mapPairing(p, j, size_t(assoc[j])));
  if (dof) *dof = 2 * int(qs.size());
  std::vector<const Pairing*> ptr;
  for (const auto& q : qs) ptr.push_back(&q);
  AssociationOptions o;
  o.gateProb = p.gateProb;
  return DataAssociator(o).jointNis(ptr, mapCovariance(p));
}

}  // namespace amr::localization
