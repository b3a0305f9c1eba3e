// Probabilistic roadmap (L. Kavraki, P. Svestka, J.-C. Latombe, M. Overmars, "Probabilistic roadmaps for
// path planning in high-dimensional configuration spaces", IEEE Trans. RA 12(4), 1996): learning phase of
// uniform samples of C_free, each connected to its k nearest nodes (k-d tree) by collision-checked straight
// local paths; the learning stops at a maximum number of nodes or when the roadmap has few enough
// components (union-find). A query joins start and goal to their nearest visible nodes and searches the
// roadmap (A*, Euclidean heuristic); when they end up in different components the roadmap is enhanced
// with more samples and the query retried. The roadmap can be saved and reused across runs.
#include "amr/planning/prm.hpp"

#include <algorithm>
#include <fstream>
#include <numeric>

#include "amr/core/atomic_file.hpp"
#include "amr/core/error.hpp"
#include "amr/core/graph_search.hpp"
#include "sampling.hpp"

namespace amr::planning {

namespace {

using detail::BudgetClock;
using detail::FreeSampler;
using detail::PointIndex;

uint64_t freeHash(const CSpace& cs) {  // FNV-1a over the C-space free mask
  uint64_t h = 1469598103934665603ull;
  for (uint8_t v : cs.freeMask) h = (h ^ v) * 1099511628211ull;
  return h;
}

class Prm : public PrmPlanner {
 public:
  explicit Prm(const PrmOptions& o) : o_(o) {}
  std::string name() const override { return "prm"; }
  void setup(const CSpace& cs) override {
    cs_ = &cs;
    sampler_ = std::make_unique<FreeSampler>(cs);
    clear();
  }
  size_t roadmapNodes() const override { return pts_.size(); }
  void clearRoadmap() override { clear(); }

  using Planner::solve;
  Plan solve(const Query& q, const SolveOptions& opt) override {
    const auto t0 = std::chrono::steady_clock::now();
    Plan plan;
    Random rng(opt.seed + 0x9e3779b97f4a7c15ull * (1 + pts_.size()));  // a reused roadmap grows differently
    BudgetClock clock(opt);
    size_t learned = 0;
    if (pts_.size() == 0) learned += learn(rng, clock, o_.nodes, true);
    size_t enhanced = 0;
    for (;;) {
      if (tryQuery(q, plan)) break;
      if (pts_.size() >= o_.maxNodes || clock.exhausted(pts_.size()) ||
          (opt.maxIterations && pts_.size() >= opt.maxIterations)) {
        plan.reason = "start and goal are not connected by the roadmap of " + std::to_string(pts_.size()) + " nodes";
        break;
      }
      enhanced += learn(rng, clock, std::min(o_.maxNodes, pts_.size() + 200), false);
    }
    plan.stats = {{"roadmap_nodes", pts_.size()}, {"roadmap_edges", edges_.size()}, {"learned_nodes", learned},
                  {"enhanced_nodes", enhanced}, {"components", components()}, {"seed", opt.seed}};
    plan.timeMs = msSince(t0);
    return plan;
  }
  void describe(Plan& plan) const override {
    for (const auto& [i, j] : edges_) plan.tree.push_back({pts_[size_t(i)], pts_[size_t(j)]});
  }

  void saveRoadmap(const std::filesystem::path& file) const override {
    nlohmann::json j;
    j["format"] = "amr-prm-roadmap";
    j["version"] = 1;
    j["cspace"] = identity();
    nlohmann::json nodes = nlohmann::json::array(), edges = nlohmann::json::array();
    for (const auto& p : pts_.points()) nodes.push_back({p.x, p.y});
    for (const auto& [a, b] : edges_) edges.push_back({a, b});
    j["nodes"] = nodes;
    j["edges"] = edges;
    writeFileAtomically(file, j.dump() + "\n");
  }
  void loadRoadmap(const std::filesystem::path& file) override {
    std::ifstream in(file);
    if (!in) throwBadInput(file.string(), "cannot read the roadmap");
    nlohmann::json j;
    try {
      in >> j;
    } catch (const std::exception& e) {
      throwBadInput(file.string(), std::string("not a roadmap (JSON: ") + e.what() + ")");
    }
    if (j.value("format", "") != "amr-prm-roadmap") throwBadInput(file.string(), "not an amr-prm-roadmap file");
    const nlohmann::json want = identity();
    if (j["cspace"] != want)
      throwBadInput(file.string(), "roadmap was built for another map or robot (cspace " + j["cspace"].dump() +
                                       ", this map " + want.dump() + ")");
    clear();
    try {
      for (const auto& n : j.at("nodes")) addNode({n.at(0).get<double>(), n.at(1).get<double>()});
      for (const auto& e : j.at("edges")) {
        const int a = e.at(0).get<int>(), b = e.at(1).get<int>();
        if (a < 0 || b < 0 || size_t(a) >= pts_.size() || size_t(b) >= pts_.size())
          throwBadInput(file.string(), "edge to a missing node");
        addEdge(a, b);
      }
    } catch (const nlohmann::json::exception& e) {
      throwBadInput(file.string(), std::string("malformed roadmap: ") + e.what());
    }
  }

 private:
  nlohmann::json identity() const {
    const CSpace& cs = *cs_;
    return {{"width", cs.width},
            {"height", cs.height},
            {"resolution", cs.resolution},
            {"origin", {cs.map.origin().x, cs.map.origin().y, cs.map.origin().yaw}},
            {"robot_radius", cs.robotRadius},
            {"free_hash", std::to_string(freeHash(cs))}};
  }
  void clear() {
    pts_.clear();
    adj_.clear();
    edges_.clear();
    uf_.clear();
  }
  int find(int v) {
    while (uf_[size_t(v)] != v) v = uf_[size_t(v)] = uf_[size_t(uf_[size_t(v)])];
    return v;
  }
  size_t components() {
    size_t n = 0;
    for (size_t i = 0; i < uf_.size(); ++i) n += find(int(i)) == int(i);
    return n;
  }
  int addNode(const Point& p) {
    const int v = pts_.add(p);
    adj_.emplace_back();
    uf_.push_back(v);
    return v;
  }
  void addEdge(int a, int b) {
    const double w = dist(pts_[size_t(a)], pts_[size_t(b)]);
    adj_[size_t(a)].push_back({b, w});
    adj_[size_t(b)].push_back({a, w});
    edges_.push_back({a, b});
    uf_[size_t(find(a))] = find(b);
  }
  /// Adds samples until `target` nodes (or the component threshold when `mayStopEarly`). Returns how many.
  size_t learn(Random& rng, const BudgetClock& clock, size_t target, bool mayStopEarly) {
    size_t added = 0;
    while (pts_.size() < target && !clock.exhausted(pts_.size() + 1)) {
      const Point p = sampler_->sample(rng);
      std::vector<int> nb = pts_.knn(p, o_.k);
      const int v = addNode(p);
      ++added;
      for (int u : nb)
        if (find(u) != find(v) || adj_[size_t(v)].size() < o_.k / 2)  // skip redundant edges within a component
          if (cs_->segmentFreeFast(pts_[size_t(u)], p)) addEdge(u, v);
      if (mayStopEarly && pts_.size() % 50 == 0 && components() <= o_.components) break;
    }
    return added;
  }
  /// Visible roadmap nodes among the k nearest of `p`.
  std::vector<int> attach(const Point& p) const {
    std::vector<int> out;
    for (int u : pts_.knn(p, o_.k))
      if (cs_->segmentFreeFast(p, pts_[size_t(u)])) out.push_back(u);
    return out;
  }
  bool tryQuery(const Query& q, Plan& plan) {
    if (cs_->segmentFreeFast(q.start, q.goal)) {
      plan.found = true;
      plan.waypoints = {q.start, q.goal};
      return true;
    }
    const std::vector<int> as = attach(q.start), ag = attach(q.goal);
    bool common = false;
    for (int a : as)
      for (int g : ag) common = common || find(a) == find(g);
    if (!common) return false;
    const int N = int(pts_.size()), S = N, G = N + 1;
    auto pos = [&](int v) { return v == S ? q.start : v == G ? q.goal : pts_[size_t(v)]; };
    std::vector<char> toGoal(size_t(N), 0);
    for (int g : ag) toGoal[size_t(g)] = 1;
    const SearchResult r = graphSearch(
        size_t(N) + 2, {{S, 0.0}},
        [&](int u, auto&& relax) {
          if (u == S) {
            for (int a : as) relax(a, dist(q.start, pts_[size_t(a)]), -1);
            return;
          }
          for (const auto& [v, w] : adj_[size_t(u)]) relax(v, w, -1);
          if (toGoal[size_t(u)]) relax(G, dist(pts_[size_t(u)], q.goal), -1);
        },
        [&](int v) { return dist(pos(v), q.goal); }, [G](int v) { return v == G; });
    if (!r.found()) return false;
    plan.found = true;
    plan.waypoints.clear();
    for (int v : r.pathTo(G)) plan.waypoints.push_back(pos(v));
    return true;
  }

  PrmOptions o_;
  const CSpace* cs_ = nullptr;
  std::unique_ptr<FreeSampler> sampler_;
  PointIndex pts_;
  std::vector<std::vector<std::pair<int, double>>> adj_;
  std::vector<std::pair<int, int>> edges_;
  std::vector<int> uf_;
};

}  // namespace

std::unique_ptr<PrmPlanner> makePrmPlanner(const PrmOptions& opt) { return std::make_unique<Prm>(opt); }

}  // namespace amr::planning
