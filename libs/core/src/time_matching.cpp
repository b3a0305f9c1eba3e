// Time matching of stamped poses: binary search of each query among strictly increasing reference
// times, linear interpolation in between (heading along the shorter arc), and the checks that refuse a
// many-to-one matching.
#include "amr/core/time_matching.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "amr/core/error.hpp"

namespace amr {

namespace {
std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

void requireIncreasing(const std::vector<double>& t, const std::string& what, const char* role) {
  for (size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw BadInput(what + ": " + role + " times do not increase (row " + std::to_string(i) + " at t=" + num(t[i]) +
                     " after t=" + num(t[i - 1]) + "): poses cannot be matched by time");
}

// Queries sorted by time; equal times among the matched ones are a many-to-one matching.
void refuseEqualQueries(const std::vector<double>& query, const std::vector<uint8_t>& matched,
                        const std::string& what) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < query.size(); ++i)
    if (matched[i]) idx.push_back(i);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return query[a] < query[b]; });
  for (size_t k = 1; k < idx.size(); ++k)
    if (query[idx[k]] == query[idx[k - 1]]) {
      size_t n = 2;
      while (k + 1 < idx.size() && query[idx[k + 1]] == query[idx[k]]) ++k, ++n;
      throw BadInput(what + ": " + std::to_string(n) + " steps share the time t=" + num(query[idx[k]]) +
                     " and would all be matched to one pose (constant or low-precision timestamps?); "
                     "refusing a many-to-one matching");
    }
}
}  // namespace

Pose2 interpolatePose(const Pose2& a, const Pose2& b, double u) {
  return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), wrapAngle(a.yaw + u * wrapAngle(b.yaw - a.yaw))};
}

std::vector<std::optional<TimeMatch>> matchTimes(const std::vector<double>& query, const std::vector<double>& ref,
                                                 const TimeMatchOptions& opt, const std::string& what) {
  requireIncreasing(ref, what, "reference");
  std::vector<std::optional<TimeMatch>> out(query.size());
  if (ref.empty()) return out;
  // Per query: the interpolation bracket (if inside the span and the gap is not too wide) and the nearest
  // sample it may take as is (within snapDt, or within `extrapolate` outside the span).
  std::vector<std::optional<TimeMatch>> bracket(query.size());
  std::vector<size_t> snap(query.size(), ref.size());
  std::vector<double> snapDt(query.size(), 0);
  for (size_t q = 0; q < query.size(); ++q) {
    const double t = query[q];
    if (!std::isfinite(t)) continue;
    const size_t j = size_t(std::lower_bound(ref.begin(), ref.end(), t) - ref.begin());
    if (j < ref.size() && ref[j] == t) {
      bracket[q] = TimeMatch{j, j, 0.0};
      continue;
    }
    if (j == 0 || j == ref.size()) {
      const size_t e = j == 0 ? 0 : ref.size() - 1;
      if (std::abs(ref[e] - t) <= std::max(opt.extrapolate, opt.snapDt)) snap[q] = e, snapDt[q] = std::abs(ref[e] - t);
      continue;
    }
    const size_t a = j - 1, b = j;
    const size_t n = t - ref[a] <= ref[b] - t ? a : b;
    if (ref[b] - ref[a] <= opt.maxGap) bracket[q] = TimeMatch{a, b, (t - ref[a]) / (ref[b] - ref[a])};
    if (std::abs(ref[n] - t) <= opt.snapDt) snap[q] = n, snapDt[q] = std::abs(ref[n] - t);
  }
  // A sample is taken as is by at most one query (the nearest); the others interpolate, or stay unmatched
  // when they have no bracket (outside the span, across a wide gap).
  std::vector<size_t> owner(ref.size(), query.size());
  for (size_t q = 0; q < query.size(); ++q)
    if (snap[q] < ref.size()) {
      size_t& o = owner[snap[q]];
      if (o == query.size() || snapDt[q] < snapDt[o]) o = q;
    }
  std::vector<uint8_t> matched(query.size(), 0);
  for (size_t q = 0; q < query.size(); ++q) {
    if (snap[q] < ref.size() && owner[snap[q]] == q)
      out[q] = TimeMatch{snap[q], snap[q], 0.0};
    else
      out[q] = bracket[q];
    matched[q] = out[q].has_value();
  }
  refuseEqualQueries(query, matched, what);
  return out;
}

std::vector<std::optional<Pose2>> posesAtTimes(const std::vector<double>& query, const std::vector<StampedPose2>& traj,
                                               const TimeMatchOptions& opt, const std::string& what) {
  std::vector<size_t> order(traj.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return traj[a].t < traj[b].t; });
  std::vector<double> ref(traj.size());
  for (size_t i = 0; i < traj.size(); ++i) ref[i] = traj[order[i]].t;
  const auto m = matchTimes(query, ref, opt, what);
  std::vector<std::optional<Pose2>> out(query.size());
  for (size_t q = 0; q < query.size(); ++q)
    if (m[q]) out[q] = interpolatePose(traj[order[m[q]->a]].pose, traj[order[m[q]->b]].pose, m[q]->u);
  return out;
}

std::vector<std::pair<size_t, size_t>> associateNearest(const std::vector<double>& query,
                                                        const std::vector<double>& ref, double maxDt,
                                                        const std::string& what) {
  std::vector<size_t> order(ref.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ref[a] < ref[b]; });
  struct Cand {
    double dt;
    size_t q, r;
  };
  std::vector<Cand> cands;
  std::vector<uint8_t> qHas(query.size(), 0), rHas(ref.size(), 0);
  for (size_t q = 0; q < query.size(); ++q) {
    const double t = query[q];
    auto it = std::lower_bound(order.begin(), order.end(), t, [&](size_t g, double v) { return ref[g] < v; });
    // Both neighbours in time are candidates (one of them may be taken by another query).
    for (auto jt : {it, it == order.begin() ? order.end() : it - 1}) {
      if (jt == order.end()) continue;
      const double dt = std::abs(ref[*jt] - t);
      if (dt <= maxDt) cands.push_back({dt, q, *jt}), qHas[q] = 1, rHas[*jt] = 1;
    }
  }
  refuseEqualQueries(query, qHas, what);
  refuseEqualQueries(ref, rHas, what + " (reference)");
  std::stable_sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.dt < b.dt; });
  std::vector<uint8_t> usedQ(query.size(), 0), usedR(ref.size(), 0);
  std::vector<std::pair<size_t, size_t>> out;
  for (const auto& c : cands) {
    if (usedQ[c.q] || usedR[c.r]) continue;
    usedQ[c.q] = usedR[c.r] = 1;
    out.push_back({c.q, c.r});
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace amr
