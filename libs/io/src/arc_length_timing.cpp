// Timing an untimed path by its arc length: pose k, at distance s_k along the path, gets the time at which
// the timed odometry had travelled as far, t_k = S^-1(s_k * S_end / s_end) (linear interpolation; the scale
// removes the small difference of the two totals). Arc length is monotone in time, so this is the monotone
// time warp between the two (a 1-D dynamic time warping with a unique solution). Where the vehicle stands,
// S^-1 is not defined: the poses of a run of steps shorter than stillLength are spread evenly between the
// pose before the run and the first pose after it.
#include "amr/io/arc_length_timing.hpp"

#include <algorithm>

namespace amr::io {

std::vector<double> timesByArcLength(const std::vector<double>& s, const std::vector<double>& t,
                                     const std::vector<double>& S, double stillLength) {
  std::vector<double> out(s.size(), t.empty() ? 0.0 : t.front());
  if (t.empty() || t.size() != S.size() || s.empty()) return out;
  const double scale = s.back() > 0 && S.back() > 0 ? S.back() / s.back() : 1.0;
  for (size_t k = 0; k < s.size(); ++k) {
    const double target = s[k] * scale;
    const auto it = std::lower_bound(S.begin(), S.end(), target);  // first sample that has travelled as far
    if (it == S.begin()) {
      out[k] = t.front();
    } else if (it == S.end()) {
      out[k] = t.back();
    } else {
      const size_t i = size_t(it - S.begin());
      const double f = S[i] > S[i - 1] ? (target - S[i - 1]) / (S[i] - S[i - 1]) : 1.0;
      out[k] = t[i - 1] + f * (t[i] - t[i - 1]);
    }
  }
  // Stops: runs k0..k1 of still steps (pose k stays at pose k-1) between poses k0-1 and k1+1.
  for (size_t k = 1; k < s.size();) {
    if (s[k] - s[k - 1] >= stillLength) {
      ++k;
      continue;
    }
    size_t k1 = k;
    while (k1 + 1 < s.size() && s[k1 + 1] - s[k1] < stillLength) ++k1;
    const double ta = out[k - 1], tb = k1 + 1 < s.size() ? out[k1 + 1] : t.back();
    for (size_t j = k; j <= k1; ++j) out[j] = ta + double(j - k + 1) / double(k1 - k + 2) * (tb - ta);
    k = k1 + 1;
  }
  for (size_t k = 1; k < out.size(); ++k) out[k] = std::max(out[k], out[k - 1]);  // monotone despite rounding
  return out;
}

}  // namespace amr::io
