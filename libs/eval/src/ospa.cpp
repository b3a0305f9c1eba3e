// OSPA metric (Schuhmacher, Vo & Vo, IEEE TSP 56(8), 2008) and the Hungarian assignment it needs.
#include "amr/eval/ospa.hpp"

#include <algorithm>
#include <boost/pending/disjoint_sets.hpp>
#include <cmath>
#include <limits>

#include "amr/core/error.hpp"

namespace amr::eval {

std::vector<int> minCostAssignment(const Eigen::MatrixXd& cost) {
  const bool transposed = cost.rows() > cost.cols();
  const Eigen::MatrixXd a = transposed ? Eigen::MatrixXd(cost.transpose()) : cost;
  const int n = int(a.rows()), m = int(a.cols());  // n <= m
  // Row potentials u, column potentials v; way[j]: the column before j on the augmenting path; match[j]: the
  // row of column j (1-based, 0 = free). Column 0 is the virtual start of each row's path.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0);
  std::vector<int> match(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    match[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do {  // Dijkstra on reduced costs until a free column is reached
      used[j0] = 1;
      const int i0 = match[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) u[match[j]] += delta, v[j] -= delta;
        else minv[j] -= delta;
      }
      j0 = j1;
    } while (match[j0] != 0);
    do {  // augment along the path
      const int j1 = way[j0];
      match[j0] = match[j1];
      j0 = j1;
    } while (j0);
  }
  std::vector<int> rowOf(m, -1), colOf(n, -1);
  for (int j = 1; j <= m; ++j)
    if (match[j]) colOf[match[j] - 1] = j - 1, rowOf[j - 1] = match[j] - 1;
  return transposed ? rowOf : colOf;
}

OspaMetrics ospa(const std::vector<Eigen::Vector2d>& x, const std::vector<Eigen::Vector2d>& y, double c, double p) {
  if (!(c > 0) || !(p >= 1)) throw BadInput("OSPA: the cut-off must be > 0 and the order >= 1");
  OspaMetrics out;
  const size_t m = x.size(), n = y.size(), N = std::max(m, n);
  if (N == 0) return out;
  // Groups: connected components of the graph joining an estimate (i) and a truth point (m + j) closer than c.
  boost::disjoint_sets_with_storage<> groups(m + n);
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < n; ++j)
      if ((x[i] - y[j]).norm() < c) groups.union_set(i, m + j);
  std::vector<std::vector<size_t>> rows(m + n), cols(m + n);
  for (size_t i = 0; i < m; ++i) rows[groups.find_set(i)].push_back(i);
  for (size_t j = 0; j < n; ++j) cols[groups.find_set(m + j)].push_back(j);
  const double cp = std::pow(c, p);
  double within = 0, withinSq = 0;
  for (size_t g = 0; g < m + n; ++g) {
    if (rows[g].empty() || cols[g].empty()) continue;
    Eigen::MatrixXd cost(rows[g].size(), cols[g].size());
    for (size_t a = 0; a < rows[g].size(); ++a)
      for (size_t b = 0; b < cols[g].size(); ++b) cost(a, b) = std::pow(std::min((x[rows[g][a]] - y[cols[g][b]]).norm(), c), p);
    const auto col = minCostAssignment(cost);
    for (size_t a = 0; a < col.size(); ++a) {
      if (col[a] < 0 || cost(a, col[a]) >= cp) continue;
      within += cost(a, col[a]);
      withinSq += (x[rows[g][a]] - y[cols[g][col[a]]]).squaredNorm();
      ++out.within;
    }
  }
  // min(m, n) assigned pairs: `within` of them closer than c, the others charged c^p, as is each of |m - n| left.
  const double loc = within + cp * double(std::min(m, n) - out.within), card = cp * double(N - std::min(m, n));
  out.localisation = std::pow(loc / double(N), 1 / p);
  out.cardinality = std::pow(card / double(N), 1 / p);
  out.ospa = std::pow((loc + card) / double(N), 1 / p);
  out.withinRmse = out.within ? std::sqrt(withinSq / double(out.within)) : 0.0;
  return out;
}

}  // namespace amr::eval
