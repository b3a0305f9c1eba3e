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
    : w_(map.width()), h_(map.height()), res_(map.resolution()), sigma_(sigma), origin_(map.origin()) {
  score_.resize(size_t(w_) * size_t(h_));
  free_.resize(score_.size());
  field_.resize(score_.size());
  const double c = std::cos(origin_.yaw), s = std::sin(origin_.yaw);
  for (int r = 0; r < h_; ++r)
    for (int q = 0; q < w_; ++q) {
      const double gx = (q + 0.5) * res_, gy = (r + 0.5) * res_;
      const double f = field.value(origin_.x + c * gx - s * gy, origin_.y + s * gx + c * gy);
      const size_t i = size_t(r) * size_t(w_) + size_t(q);
      score_[i] = float(std::exp(-0.5 * f * f / (sigma * sigma)));
      free_[i] = map.isFree(q, r);
      field_[i] = float(f);  // the field's sample at the cell centre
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
    e.bx.push_back(scan.sensorPose.x + (z - res_) * std::cos(a));
    e.by.push_back(scan.sensorPose.y + (z - res_) * std::sin(a));
  }
  return e;
}

namespace {
// The best `keep` candidates, sorted by score, none within `dT` (m) and `dR` (rad) of a better one.
void keepTop(std::vector<CorrelativeMatch>& top, const CorrelativeMatch& c, double dT, double dR, size_t keep) {
  const auto near = [&](const CorrelativeMatch& t) { return posesWithin(t.pose, c.pose, dT, dR); };
  for (const CorrelativeMatch& t : top)
    if (near(t) && t.score >= c.score) return;
  top.erase(std::remove_if(top.begin(), top.end(), near), top.end());  // every worse neighbour goes
  auto at = std::find_if(top.begin(), top.end(), [&](const CorrelativeMatch& t) { return t.score < c.score; });
  top.insert(at, c);
  if (top.size() > keep) top.pop_back();
}

// out = the maximum of `in` (w x h, row-major) over the (2 r + 1)^2 cells around each cell, cells outside the
// grid left out; separable, whole rows at a time.
template <typename T>
std::vector<T> boxMax(const std::vector<T>& in, int w, int h, int r) {
  std::vector<T> rows(in.size(), T(0)), out(in.size(), T(0));
  for (size_t y = 0; y < size_t(h); ++y) {  // along x
    const T* row = in.data() + y * size_t(w);
    T* o = rows.data() + y * size_t(w);
    for (int k = -r; k <= r; ++k)
      for (int x = std::max(0, -k); x < std::min(w, w - k); ++x) o[x] = std::max(o[x], row[x + k]);
  }
  for (int y = 0; y < h; ++y) {  // along y
    T* o = out.data() + size_t(y) * size_t(w);
    for (int k = std::max(-r, -y); k <= r && y + k < h; ++k) {
      const T* row = rows.data() + size_t(y + k) * size_t(w);
      for (size_t x = 0; x < size_t(w); ++x) o[x] = std::max(o[x], row[x]);
    }
  }
  return out;
}

// The prior weight of each lattice point (offsets -nT..nT of `step` cells around `centre`, row-major by j then
// i): a Gaussian (sigma `sigmaT`) of its distance to `prior`, as Cartographer weights its candidates.
std::vector<double> priorWeights(const Pose2& centre, const Pose2& prior, const Pose2& origin, int nT, int step,
                                 double res, double sigmaT) {
  const double oc = std::cos(origin.yaw), os = std::sin(origin.yaw);
  const size_t nSide = size_t(2 * nT + 1);
  std::vector<double> wT(nSide * nSide);
  for (int j = -nT; j <= nT; ++j)
    for (int i = -nT; i <= nT; ++i) {
      const double gx = i * step * res, gy = j * step * res;
      const double px = centre.x + oc * gx - os * gy, py = centre.y + os * gx + oc * gy;
      wT[size_t(j + nT) * nSide + size_t(i + nT)] =
          std::exp(-0.5 * (std::pow(px - prior.x, 2) + std::pow(py - prior.y, 2)) / (sigmaT * sigmaT));
    }
  return wT;
}
}  // namespace

int CorrelativeMatcher::coarseStep(const CorrelativeSearchOptions& opt) const {
  return std::max(1, int(std::ceil(opt.linearWindow / res_)) / 12);
}

void CorrelativeMatcher::prepare(const CorrelativeSearchOptions& opt) const {
  if (coarseStep(opt) > 1) pooled(coarseStep(opt) / 2);  // a step of one cell is scored on score_ itself
  if (opt.branchAndBound) pyramid(coarseStep(opt));
}

// The score table max-filtered over a (2h+1)^2 square (Olson 2009, multi-resolution): scored on it, a coarse
// lattice point bounds every translation within h cells of it, so a coarse step of up to 2h+1 cells cannot step
// over a narrow peak (on the plain table the 0.25 m coarse step of a 3.5 m window missed the true pose's peak,
// 0.05 m wide at sigma 0.1 m, and kept a wrong one: CARMEN Orebro was lost).
const std::vector<float>& CorrelativeMatcher::pooled(int h) const {
  auto it = pooled_.find(h);
  if (it != pooled_.end()) return it->second;
  return pooled_.emplace(h, boxMax(score_, w_, h_, h)).first->second;
}

// A pose's position in grid coordinates (cells from the map's origin, along its axes).
void CorrelativeMatcher::gridCoords(const Pose2& p, double& gx, double& gy) const {
  const double oc = std::cos(origin_.yaw), os = std::sin(origin_.yaw);
  const double dx = p.x - origin_.x, dy = p.y - origin_.y;
  gx = (oc * dx + os * dy) / res_, gy = (-os * dx + oc * dy) / res_;
}

// The endpoints' cells at heading `th` relative to the centre's cell (cgx, cgy) and their bounding box, into `hd`
// (its buffers reused from heading to heading).
void CorrelativeMatcher::rotate(const Endpoints& e, double cgx, double cgy, double th, Heading& hd) const {
  hd.th = th;
  const size_t n = e.x.size();
  hd.ix.resize(n), hd.iy.resize(n), hd.lin.resize(n);
  const double c = std::cos(th - origin_.yaw), s = std::sin(th - origin_.yaw), res = res_;
  const auto floorInt = [](double v) {  // std::floor for cells (|v| < 2^31), without its library call
    const int i = int(v);
    return i - int(v < double(i));
  };
  // Locals, not hd's members: the stores to the vectors would otherwise reload them every endpoint.
  int minX = w_, maxX = -1, minY = h_, maxY = -1;
  const ptrdiff_t w = w_;
  const double* ex = e.x.data();
  const double* ey = e.y.data();
  int* ix = hd.ix.data();
  int* iy = hd.iy.data();
  ptrdiff_t* lin = hd.lin.data();
  for (size_t b = 0; b < n; ++b) {
    const int qx = floorInt(cgx + (c * ex[b] - s * ey[b]) / res);
    const int qy = floorInt(cgy + (s * ex[b] + c * ey[b]) / res);
    ix[b] = qx, iy[b] = qy, lin[b] = ptrdiff_t(qy) * w + qx;
    minX = std::min(minX, qx), maxX = std::max(maxX, qx);
    minY = std::min(minY, qy), maxY = std::max(maxY, qy);
  }
  hd.minX = minX, hd.maxX = maxX, hd.minY = minY, hd.maxY = maxY;
}

// Sum of `cells` over the endpoints shifted by (di, dj) cells; -1 once the sum so far plus one per endpoint left
// falls below `sumNeed` (every score is <= 1, so the pose cannot count: the same choice as summing all).
double CorrelativeMatcher::sumAt(const std::vector<float>& cells, const Heading& hd, int di, int dj,
                                 double sumNeed) const {
  const size_t n = hd.lin.size();
  if (hd.minX + di >= 0 && hd.minY + dj >= 0 && hd.maxX + di < w_ && hd.maxY + dj < h_) {
    // Four partial sums: one running sum is a chain of dependent additions (latency-bound).
    const float* sc0 = cells.data() + (ptrdiff_t(dj) * w_ + di);
    const ptrdiff_t* L = hd.lin.data();
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    size_t b = 0;
    for (; b + 4 <= n; b += 4) {
      s0 += sc0[L[b]], s1 += sc0[L[b + 1]], s2 += sc0[L[b + 2]], s3 += sc0[L[b + 3]];
      if ((b & 12) == 12 && (s0 + s1) + (s2 + s3) + double(n - b - 4) < sumNeed) return -1;
    }
    for (; b < n; ++b) s0 += sc0[L[b]];
    return (s0 + s1) + (s2 + s3);
  }
  double sum = 0;
  for (size_t b = 0; b < n; ++b) {
    const int q = hd.ix[b] + di, r = hd.iy[b] + dj;
    if (q >= 0 && r >= 0 && q < w_ && r < h_) sum += cells[size_t(r) * size_t(w_) + size_t(q)];
  }
  return sum;
}

namespace {
constexpr int kLevels = 4;  // branch-and-bound levels above the lattice: nodes of up to 16 x 16 lattice points
}  // namespace

const CorrelativeMatcher::Pyramid& CorrelativeMatcher::pyramid(int step) const {
  auto it = pyramids_.find(step);
  if (it != pyramids_.end()) return it->second;
  const int h0 = step / 2;
  Pyramid p;
  p.pad = ((1 << kLevels) - 1) * step + h0;
  p.wp = w_ + p.pad + h0, p.hp = h_ + p.pad + h0;
  const size_t wp = size_t(p.wp), np = wp * size_t(p.hp);
  // Level 0, padded: the score rounded up to 1/255 (a bound stays a bound), max-filtered over (2 h0 + 1)^2 cells.
  std::vector<uint8_t> q(np, 0);
  for (int r = 0; r < h_; ++r)
    for (int c = 0; c < w_; ++c)
      q[size_t(r + p.pad) * wp + size_t(c + p.pad)] =
          uint8_t(std::min(255.0f, std::ceil(score_[size_t(r) * size_t(w_) + size_t(c)] * 255.0f)));
  std::vector<uint8_t> lev = boxMax(q, p.wp, p.hp, h0), tmp(np);
  // Each level from the one below by two shifted maxima per axis, whole rows at a time: level L at cell x covers
  // x - h0 .. x + (2^L - 1) step + h0 = level L-1 at x and at x + 2^(L-1) step (contiguous, as 2 h0 + 1 >= step).
  for (int L = 1; L <= kLevels; ++L) {
    const int d = (1 << (L - 1)) * step;
    std::vector<uint8_t> next(np);
    for (size_t r = 0; r < size_t(p.hp); ++r) {  // along x: max(lev[x], lev[x + d])
      const uint8_t* row = lev.data() + r * wp;
      uint8_t* o = tmp.data() + r * wp;
      const size_t split = wp > size_t(d) ? wp - size_t(d) : 0;
      for (size_t x = 0; x < split; ++x) o[x] = std::max(row[x], row[x + size_t(d)]);
      std::copy(row + split, row + wp, o + split);
    }
    for (size_t r = 0; r < size_t(p.hp); ++r) {  // along y: max(row r, row r + d)
      const uint8_t* row = tmp.data() + r * wp;
      uint8_t* o = next.data() + r * wp;
      if (r + size_t(d) < size_t(p.hp)) {
        const uint8_t* below = row + size_t(d) * wp;
        for (size_t x = 0; x < wp; ++x) o[x] = std::max(row[x], below[x]);
      } else {
        std::copy(row, row + wp, o);
      }
    }
    lev = next;
    p.level.push_back(std::move(next));
  }
  return pyramids_.emplace(step, std::move(p)).first->second;
}

// Branch and bound over the coarse lattice's translations (Hess, Kohler, Rapp, Andor, "Real-time loop closure in
// 2D LIDAR SLAM", ICRA 2016, Algorithm 3), every heading's nodes in one depth-first search, best bound first: a node
// of 2^L x 2^L lattice points is bounded by the pyramid's level L times the largest prior weight over it (the prior
// is centred on `centre`), and dropped when that cannot beat the kRefined-th candidate; a single lattice point is
// scored exactly as grid() scores it, so the best point is the exhaustive lattice's (the other kRefined - 1,
// separated as keepTop separates them, can differ where the order in which near points are met decides which is
// kept).
void CorrelativeMatcher::branchAndBound(const Endpoints& e, const Pose2& centre, int halfCells, int step,
                                        double halfAngle, double angleStep, double sigmaT, double sigmaR,
                                        std::vector<CorrelativeMatch>& top) const {
  if (e.x.empty()) return;
  const std::vector<float>& cells = step > 1 ? pooled(step / 2) : score_;
  const Pyramid& pyr = pyramid(step);
  const double oc = std::cos(origin_.yaw), os = std::sin(origin_.yaw);
  double cgx, cgy;
  gridCoords(centre, cgx, cgy);
  const int nA = std::max(0, int(std::floor(halfAngle / angleStep + 1e-9)));
  const int nT = halfCells / step, nSide = 2 * nT + 1;
  const size_t n = e.x.size();
  const double inv = 1.0 / double(n), lat = step * res_;
  const std::vector<double> wT = priorWeights(centre, centre, origin_, nT, step, res_, sigmaT);  // as grid() has them
  std::vector<Heading> hds(size_t(2 * nA + 1));
  std::vector<ptrdiff_t> linP(hds.size() * n);  // the endpoints' padded cells in the pyramid, heading by heading
  for (int a = -nA; a <= nA; ++a) {
    Heading& hd = hds[size_t(a + nA)];
    rotate(e, cgx, cgy, centre.yaw + a * angleStep, hd);
    const double dr = wrapAngle(wrapAngle(hd.th) - centre.yaw);
    hd.wR = std::exp(-0.5 * dr * dr / (sigmaR * sigmaR));
    ptrdiff_t* lp = linP.data() + size_t(a + nA) * n;
    for (size_t b = 0; b < n; ++b) lp[b] = ptrdiff_t(hd.iy[b] + pyr.pad) * pyr.wp + hd.ix[b] + pyr.pad;
  }
  // The largest translation weight over a node's box, one factor per axis: exp(-d^2 / 2 sigma^2) of the distance
  // from the centre to the box along that axis, by anchor and level (the same for x and y).
  std::vector<double> wAxis(size_t(nSide) * size_t(kLevels + 1));
  for (int i = -nT; i <= nT; ++i)
    for (int L = 0; L <= kLevels; ++L) {
      const double d = std::clamp(0.0, i * lat, std::min(nT, i + (1 << L) - 1) * lat);
      wAxis[size_t(i + nT) * size_t(kLevels + 1) + size_t(L)] = std::exp(-0.5 * d * d / (sigmaT * sigmaT));
    }
  const auto need = [&] { return top.size() < kRefined ? -1.0 : top.back().score; };
  struct Node {
    int a, i, j, L;  // heading index, lattice anchor (lowest i, j), level (0: one lattice point)
    double bound;
  };
  // A node's bound, or -1 once its sum cannot reach what a point needs. Its largest prior weight is the weight
  // at the point of its box nearest the prior.
  const auto bound = [&](int a, int i, int j, int L) {
    const Heading& hd = hds[size_t(a)];
    const int di = i * step, dj = j * step;
    const double nd = need();
    if (L == 0) {
      const double w = wT[size_t(j + nT) * size_t(nSide) + size_t(i + nT)] * hd.wR;
      const double sum = sumAt(cells, hd, di, dj, nd > 0 ? nd / (w * inv) * (1 - 1e-12) : -1.0);
      return sum < 0 ? -1.0 : sum * inv * w;
    }
    const double w = wAxis[size_t(i + nT) * size_t(kLevels + 1) + size_t(L)] *
                     wAxis[size_t(j + nT) * size_t(kLevels + 1) + size_t(L)] * hd.wR * (1 + 1e-9);
    const std::vector<uint8_t>& lev = pyr.level[size_t(L - 1)];
    const long needQ = nd > 0 ? long(std::floor(nd / (w * inv) * 255.0 * (1 - 1e-9))) : -1;
    long sum = 0;
    if (hd.minX + di + pyr.pad >= 0 && hd.minY + dj + pyr.pad >= 0 && hd.maxX + di + pyr.pad < pyr.wp &&
        hd.maxY + dj + pyr.pad < pyr.hp) {
      const uint8_t* base = lev.data() + (ptrdiff_t(dj) * pyr.wp + di);
      const ptrdiff_t* lp = linP.data() + size_t(a) * n;
      for (size_t b = 0; b < n; ++b) {
        sum += base[lp[b]];
        if ((b & 15) == 15 && sum + long(n - b - 1) * 255 < needQ) return -1.0;
      }
    } else {
      for (size_t b = 0; b < n; ++b) {
        const int q = hd.ix[b] + di + pyr.pad, r = hd.iy[b] + dj + pyr.pad;
        if (q >= 0 && r >= 0 && q < pyr.wp && r < pyr.hp) sum += lev[size_t(r) * size_t(pyr.wp) + size_t(q)];
      }
    }
    return sum < needQ ? -1.0 : double(sum) / 255.0 * inv * w;
  };
  std::vector<Node> stack;
  for (int a = 0; a < int(hds.size()); ++a)
    for (int j = -nT; j <= nT; j += 1 << kLevels)
      for (int i = -nT; i <= nT; i += 1 << kLevels) stack.push_back({a, i, j, kLevels, bound(a, i, j, kLevels)});
  const auto byBound = [](const Node& x, const Node& y) { return x.bound < y.bound; };
  std::sort(stack.begin(), stack.end(), byBound);  // the best last: popped first
  std::vector<Node> children;
  while (!stack.empty()) {
    const Node nd = stack.back();
    stack.pop_back();
    if (nd.bound < 0 || nd.bound <= need()) continue;
    if (nd.L == 0) {
      const double gx = nd.i * lat, gy = nd.j * lat;
      keepTop(top,
              {{centre.x + oc * gx - os * gy, centre.y + os * gx + oc * gy, wrapAngle(hds[size_t(nd.a)].th)},
               nd.bound, int(n)},
              2.5 * lat, 2.5 * angleStep, kRefined);
      continue;
    }
    children.clear();
    const int half = 1 << (nd.L - 1);
    for (int dj = 0; dj <= half; dj += half)
      for (int di = 0; di <= half; di += half) {
        const int i = nd.i + di, j = nd.j + dj;
        if (i > nT || j > nT) continue;
        const double b = bound(nd.a, i, j, nd.L - 1);
        if (b > need()) children.push_back({nd.a, i, j, nd.L - 1, b});
      }
    std::sort(children.begin(), children.end(), byBound);
    stack.insert(stack.end(), children.begin(), children.end());
  }
}

// Lattice around `centre`: offsets -halfCells..halfCells in steps of cellStep cells, headings +-halfAngle.
// Scored on `table` (default: the plain score table); `top`, if given, collects the `keep` best separate points.
// Only a pose scoring above `floor` is returned (else the score stays at `floor`): a refinement that cannot beat
// another candidate's drops its poses early.
CorrelativeMatch CorrelativeMatcher::grid(const Endpoints& e, const Pose2& centre, int halfCells, int cellStep,
                                          double halfAngle, double angleStep, const std::vector<uint8_t>* onlyFree,
                                          const Pose2* prior, double sigmaT, double sigmaR,
                                          const std::vector<float>* table, std::vector<CorrelativeMatch>* top,
                                          double floor, size_t keep) const {
  const std::vector<float>& cells = table ? *table : score_;
  CorrelativeMatch best;
  best.score = floor;
  best.beams = int(e.x.size());
  if (e.x.empty()) return best;
  const double oc = std::cos(origin_.yaw), os = std::sin(origin_.yaw);
  double cgx, cgy;  // the centre in grid coordinates (cells)
  gridCoords(centre, cgx, cgy);
  const int nA = std::max(0, int(std::floor(halfAngle / angleStep + 1e-9)));
  const int nT = halfCells / std::max(1, cellStep);
  const double inv = 1.0 / double(e.x.size());
  // A Gaussian prior on the displacement: its translation factor per lattice offset, computed once (the heading
  // factor once per heading).
  const int nSide = 2 * nT + 1;
  const std::vector<double> wT =
      prior ? priorWeights(centre, *prior, origin_, nT, cellStep, res_, sigmaT) : std::vector<double>{};
  Heading hd;
  for (int a = -nA; a <= nA; ++a) {
    const double th = centre.yaw + a * angleStep;
    const double dr = prior ? wrapAngle(wrapAngle(th) - prior->yaw) : 0.0;
    const double wR = prior ? std::exp(-0.5 * dr * dr / (sigmaR * sigmaR)) : 1.0;
    rotate(e, cgx, cgy, th, hd);
    for (int j = -nT; j <= nT; ++j)
      for (int i = -nT; i <= nT; ++i) {
        const int di = i * cellStep, dj = j * cellStep;
        if (onlyFree) {
          const int rc = int(std::floor(cgx)) + di, rr = int(std::floor(cgy)) + dj;
          if (rc < 0 || rr < 0 || rc >= w_ || rr >= h_ || !(*onlyFree)[size_t(rr) * size_t(w_) + size_t(rc)]) continue;
        }
        const double weight = prior ? wT[size_t(j + nT) * size_t(nSide) + size_t(i + nT)] * wR : 1.0;
        // What the pose needs to count: beat the keep-th candidate, or the best.
        const double need = top ? (top->size() < keep ? -1.0 : top->back().score) : best.score;
        const double sum = sumAt(cells, hd, di, dj, need > 0 ? need / (weight * inv) * (1 - 1e-12) : -1.0);
        if (sum < 0) continue;
        const double sc = sum * inv * weight;
        if (top && sc > (top->size() < keep ? -1.0 : top->back().score)) {
          const double gx = di * res_, gy = dj * res_;
          keepTop(*top, {{centre.x + oc * gx - os * gy, centre.y + os * gx + oc * gy, wrapAngle(th)}, sc, best.beams},
                  2.5 * cellStep * res_, 2.5 * angleStep, keep);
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

// The mean score of the endpoints at `pose`, as the table has it except for an endpoint behind a surface: the point
// one cell back along its ray lies inside an obstacle and the field rises from there to the endpoint (it is past
// the obstacle's middle, its nearest free side the far one; the test of the EKF's update, ekf_localization.cpp
// flagBehind, on the cells' samples). The table's exp(-f^2 / 2 s^2) of the unsigned distance scores the far face
// as a surface, but the beam would have stopped at the near one, at least the back point's depth and one cell
// before the endpoint: that depth is scored instead (a start 0.28 m off on office's 0.2 m walls matched 0.15 m
// off, 0.985 against 0.985 at the truth). Never above the table's score, so the lattices' bounds still hold.
double CorrelativeMatcher::rayScore(const Endpoints& e, const Pose2& pose) const {
  if (e.x.empty()) return 0;
  const double c = std::cos(pose.yaw - origin_.yaw), s = std::sin(pose.yaw - origin_.yaw);
  double cgx, cgy;
  gridCoords(pose, cgx, cgy);
  const auto cell = [&](double x, double y) -> ptrdiff_t {  // the grid cell of a robot-frame point, -1 outside
    const double u = cgx + (c * x - s * y) / res_, v = cgy + (s * x + c * y) / res_;
    if (!(u >= 0 && v >= 0 && u < w_ && v < h_)) return -1;
    return ptrdiff_t(int(v)) * w_ + int(u);
  };
  double sum = 0;
  for (size_t b = 0; b < e.x.size(); ++b) {
    const ptrdiff_t k = cell(e.x[b], e.y[b]);
    if (k < 0) continue;
    const ptrdiff_t kb = cell(e.bx[b], e.by[b]);
    if (kb >= 0 && field_[size_t(kb)] < 0 && field_[size_t(k)] > field_[size_t(kb)]) {
      const double d = res_ - field_[size_t(kb)];  // at least the back point's depth and the cell beyond it
      sum += std::min(double(score_[size_t(k)]), std::exp(-0.5 * d * d / (sigma_ * sigma_)));
    } else {
      sum += score_[size_t(k)];
    }
  }
  return sum / double(e.x.size());
}

double CorrelativeMatcher::score(const Scan& scan, const Pose2& pose, int maxBeams) const {
  return rayScore(endpoints(scan, maxBeams), pose);
}

CorrelativeMatch CorrelativeMatcher::search(const Scan& scan, const Pose2& centre,
                                            const CorrelativeSearchOptions& opt) const {
  const Endpoints e = endpoints(scan, opt.maxBeams);
  // Coarse: about 12 steps each way in translation and opt.angularSteps in heading (never finer than a cell / 0.5
  // deg).
  const int half = std::max(1, int(std::ceil(opt.linearWindow / res_)));
  const int step = coarseStep(opt);
  const double aStep = std::max(0.0087, opt.angularWindow / std::max(1, opt.angularSteps));
  const double sT = 3 * opt.linearWindow, sR = 3 * opt.angularWindow;
  // The coarse lattice scores every coarseStride-th endpoint.
  Endpoints ec;
  const size_t cs = size_t(std::max(1, opt.coarseStride));
  for (size_t b = 0; b < e.x.size(); b += cs) ec.x.push_back(e.x[b]), ec.y.push_back(e.y[b]);
  // Coarse: on the max-filtered table (an upper bound of every pose within half a step); the best few
  // separate candidates are refined and the best refined one kept.
  std::vector<CorrelativeMatch> top;
  if (opt.branchAndBound) {
    branchAndBound(ec, centre, half, step, opt.angularWindow, aStep, sT, sR, top);
  } else {
    grid(ec, centre, half, step, opt.angularWindow, aStep, nullptr, &centre, sT, sR,
         step > 1 ? &pooled(step / 2) : nullptr, &top);
  }
  if (top.empty()) {
    CorrelativeMatch none;
    none.score = -1;
    none.beams = int(e.x.size());
    return none;
  }
  // The refined candidates compete by their ray-aware score (rayScore) times the prior's weight; a refinement
  // whose table score (an upper bound of that) cannot beat the best so far is cut short.
  const auto weighted = [&](const Pose2& p) {
    const double dr = wrapAngle(p.yaw - centre.yaw), d2 = std::pow(p.x - centre.x, 2) + std::pow(p.y - centre.y, 2);
    return rayScore(e, p) * std::exp(-0.5 * d2 / (sT * sT)) * std::exp(-0.5 * dr * dr / (sR * sR));
  };
  CorrelativeMatch m;
  double best = -1;
  for (const CorrelativeMatch& c : top) {
    // Fine: one cell and a quarter of the coarse heading step around the candidate.
    const double fStep = std::max(0.0044, aStep / 4);
    const CorrelativeMatch f =
        grid(e, c.pose, step, 1, aStep, fStep, nullptr, &centre, sT, sR, nullptr, nullptr, best);
    if (!(f.score > best)) continue;
    // The table's best pose and its 26 neighbours (a cell, a fine heading step) by the ray-aware score (CARMEN
    // Orebro, a search every step: 0.054 m ATE at the table's best pose alone, 0.051 m with its neighbours).
    for (int a = -1; a <= 1; ++a)
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
          const Pose2 p{f.pose.x + i * res_, f.pose.y + j * res_, wrapAngle(f.pose.yaw + a * fStep)};
          const double w = weighted(p);
          if (w > best) best = w, m = f, m.pose = p;
        }
  }
  const CorrelativeMatch f = grid(e, m.pose, 1, 1, aStep / 4, std::max(0.0022, aStep / 16), nullptr, &centre, sT, sR);
  if (f.score >= m.score && weighted(f.pose) >= best) m = f;
  m.score = rayScore(e, m.pose);  // the match itself, without the prior
  m.beams = int(e.x.size());
  return m;
}

CorrelativeMatch CorrelativeMatcher::global(const Scan& scan, double linearStep, double angularStep,
                                            int maxBeams) const {
  const std::vector<CorrelativeMatch> best = globalCandidates(scan, 1, linearStep, angularStep, maxBeams);
  return best.empty() ? CorrelativeMatch{} : best.front();
}

std::vector<CorrelativeMatch> CorrelativeMatcher::globalCandidates(const Scan& scan, size_t n, double linearStep,
                                                                   double angularStep, int maxBeams) const {
  const Endpoints e = endpoints(scan, maxBeams);
  // The lattice centred on the map's centre, covering it whole.
  const double oc = std::cos(origin_.yaw), os = std::sin(origin_.yaw);
  const double gx = 0.5 * w_ * res_, gy = 0.5 * h_ * res_;
  const Pose2 centre{origin_.x + oc * gx - os * gy, origin_.y + os * gx + oc * gy, 0.0};
  const int half = (std::max(w_, h_) + 1) / 2;
  const int step = std::max(1, int(std::round(linearStep / res_)));
  std::vector<CorrelativeMatch> top;
  // Each lattice point scored on the table max-filtered over its cell (an upper bound of every translation it
  // stands for, as the recovery search's coarse lattice), so that a start between lattice points is not lost;
  // the refinement then scores exactly.
  grid(e, centre, half, step, kPi - 1e-9, angularStep, &free_, nullptr, 1, 1, &pooled(step / 2), &top, -1,
       std::max<size_t>(n, 1));
  CorrelativeSearchOptions o;
  o.linearWindow = linearStep;
  o.angularWindow = angularStep;
  o.maxBeams = maxBeams;
  for (CorrelativeMatch& m : top) {
    const CorrelativeMatch f = search(scan, m.pose, o);
    if (f.beams > 0) m = f;
  }
  std::stable_sort(top.begin(), top.end(),
                   [](const CorrelativeMatch& a, const CorrelativeMatch& b) { return a.score > b.score; });
  return top;
}

}  // namespace amr::localization
