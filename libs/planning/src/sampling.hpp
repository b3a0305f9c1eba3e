#pragma once
// Shared pieces of the sampling planners: uniform samples of C_free (a free cell drawn uniformly, then a
// uniform point in it: uniform over the free area) and a 2-d k-d tree of points (nanoflann's dynamic index).
#include <memory>
#include <vector>

#include <nanoflann.hpp>

#include "amr/core/random.hpp"
#include "amr/planning/planner.hpp"

namespace amr::planning::detail {

class FreeSampler {
 public:
  explicit FreeSampler(const CSpace& cs) : cs_(cs) {
    for (size_t i = 0; i < cs.freeMask.size(); ++i)
      if (cs.freeMask[i]) free_.push_back(int32_t(i));
  }
  bool empty() const { return free_.empty(); }
  Point sample(Random& rng) const {
    const int32_t i = free_[size_t(rng.below(free_.size()))];
    const double u = rng.uniform(), v = rng.uniform();
    return {double(i % cs_.width) + u, double(i / cs_.width) + v};
  }

 private:
  const CSpace& cs_;
  std::vector<int32_t> free_;
};

/// Points added one by one; nearest and k nearest queries.
class PointIndex {
 public:
  PointIndex() : index_(std::make_unique<Index>(2, *this, nanoflann::KDTreeSingleIndexAdaptorParams(10))) {}
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;
  int add(const Point& p) {
    pts_.push_back(p);
    index_->addPoints(pts_.size() - 1, pts_.size() - 1);
    return int(pts_.size() - 1);
  }
  void clear() {
    pts_.clear();
    index_ = std::make_unique<Index>(2, *this, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }
  size_t size() const { return pts_.size(); }
  const Point& operator[](size_t i) const { return pts_[i]; }
  const std::vector<Point>& points() const { return pts_; }
  int nearest(const Point& p) const {
    size_t id = 0;
    double d2 = 0;
    nanoflann::KNNResultSet<double> rs(1);
    rs.init(&id, &d2);
    const double q[2] = {p.x, p.y};
    index_->findNeighbors(rs, q, nanoflann::SearchParams());
    return int(id);
  }
  /// Up to k nearest, closest first.
  std::vector<int> knn(const Point& p, size_t k) const {
    k = std::min(k, pts_.size());
    std::vector<size_t> ids(k);
    std::vector<double> d2(k);
    nanoflann::KNNResultSet<double> rs(k);
    rs.init(ids.data(), d2.data());
    const double q[2] = {p.x, p.y};
    index_->findNeighbors(rs, q, nanoflann::SearchParams());
    std::vector<int> out;
    for (size_t i = 0; i < rs.size(); ++i) out.push_back(int(ids[i]));
    return out;
  }
  // nanoflann dataset interface
  size_t kdtree_get_point_count() const { return pts_.size(); }
  double kdtree_get_pt(size_t i, size_t d) const { return d == 0 ? pts_[i].x : pts_[i].y; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }

 private:
  using Index = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, PointIndex>,
                                                           PointIndex, 2>;
  std::vector<Point> pts_;
  std::unique_ptr<Index> index_;
};

/// Iterations when the caller gives no budget (an unsolvable query must end).
constexpr size_t kDefaultIterations = 100000;

/// Base of the tree planners: keeps the C-space and a sampler of C_free; `budget` fills the default.
class SamplingPlanner : public Planner {
 public:
  void setup(const CSpace& cs) override {
    cs_ = &cs;
    sampler_ = std::make_unique<FreeSampler>(cs);
  }

 protected:
  static SolveOptions budget(const SolveOptions& given) {
    SolveOptions opt = given;
    if (!opt.maxIterations && !(opt.maxTimeMs > 0)) opt.maxIterations = kDefaultIterations;
    return opt;
  }
  const CSpace* cs_ = nullptr;
  std::unique_ptr<FreeSampler> sampler_;
};

/// Stops at the first of the budget's limits.
struct BudgetClock {
  explicit BudgetClock(const SolveOptions& o) : opt(o), t0(std::chrono::steady_clock::now()) {}
  bool exhausted(size_t iterations) const {
    if (opt.maxIterations && iterations >= opt.maxIterations) return true;
    return opt.maxTimeMs > 0 && (iterations & 63) == 0 && msSince(t0) > opt.maxTimeMs;
  }
  SolveOptions opt;
  std::chrono::steady_clock::time_point t0;
};

}  // namespace amr::planning::detail
