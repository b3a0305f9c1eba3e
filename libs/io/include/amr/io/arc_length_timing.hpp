#pragma once
// Times for the poses of an untimed path from a timed odometry of the same drive, by matching the distance
// travelled (see arc_length_timing.cpp).
#include <vector>

namespace amr::io {

/// s[k]: distance travelled along the untimed path up to pose k (non-decreasing); t[i], S[i]: times of the timed
/// odometry and its distance travelled (non-decreasing). Returns a time per pose. BadInput-free: callers check sizes.
std::vector<double> timesByArcLength(const std::vector<double>& s, const std::vector<double>& t,
                                     const std::vector<double>& S, double stillLength = 1e-4);

}  // namespace amr::io
