// Correlative scan matching (E. Olson, ICRA 2009): exhaustive evaluation of a pose lattice against a
// precomputed per-cell score exp(-f^2 / 2 s^2) of the likelihood field (Probabilistic Robotics 6.4). For each
// heading the endpoints are rotated once; translations by whole cells are index shifts. Coarse lattice first,
// then one cell and a finer heading step around the best.
#include "amr/localization/correlative_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace amr::localization {

CorrelativeMatcher::CorrelativeMatcher(const LikelihoodField& field, const maps::OccupancyGrid& map, double sigma)
    : w_(map.width()), h_(map.height()), res_(map.resolution()), origin_(map.origin()) {
  score_.resize(size_t(w_) * size_t(h_));
  free_.resize(score_.size());
  const double c = std::cos(origin_.yaw), s = std::sin(origin_.yaw);
  for (int r = 0; r < h_; ++r)
    for (int q = 0; q < w_; ++q) {
      const double gx = (q + 0.5) * res_, gy = (r + 0.5) * res_;
      const double f = field.value(origin_.x + c * gx - s * gy, origin_.y + s * gx + c * gy);
      const size_t i = size_t(r) * size_t(w_) + size_t(q);
      score_[i] = float(std::exp(-0.5 * f * f / (sigma * sigma)));
      free_[i] = map.isFree(q, r);
    }
}

CorrelativeMatcher::Endpoints CorrelativeMatcher::endpoints(const Scan& scan, int maxBeams) const {
  ScanModelConfig c;
  c.rejectDepthEdges = false;
  std::vector<int> ok;
  for (int k = 0; k < int(scan.ranges.size()); ++k)
    if (measuredStatus(scan, k, c) == BeamStatus::Used) ok.push_back(k);
  Endpoints e;
  const size_t n = std::min(ok.size(), size_t(std::max(1, maxBeams)));
  for (size_t j = 0; j < n; ++j) {
    const int k = ok[j * ok.size() / n];
    const double z = scan.ranges[size_t(k)];
    const double a = scan.sensorPose.yaw + scan.angleStart + k * scan.angleIncrement;
    e.x.push_back(scan.sensorPose.x + z * std::cos(a));
    e.y.push_back(scan.sensorPose.y + z * std::sin(a));
  }
  return e;
}

namespace {
constexpr size_t kTop = 4;  // coarse candidates refined

// The best `kTop` candidates, sorted by score, none within `dT` (m) and `dR` (rad) of a better one.
void keepTop(std::vector<CorrelativeMatch>& top, const CorrelativeMatch& c, double dT, double dR) {
  for (size_t i = 0; i < top.size(); ++i) {
    const CorrelativeMatch& t = top[i];
    if (std::hypot(t.pose.x - c.pose.x, t.pose.y - c.pose.y) < dT &&
        std::abs(wrapAngle(t.pose.yaw - c.pose.yaw)) < dR) {
      if (t.score >= c.score) return;
      top.erase(top.begin() + ptrdiff_t(i));
      break;
    }
  }
  auto at = std::find_if(top.begin(), top.end(), [&](const CorrelativeMatch& t) { return t.score < c.score; });
  top.insert(at, c);
  if (top.size() > kTop) top.pop_back();
}
}  // namespace

int CorrelativeMatcher::coarseStep(const CorrelativeSearchOptions& opt) const {
  return std::max(1, int(std::ceil(opt.linearWindow / res_)) / 12);
}

void CorrelativeMatcher::prepare(const CorrelativeSearchOptions& opt) const { pooled(coarseStep(opt) / 2); }

// The score table max-filtered over a (2h+1)^2 square (Olson 2009, multi-resolution): scored on it, a coarse
// lattice point bounds every translation within h cells of it, so a coarse step of up to 2h+1 cells cannot step
// over a narrow peak (on the plain table the 0.25 m coarse step of a 3.5 m window missed the true pose's peak,
// 0.05 m wide at sigma 0.1 m, and kept a wrong one: CARMEN Orebro was lost).
const std::vector<float>& CorrelativeMatcher::pooled(int h) const {
  auto it = pooled_.find(h);
  if (it != pooled_.end()) return it->second;
  // Separable: the maximum within h cells along the columns (dq = 1), then along the rows (dr = 1).
  const auto maxFilter = [&](const std::vector<float>& in, int dr, int dq) {
    std::vector<float> out(in.size());
    for (int r = 0; r < h_; ++r)
      for (int q = 0; q < w_; ++q) {
        float m = 0;
        for (int k = -h; k <= h; ++k) {
          const int rr = r + k * dr, qq = q + k * dq;
          if (rr >= 0 && rr < h_ && qq >= 0 && qq < w_) m = std::max(m, in[size_t(rr) * size_t(w_) + size_t(qq)]);
        }
        out[size_t(r) * size_t(w_) + size_t(q)] = m;
      }
    return out;
  };
  return pooled_.emplace(h, maxFilter(maxFilter(score_, 0, 1), 1, 0)).first->second;
}

// Lattice around `centre`: offsets -halfCells..halfCells in steps of cellStep cells, headings +-halfAngle.
// Scored on `table` (default: the plain score table); `top`, if given, collects the kTop best separate points.
CorrelativeMatch CorrelativeMatcher::grid(const Endpoints& e, const Pose2& centre, int halfCells, int cellStep,
                                          double halfAngle, double angleStep, const std::vector<uint8_t>* onlyFree,
                                          const Pose2* prior, double sigmaT, double sigmaR,
                                          const std::vector<float>* table, std::vector<CorrelativeMatch>* top) const {
  const std::vector<float>& cells = table ? *table : score_;
  CorrelativeMatch best;
  best.score = -1;
  best.beams = int(e.x.size());
  if (e.x.empty()) return best;
  const double oc = std::cos(origin_.yaw), os = std::sin(origin_.yaw);
  // The centre in grid coordinates (cells).
  const double cdx = centre.x - origin_.x, cdy = centre.y - origin_.y;
  const double cgx = (oc * cdx + os * cdy) / res_, cgy = (-os * cdx + oc * cdy) / res_;
  const int nA = std::max(0, int(std::floor(halfAngle / angleStep + 1e-9)));
  std::vector<int> ix(e.x.size()), iy(e.x.size());
  std::vector<ptrdiff_t> lin(e.x.size());  // ix + iy * w_: a shift whose endpoints all stay inside is one offset
  const int nT = halfCells / std::max(1, cellStep);
  const double inv = 1.0 / double(e.x.size());
  // A Gaussian prior on the displacement (as Cartographer weights its candidates): its translation factor per
  // lattice offset, computed once (the heading factor once per heading).
  const int nSide = 2 * nT + 1;
  std::vector<double> wT(prior ? size_t(nSide) * size_t(nSide) : 0);
  for (int j = -nT; j <= nT && prior; ++j)
    for (int i = -nT; i <= nT; ++i) {
      const double gx = i * cellStep * res_, gy = j * cellStep * res_;
      const double px = centre.x + oc * gx - os * gy, py = centre.y + os * gx + oc * gy;
      wT[size_t(j + nT) * size_t(nSide) + size_t(i + nT)] =
          std::exp(-0.5 * (std::pow(px - prior->x, 2) + std::pow(py - prior->y, 2)) / (sigmaT * sigmaT));
    }
  for (int a = -nA; a <= nA; ++a) {
    const double th = centre.yaw + a * angleStep;
    const double dr = prior ? wrapAngle(wrapAngle(th) - prior->yaw) : 0.0;
    const double wR = prior ? std::exp(-0.5 * dr * dr / (sigmaR * sigmaR)) : 1.0;
    const double c = std::cos(th - origin_.yaw), s = std::sin(th - origin_.yaw);
    int minX = w_, maxX = -1, minY = h_, maxY = -1;
    for (size_t b = 0; b < e.x.size(); ++b) {  // endpoint cell relative to the centre, grid frame
      ix[b] = int(std::floor(cgx + (c * e.x[b] - s * e.y[b]) / res_));
      iy[b] = int(std::floor(cgy + (s * e.x[b] + c * e.y[b]) / res_));
      lin[b] = ptrdiff_t(iy[b]) * w_ + ix[b];
      minX = std::min(minX, ix[b]), maxX = std::max(maxX, ix[b]);
      minY = std::min(minY, iy[b]), maxY = std::max(maxY, iy[b]);
    }
    for (int j = -nT; j <= nT; ++j)
      for (int i = -nT; i <= nT; ++i) {
        const int di = i * cellStep, dj = j * cellStep;
        if (onlyFree) {
          const int rc = int(std::floor(cgx)) + di, rr = int(std::floor(cgy)) + dj;
          if (rc < 0 || rr < 0 || rc >= w_ || rr >= h_ || !(*onlyFree)[size_t(rr) * size_t(w_) + size_t(rc)]) continue;
        }
        double sum = 0;
        const double weight = prior ? wT[size_t(j + nT) * size_t(nSide) + size_t(i + nT)] * wR : 1.0;
        if (minX + di >= 0 && minY + dj >= 0 && maxX + di < w_ && maxY + dj < h_) {
          // Four partial sums: one running sum is a chain of dependent additions (latency-bound). Branch and bound
          // over the endpoints: every score is <= 1, so once the sum so far plus one per endpoint left cannot
          // reach what the pose needs to count (beat the kTop-th candidate, or the best), the pose is dropped —
          // the result is the same as summing all.
          const double need = top ? (top->size() < kTop ? -1.0 : top->back().score) : best.score;
          const double sumNeed = need > 0 ? need / (weight * inv) * (1 - 1e-12) : -1.0;
          const float* sc0 = cells.data() + (ptrdiff_t(dj) * w_ + di);
          const ptrdiff_t* L = lin.data();
          const size_t n = lin.size();
          double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
          size_t b = 0;
          bool dropped = false;
          for (; b + 4 <= n; b += 4) {
            s0 += sc0[L[b]], s1 += sc0[L[b + 1]], s2 += sc0[L[b + 2]], s3 += sc0[L[b + 3]];
            if ((b & 12) == 12 && (s0 + s1) + (s2 + s3) + double(n - b - 4) < sumNeed) {
              dropped = true;
              break;
            }
          }
          if (dropped) continue;
          for (; b < n; ++b) s0 += sc0[L[b]];
          sum = (s0 + s1) + (s2 + s3);
        } else {
          for (size_t b = 0; b < ix.size(); ++b) {
            const int q = ix[b] + di, r = iy[b] + dj;
            if (q >= 0 && r >= 0 && q < w_ && r < h_) sum += cells[size_t(r) * size_t(w_) + size_t(q)];
          }
        }
        const double sc = sum * inv * weight;
        if (top && sc > (top->size() < kTop ? -1.0 : top->back().score)) {
          const double gx = di * res_, gy = dj * res_;
          keepTop(*top, {{centre.x + oc * gx - os * gy, centre.y + os * gx + oc * gy, wrapAngle(th)}, sc, best.beams},
                  2.5 * cellStep * res_, 2.5 * angleStep);
        }
        if (sc > best.score) {
          const double gx = di * res_, gy = dj * res_;
          best.score = sc;
          best.pose = {centre.x + oc * gx - os * gy, centre.y + os * gx + oc * gy, wrapAngle(th)};
        }
      }
  }
  return best;
}

double CorrelativeMatcher::score(const Scan& scan, const Pose2& pose, int maxBeams) const {
  const auto m = grid(endpoints(scan, maxBeams), pose, 0, 1, 0, 1, nullptr, nullptr, 1, 1);
  return std::max(0.0, m.score);
}

CorrelativeMatch CorrelativeMatcher::search(const Scan& scan, const Pose2& centre,
                                            const CorrelativeSearchOptions& opt) const {
  const Endpoints e = endpoints(scan, opt.maxBeams);
  // Coarse: about 12 steps each way in translation and 30 in heading (never finer than a cell / 0.5 deg).
  const int half = std::max(1, int(std::ceil(opt.linearWindow / res_)));
  const int step = coarseStep(opt);
  const double aStep = std::max(0.0087, opt.angularWindow / 30);
  const double sT = 3 * opt.linearWindow, sR = 3 * opt.angularWindow;
  // The coarse lattice scores every coarseStride-th endpoint.
  Endpoints ec;
  const size_t cs = size_t(std::max(1, opt.coarseStride));
  for (size_t b = 0; b < e.x.size(); b += cs) ec.x.push_back(e.x[b]), ec.y.push_back(e.y[b]);
  // Coarse: on the max-filtered table (an upper bound of every pose within half a step); the best few
  // separate candidates are refined and the best refined one kept.
  std::vector<CorrelativeMatch> top;
  const CorrelativeMatch c0 =
      grid(ec, centre, half, step, opt.angularWindow, aStep, nullptr, &centre, sT, sR,
           step > 1 ? &pooled(step / 2) : nullptr, &top);
  if (c0.score < 0) return c0;
  CorrelativeMatch m;
  m.score = -1;
  for (const CorrelativeMatch& c : top) {
    // Fine: one cell and a quarter of the coarse heading step around the candidate.
    CorrelativeMatch f = grid(e, c.pose, step, 1, aStep, std::max(0.0044, aStep / 4), nullptr, &centre, sT, sR);
    if (f.score > m.score) m = f;
  }
  const CorrelativeMatch f = grid(e, m.pose, 1, 1, aStep / 4, std::max(0.0022, aStep / 16), nullptr, &centre, sT, sR);
  if (f.score >= m.score) m = f;
  m.score = grid(e, m.pose, 0, 1, 0, 1, nullptr, nullptr, 1, 1).score;  // the match itself, without the prior
  return m;
}

CorrelativeMatch CorrelativeMatcher::global(const Scan& scan, double linearStep, double angularStep,
                                            int maxBeams) const {
  const Endpoints e = endpoints(scan, maxBeams);
  const double oc = std::cos(origin_.yaw), os = std::sin(origin_.yaw);
  // The lattice centred on the map's centre, covering it whole.
  const double gx = 0.5 * w_ * res_, gy = 0.5 * h_ * res_;
  const Pose2 centre{origin_.x + oc * gx - os * gy, origin_.y + os * gx + oc * gy, 0.0};
  const int half = (std::max(w_, h_) + 1) / 2;
  const int step = std::max(1, int(std::round(linearStep / res_)));
  CorrelativeMatch m = grid(e, centre, half, step, kPi - 1e-9, angularStep, &free_, nullptr, 1, 1);
  if (m.score < 0) return m;
  CorrelativeSearchOptions o;
  o.linearWindow = linearStep;
  o.angularWindow = angularStep;
  o.maxBeams = maxBeams;
  const CorrelativeMatch f = search(scan, m.pose, o);
  return f.score >= m.score ? f : m;
}

}  // namespace amr::localization
