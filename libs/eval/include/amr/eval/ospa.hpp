#pragma once
// OSPA, the optimal sub-pattern assignment metric between two finite point sets (Schuhmacher, Vo & Vo, "A
// Consistent Metric for Performance Evaluation of Multi-Object Filters", IEEE TSP 56(8), 2008). It scores a map
// without ids: position errors through the best one-to-one assignment, each error cut off at c, and every point
// left over (a duplicate, a spurious or a missing landmark) charged c. In metres, between 0 and c.
#include <Eigen/Core>
#include <vector>

namespace amr::eval {

/// Minimum-cost assignment of the rows of `cost` to distinct columns (Hungarian method: Kuhn 1955, Munkres
/// 1957, in the O(n^2 m) shortest-augmenting-path form with potentials). Rectangular matrices: min(rows, cols)
/// pairs. Returns the column of each row, -1 for rows left over.
std::vector<int> minCostAssignment(const Eigen::MatrixXd& cost);

struct OspaMetrics {
  double ospa = 0;          ///< d_c^(p)(X, Y)
  double localisation = 0;  ///< its part from the assigned pairs' errors (each cut off at c)
  double cardinality = 0;   ///< its part from |m - n|: ospa^p = localisation^p + cardinality^p
  size_t within = 0;        ///< assigned pairs closer than c
  double withinRmse = 0;    ///< RMS error of those pairs (0 when none)
};

/// OSPA of order p with cut-off c between estimated and true positions. Exact, and fast on large maps: pairs at
/// least c apart cost c^p whether assigned or not, so the assignment is solved per connected group of points
/// within c of each other.
OspaMetrics ospa(const std::vector<Eigen::Vector2d>& estimate, const std::vector<Eigen::Vector2d>& truth, double c,
                 double p = 2);

}  // namespace amr::eval
