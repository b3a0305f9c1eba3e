// Sampling planners against OMPL 1.5 on the same queries: amr prm / rrt / birrt vs OMPL's PRM, RRT and
// RRTConnect. 100 seeded random queries per map between free points of one connected component (A* on
// the grid decides), robot radius 0 on maps/ and 0.2 m on the ROS maps. Same validity rule for both: a
// state is valid when its C-space cell is free; OMPL checks motions by sampling every 0.5 cell
// (DiscreteMotionValidator), amr checks segments exactly (every cell the segment touches, strided by the
// C-space distance transform). Same step (range) 0.5 m for the trees, k = 10 neighbours for the roadmaps,
// goal bias 0.05 for RRT, every planner stops at its first solution (OMPL PRM with an infinite cost
// threshold), 5 s limit. Runs alternate planner by planner on each query so all see the same load; each
// PRM starts from an empty roadmap (OMPL's benchmark clears planners between runs too).
// Usage: bench_planning_sampling [OUT_DIR] [QUERIES_PER_MAP] [MAP_NAME]; writes OUT_DIR/benchmark.log (one OMPL log
// with all planners and maps) and prints a markdown table.
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <filesystem>
#include <iomanip>
#include <iostream>

#include "amr/core/random.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/planning/astar.hpp"
#include "amr/planning/benchmark.hpp"
#include "amr/planning/prm.hpp"
#include "ompl_runner.hpp"

namespace fs = std::filesystem;
using namespace amr;
using namespace amr::planning;
using bench::OmplRunner;

namespace {
constexpr double kStepM = bench::kOmplStepM, kTimeLimitS = 5.0;
}  // namespace

int main(int argc, char** argv) {
  const fs::path out = argc > 1 ? argv[1] : "bench_sampling_out";
  const int perMap = argc > 2 ? std::atoi(argv[2]) : 100;
  const std::string only = argc > 3 ? argv[3] : "";  // optional: run only the map of this name (e.g. maze)
  fs::create_directories(out);
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(1);
  const fs::path src(AMR_SOURCE_DIR);
  std::vector<std::pair<fs::path, double>> maps;
  for (const char* m : {"office", "polygons", "narrow_passage", "u_trap", "maze"})
    maps.push_back({src / "maps" / (std::string(m) + ".yaml"), 0.0});
  for (const char* m : {"warehouse", "depot", "tb3_sandbox"}) {
    const fs::path f = src / ".." / "shared/datasets/ros-occupancy-maps" / (std::string(m) + ".yaml");
    if (fs::exists(f)) maps.push_back({f, 0.2});
    else std::cerr << "skipping " << f << " (not found)\n";
  }
  const std::vector<std::string> names = {"amr_prm", "amr_rrt", "amr_birrt", "geometric_PRM", "geometric_RRT",
                                          "geometric_RRTConnect"};
  BenchExperiment ex;
  ex.name = "amr sampling planners vs OMPL";
  ex.setup = "100 random queries per map between free points of one component; valid = C-space cell free; "
             "OMPL motions every 0.5 cell, amr exact segment check";
  ex.timeLimitS = kTimeLimitS;
  const auto tAll = std::chrono::steady_clock::now();
  std::cout << "| map | radius (m) | planner | success | collision-free (exact rule) | median time (ms) | mean time (ms) | "
               "median length (m) |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [file, radius] : maps) {
    if (!only.empty() && file.stem().string() != only) continue;
    const CSpace cs = buildCSpace(maps::loadMap(file), radius, false);
    const std::vector<BenchQuery> qs = bench::randomQueries(cs, perMap, 2024);
    std::map<std::string, std::unique_ptr<Planner>> amrP;
    for (const char* m : {"prm", "rrt", "birrt"}) {
      amrP["amr_" + std::string(m)] = makePlanner(m, {{"step", kStepM}});
      amrP["amr_" + std::string(m)]->setup(cs);
    }
    std::map<std::string, std::unique_ptr<OmplRunner>> omplP;
    for (const char* m : {"geometric_PRM", "geometric_RRT", "geometric_RRTConnect"}) {
      omplP[m] = std::make_unique<OmplRunner>(cs);
      omplP[m]->use(m);
    }
    std::map<std::string, std::vector<BenchRun>> byPlanner;
    for (const auto& q : qs) {
      for (size_t k = 0; k < names.size(); ++k) {
        const std::string& n = names[(k + size_t(q.id)) % names.size()];  // rotate the order
        BenchRun r;
        if (n.rfind("amr_", 0) == 0) {
          if (auto* prm = dynamic_cast<PrmPlanner*>(amrP[n].get())) prm->clearRoadmap();
          SolveOptions so;
          so.seed = uint64_t(q.id) + 1;
          so.maxTimeMs = kTimeLimitS * 1000;
          r = runBenchQuery(cs, *amrP[n], n, q, so, false);
        } else {
          r = omplP[n]->run(n, q, kTimeLimitS);
        }
        r.query = q.id + 1000 * int(&file - &maps[0].first);
        byPlanner[n].push_back(r);
        ex.runs.push_back(r);
      }
    }
    for (const auto& n : names) {
      const nlohmann::json s = summarizeRuns(byPlanner[n]);
      std::cout << "| " << file.stem().string() << " | " << radius << " | " << n << " | " << s["solved"] << "/"
                << byPlanner[n].size() << " | " << s["collision_free"] << " | "
                << std::fixed << std::setprecision(2) << s["median_time_ms"].get<double>() << " | "
                << s["mean_time_ms"].get<double>() << " | " << s["median_length"].get<double>() << " |\n"
                << std::defaultfloat;
    }
    std::cout.flush();
  }
  ex.totalS = std::chrono::duration<double>(std::chrono::steady_clock::now() - tAll).count();
  writeOmplLog(out / "benchmark.log", ex);
  std::cout << "OMPL log: " << (out / "benchmark.log").string() << "\n";
  return 0;
}
