#pragma once
// Reading amr-gait's steps.csv back, and the LIP residual of a log.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace amr::test {

/// Columns of a numeric CSV by name.
inline std::map<std::string, std::vector<double>> readCsvColumns(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    size_t i = 0;
    for (std::string c; std::getline(ss, c, ',') && i < names.size(); ++i)
      cols[names[i]].push_back(c == "L" ? 0 : c == "R" ? 1 : std::stod(c));
  }
  return cols;
}

/// Largest ZMP-equivalent residual |d2c/omega^2 - (c - z)| of the LIP c'' = omega^2 (c - z) over a log,
/// with the second difference matched to piecewise-linear accelerations (exact for the cart-table model):
///   c(k+1) - 2 c(k) + c(k-1) = dt^2 (a(k-1) + 4 a(k) + a(k+1)) / 6,  a = omega^2 (c - z).
inline double lipResidual(const std::vector<double>& t, const std::vector<double>& c, const std::vector<double>& z,
                          double omega2, size_t from = 1) {
  double worst = 0;
  for (size_t k = std::max<size_t>(1, from); k + 1 < c.size(); ++k) {
    const double dt = t[k + 1] - t[k];
    const double lhs = (c[k + 1] - 2 * c[k] + c[k - 1]) / (dt * dt * omega2);
    const double rhs = ((c[k - 1] - z[k - 1]) + 4 * (c[k] - z[k]) + (c[k + 1] - z[k + 1])) / 6;
    worst = std::max(worst, std::abs(lhs - rhs));
  }
  return worst;
}

}  // namespace amr::test
