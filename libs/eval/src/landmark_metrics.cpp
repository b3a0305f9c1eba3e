// Landmark map RMSE. Known ids: pairs by id, then the optional rigid or similarity alignment (Umeyama 1991).
// Unknown ids: ICP (Besl & McKay, IEEE PAMI 14(2), 1992) over mutual nearest neighbours within
// the gate, alternating association and alignment until the pairs stop changing.
#include "amr/eval/landmark_metrics.hpp"

#include <cmath>
#include <map>

namespace amr::eval {

namespace {
std::vector<std::pair<size_t, size_t>> mutualNearest(const std::vector<Landmark>& est,
                                                     const std::vector<Landmark>& gt, const Pose2& T,
                                                     double gate) {
  auto nearest = [](double x, double y, const std::vector<Eigen::Vector2d>& pts) {
    size_t best = 0;
    double bd = 1e300;
    for (size_t k = 0; k < pts.size(); ++k) {
      const double d = std::hypot(pts[k].x() - x, pts[k].y() - y);
      if (d < bd) bd = d, best = k;
    }
    return std::make_pair(best, bd);
  };
  std::vector<Eigen::Vector2d> e, g;
  for (const auto& l : est) {
    double x, y;
    T.transformPoint(l.x, l.y, x, y);
    e.push_back({x, y});
  }
  for (const auto& l : gt) g.push_back({l.x, l.y});
  std::vector<std::pair<size_t, size_t>> out;
  if (e.empty() || g.empty()) return out;
  for (size_t i = 0; i < e.size(); ++i) {
    auto [j, d] = nearest(e[i].x(), e[i].y(), g);
    if (d > gate) continue;
    if (nearest(g[j].x(), g[j].y(), e).first == i) out.push_back({i, j});
  }
  return out;
}
}  // namespace

LandmarkMetrics evaluateLandmarks(const std::vector<Landmark>& est, const std::vector<Landmark>& gt,
                                  const LandmarkOptions& opt) {
  LandmarkMetrics m;
  auto align = [&](const std::vector<std::pair<size_t, size_t>>& pairs, bool withScale) {
    if (opt.align == Alignment::None || pairs.size() < 2) return Similarity2{};
    std::vector<Eigen::Vector2d> s, d;
    for (auto [i, j] : pairs) {
      s.push_back({est[i].x, est[i].y});
      d.push_back({gt[j].x, gt[j].y});
    }
    return withScale ? umeyamaSim2(s, d) : Similarity2{umeyamaSE2(s, d), 1.0};
  };
  Similarity2 T;
  if (opt.useIds) {
    std::map<int, size_t> byId;
    for (size_t j = 0; j < gt.size(); ++j) byId[gt[j].id] = j;
    for (size_t i = 0; i < est.size(); ++i)
      if (auto it = byId.find(est[i].id); it != byId.end()) m.pairs.push_back({i, it->second});
    T = opt.transform ? Similarity2{*opt.transform, 1.0} : align(m.pairs, opt.withScale);
  } else if (opt.transform) {
    T.rigid = *opt.transform;
    m.pairs = mutualNearest(est, gt, T.rigid, opt.gate);
  } else {
    for (int it = 0; it < 50; ++it) {
      auto pairs = mutualNearest(est, gt, T.rigid, opt.gate);
      const Similarity2 next = align(pairs, false);
      const bool same = pairs == m.pairs;
      m.pairs = std::move(pairs);
      T = next;
      if (same) break;
    }
    m.pairs = mutualNearest(est, gt, T.rigid, opt.gate);
  }
  m.alignment = T.rigid;
  m.scale = T.scale;
  m.matched = m.pairs.size();
  std::vector<uint8_t> hit(gt.size(), 0);
  size_t truthHit = 0;
  for (auto [i, j] : m.pairs) truthHit += hit[j] ? 0 : (hit[j] = 1);
  m.spurious = est.size() - m.matched;
  m.missing = gt.size() - truthHit;
  double s = 0;
  for (auto [i, j] : m.pairs) {
    const Eigen::Vector2d p = T.apply(est[i].x, est[i].y);
    const double d = std::hypot(p.x() - gt[j].x, p.y() - gt[j].y);
    s += d * d;
    m.mean += d;
    m.max = std::max(m.max, d);
  }
  if (m.matched) {
    m.rmse = std::sqrt(s / double(m.matched));
    m.mean /= double(m.matched);
  }
  std::vector<Eigen::Vector2d> aligned, truth;
  for (const auto& l : est) aligned.push_back(T.apply(l.x, l.y));
  for (const auto& l : gt) truth.push_back({l.x, l.y});
  m.ospa = ospa(aligned, truth, opt.ospaCutoff);
  return m;
}

}  // namespace amr::eval
