#pragma once
// Benchmark harness: runs planners on queries with seeds and budgets, measures every run the same way
// (time, solved, length, clearance, segments, collision-free), summarises, and writes an OMPL benchmark
// log (ompl_benchmark_statistics / Planner Arena) that may hold several planners and seeds.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "amr/planning/planner.hpp"

namespace amr::planning {

struct BenchQuery {
  int id = 0;
  Point start, goal;         ///< grid coordinates
  double optimal = NAN;      ///< known optimum (m), NaN when unknown
};

struct BenchRun {
  std::string planner;
  uint64_t seed = 0;
  int query = 0;
  bool solved = false, correct = false;
  double timeMs = 0, length = NAN, clearance = NAN, optimal = NAN, smoothLength = NAN, smoothMs = 0;
  size_t segments = 0;
};

/// One solve of `q` with `opt`, measured; `smooth` also shortcuts the path (timed separately).
/// Start or goal not free in C-space: not solved, time 0.
BenchRun runBenchQuery(const CSpace& cs, Planner& planner, const std::string& plannerName, const BenchQuery& q,
                       const SolveOptions& opt, bool smooth);

/// Success rate, mean/median time of the solved runs, median length, collision-free count.
nlohmann::json summarizeRuns(const std::vector<BenchRun>& runs);

struct BenchExperiment {
  std::string name;          ///< experiment name
  std::string setup;         ///< free text (map, robot radius, validity rule)
  double timeLimitS = 0;
  double totalS = 0;
  std::vector<BenchRun> runs;                 ///< any number of planners and seeds
  std::map<std::string, double> setupMs;      ///< per planner
};

/// OMPL benchmark log (format of ompl::tools::Benchmark::saveResultsToStream), one block per planner in order
/// of first appearance, runs with properties time, solved, length, clearance, segments, correct, seed, query.
void writeOmplLog(const std::filesystem::path& file, const BenchExperiment& e);

}  // namespace amr::planning
