// Data association for range-bearing observations against a known landmark map.
//  - Individual compatibility: D^2_jl = nu^T S^-1 nu <= chi2_2(p), S = H P H^T + R
//    (Probabilistic Robotics, Table 7.3, lines 15-18: maximum likelihood correspondence).
//  - Nearest neighbour: the closest individually compatible pairs, each landmark used once.
//  - JCBB: J. Neira, J. D. Tardos, "Data association in stochastic mapping using the joint compatibility
//    test", IEEE Trans. Robotics and Automation 17(6), 2001: depth-first search over hypotheses, a pairing
//    is added only if the joint NIS of all pairings stays within chi2_{2k}(p); branches that cannot beat
//    the best number of pairings are pruned.
#include "amr/localization/data_association.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <numeric>

#include "amr/core/error.hpp"
#include "amr/core/consistency.hpp"

namespace amr::localization {

Association parseAssociation(const std::string& name) {
  if (name == "known") return Association::Known;
  if (name == "nn") return Association::NearestNeighbour;
  if (name == "jcbb") return Association::Jcbb;
  throw BadInput("association: '" + name + "' is not one of known, nn, jcbb");
}

double individualDistance(const AssociationProblem& p, size_t j, size_t l) {
  const Landmark& m = p.map->landmarks[l];
  Eigen::Matrix<double, 2, 3> H;
  const Eigen::Vector2d zp = predictRangeBearing(p.x, p.sensor, m.x, m.y, &H);
  const Eigen::Vector2d nu = rangeBearingInnovation(p.obs[j], zp);
  const Eigen::Matrix2d S = H * p.P * H.transpose() + p.R;
  return nu.dot(S.ldlt().solve(nu));
}

std::vector<int> associateNearestNeighbour(const AssociationProblem& p) {
  const double gate = chi2Quantile(p.gateProb, 2);
  struct Pair {
    double d;
    int j, l;
  };
  std::vector<Pair> pairs;
  for (size_t j = 0; j < p.obs.size(); ++j)
    for (size_t l = 0; l < p.map->landmarks.size(); ++l) {
      const double d = individualDistance(p, j, l);
      if (d <= gate) pairs.push_back({d, int(j), int(l)});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<int> assoc(p.obs.size(), -1);
  std::vector<char> used(p.map->landmarks.size(), 0);
  for (const Pair& q : pairs)
    if (assoc[size_t(q.j)] < 0 && !used[size_t(q.l)]) {
      assoc[size_t(q.j)] = q.l;
      used[size_t(q.l)] = 1;
    }
  return assoc;
}

double jointNis(const AssociationProblem& p, const std::vector<int>& assoc, int* dof) {
  std::vector<size_t> js;
  for (size_t j = 0; j < assoc.size(); ++j)
    if (assoc[j] >= 0) js.push_back(j);
  const int k = int(js.size());
  if (dof) *dof = 2 * k;
  if (k == 0) return 0;
  Eigen::MatrixXd H(2 * k, 3);
  Eigen::VectorXd nu(2 * k);
  for (int i = 0; i < k; ++i) {
    const Landmark& m = p.map->landmarks[size_t(assoc[js[size_t(i)]])];
    Eigen::Matrix<double, 2, 3> Hi;
    const Eigen::Vector2d zp = predictRangeBearing(p.x, p.sensor, m.x, m.y, &Hi);
    H.block<2, 3>(2 * i, 0) = Hi;
    nu.segment<2>(2 * i) = rangeBearingInnovation(p.obs[js[size_t(i)]], zp);
  }
  Eigen::MatrixXd S = H * p.P * H.transpose();
  for (int i = 0; i < k; ++i) S.block<2, 2>(2 * i, 2 * i) += p.R;
  return nu.dot(S.ldlt().solve(nu));
}

namespace {
struct JcbbSearch {
  const AssociationProblem& p;
  const std::vector<size_t>& order;               // observations searched
  std::vector<std::vector<int>> candidates;       // individually compatible landmarks per searched obs
  std::vector<int> current, best;
  int bestPairs = -1;
  double bestNis = std::numeric_limits<double>::infinity();
  std::vector<char> used;
  size_t nodes = 0;

  void run(size_t depth, int pairs) {
    if (++nodes > 200000) return;  // hard cap on the search
    if (depth == order.size()) {
      const double nis = jointNis(p, current);
      if (pairs > bestPairs || (pairs == bestPairs && nis < bestNis)) {
        bestPairs = pairs;
        bestNis = nis;
        best = current;
      }
      return;
    }
    const size_t j = order[depth];
    for (int l : candidates[depth]) {
      if (used[size_t(l)]) continue;
      current[j] = l;
      int dof = 0;
      const double nis = jointNis(p, current, &dof);
      if (nis <= chi2Quantile(p.gateProb, dof)) {
        used[size_t(l)] = 1;
        run(depth + 1, pairs + 1);
        used[size_t(l)] = 0;
      }
      current[j] = -1;
    }
    // Null hypothesis for j, only if it can still beat the best.
    if (pairs + int(order.size() - depth - 1) >= bestPairs) run(depth + 1, pairs);
  }
};
}  // namespace

std::vector<int> associateJcbb(const AssociationProblem& p, size_t maxObs) {
  std::vector<int> assoc(p.obs.size(), -1);
  if (p.obs.empty()) return assoc;
  const double gate = chi2Quantile(p.gateProb, 2);
  // Observations with at least one individually compatible landmark, nearest first.
  std::vector<size_t> order;
  std::vector<std::vector<int>> cand;
  std::vector<size_t> idx(p.obs.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return p.obs[a].range < p.obs[b].range; });
  for (size_t j : idx) {
    std::vector<std::pair<double, int>> c;
    for (size_t l = 0; l < p.map->landmarks.size(); ++l) {
      const double d = individualDistance(p, j, l);
      if (d <= gate) c.push_back({d, int(l)});
    }
    if (c.empty() || order.size() >= maxObs) continue;
    std::sort(c.begin(), c.end());
    order.push_back(j);
    std::vector<int> ls;
    for (auto& e : c) ls.push_back(e.second);
    cand.push_back(ls);
  }
  JcbbSearch s{p, order, cand, std::vector<int>(p.obs.size(), -1), {}, -1,
               std::numeric_limits<double>::infinity(), std::vector<char>(p.map->landmarks.size(), 0), 0};
  s.run(0, 0);
  if (s.bestPairs > 0) assoc = s.best;
  return assoc;
}

}  // namespace amr::localization
