// Benchmark harness and OMPL benchmark log writer (log format: I. Sucan, M. Moll, L. Kavraki, "The Open
// Motion Planning Library", IEEE RAM 19(4), 2012, and M. Moll, I. Sucan, L. Kavraki, "Benchmarking motion
// planning algorithms", IEEE RAM 22(3), 2015).
#include "amr/planning/benchmark.hpp"

#include <unistd.h>

#include <algorithm>
#include <sstream>

#include "amr/core/atomic_file.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/version.hpp"
#include "amr/planning/shortcut.hpp"

namespace amr::planning {

BenchRun runBenchQuery(const CSpace& cs, Planner& planner, const std::string& plannerName, const BenchQuery& q,
                       const SolveOptions& opt, bool smooth) {
  BenchRun r;
  r.planner = plannerName;
  r.seed = opt.seed;
  r.query = q.id;
  r.optimal = q.optimal;
  if (!cs.pointFree(q.start) || !cs.pointFree(q.goal)) return r;
  const auto t0 = std::chrono::steady_clock::now();
  const Plan plan = planner.solve({q.start, q.goal}, opt);
  r.timeMs = msSince(t0);
  r.solved = plan.found;
  if (!plan.found) return r;
  r.length = pathLength(plan.waypoints) * cs.resolution;
  r.clearance = minClearance(cs, plan.waypoints) * cs.resolution;
  r.segments = plan.waypoints.size() - 1;
  r.correct = firstCollision(cs, plan.waypoints) < 0 && dist(plan.waypoints.front(), q.start) < 1e-9 &&
              dist(plan.waypoints.back(), q.goal) < 1e-9;
  if (smooth) {
    const auto t1 = std::chrono::steady_clock::now();
    r.smoothLength = pathLength(shortcutPath(cs, plan.waypoints, opt.seed)) * cs.resolution;
    r.smoothMs = msSince(t1);
  }
  return r;
}

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

nlohmann::json summarizeRuns(const std::vector<BenchRun>& runs) {
  std::vector<double> t, len, ratio, slen;
  size_t solved = 0, correct = 0;
  double maxAbsErr = 0;
  for (const auto& r : runs) {
    if (!r.solved) continue;
    ++solved;
    correct += r.correct;
    t.push_back(r.timeMs);
    len.push_back(r.length);
    if (r.optimal > 0) ratio.push_back(r.length / r.optimal), maxAbsErr = std::max(maxAbsErr, std::abs(r.length - r.optimal));
    if (std::isfinite(r.smoothLength)) slen.push_back(r.smoothLength);
  }
  double sumT = 0;
  for (double x : t) sumT += x;
  nlohmann::json j = {{"runs", runs.size()},
                      {"solved", solved},
                      {"success_rate", runs.empty() ? 0.0 : double(solved) / double(runs.size())},
                      {"collision_free", correct},
                      {"mean_time_ms", t.empty() ? NAN : sumT / double(t.size())},
                      {"median_time_ms", median(t)},
                      {"median_length", median(len)}};
  if (!ratio.empty()) {
    j["median_ratio"] = median(ratio);
    j["max_ratio"] = *std::max_element(ratio.begin(), ratio.end());
    j["max_abs_length_error"] = maxAbsErr;
  }
  if (!slen.empty()) j["median_smoothed_length"] = median(slen);
  return j;
}

namespace {
std::string hostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "UNKNOWN";
  return buf;
}
std::string num(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}
}  // namespace

void writeOmplLog(const std::filesystem::path& file, const BenchExperiment& e) {
  std::vector<std::string> planners;
  for (const auto& r : e.runs)
    if (std::find(planners.begin(), planners.end(), r.planner) == planners.end()) planners.push_back(r.planner);
  size_t maxRuns = 0;
  for (const auto& p : planners)
    maxRuns = std::max(maxRuns, size_t(std::count_if(e.runs.begin(), e.runs.end(), [&](const BenchRun& r) { return r.planner == p; })));
  std::ostringstream o;
  o << "amr version " << version() << "\n";
  o << "Experiment " << e.name << "\n";
  o << "0 experiment properties\n";
  o << "Running on " << hostName() << "\n";
  o << "Starting at " << isoTimeNow() << "\n";
  o << "<<<|\n" << e.setup << "\n|>>>\n";
  o << "<<<|\n|>>>\n";
  o << "0 is the random seed\n";
  o << e.timeLimitS << " seconds per run\n";
  o << "0 MB per run\n";
  o << maxRuns << " runs per planner\n";
  o << e.totalS << " seconds spent to collect the data\n";
  o << "0 enum type\n";
  o << planners.size() << " planners\n";
  for (const auto& p : planners) {
    o << p << "\n";
    o << "1 common properties\n";
    const auto it = e.setupMs.find(p);
    o << "setup time REAL = " << (it != e.setupMs.end() ? it->second / 1000.0 : 0.0) << "\n";
    o << "9 properties for each run\n";
    o << "time REAL\nsolved BOOLEAN\nsolution length REAL\nsolution clearance REAL\nsolution segments INTEGER\n"
         "correct solution BOOLEAN\noptimal length REAL\nseed INTEGER\nquery INTEGER\n";
    std::vector<const BenchRun*> rs;
    for (const auto& r : e.runs)
      if (r.planner == p) rs.push_back(&r);
    o << rs.size() << " runs\n";
    for (const BenchRun* r : rs) {
      o << num(r->timeMs / 1000.0) << "; " << (r->solved ? 1 : 0) << "; ";
      if (r->solved)
        o << num(r->length) << "; " << num(r->clearance) << "; " << r->segments << "; " << (r->correct ? 1 : 0) << "; ";
      else
        o << "; ; ; ; ";
      o << num(r->optimal) << "; " << r->seed << "; " << r->query << "; \n";
    }
    o << ".\n";
  }
  writeFileAtomically(file, o.str());
}

}  // namespace amr::planning
