// amr-plan: from map images to plans (A*, GVD retraction, trapezoidal and quadtree cell decompositions),
// and the Moving AI scenario benchmark (results.csv, summary.json, OMPL benchmark log).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>

#include "amr/core/app.hpp"
#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr/core/progress.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/version.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/planning/movingai.hpp"
#include "amr/planning/plan_output.hpp"
#include "amr/planning/planner.hpp"
#include "amr/planning/trapezoidal_decomposition.hpp"

namespace fs = std::filesystem;
using namespace amr;
using namespace amr::planning;

namespace {

// Largest map we plan on (cells). Planning needs ~40 bytes per cell (C-space, EDT, search arrays).
constexpr double kDefaultMaxCells = 64e6;

struct Common {
  std::string method = "astar";
  double robotRadius = 0;
  std::string unknown = "occupied";
  double minCell = 0;
  double polyResolution = 0.05;
  double maxCells = kDefaultMaxCells;
  std::string outDir = "plan_out";
};

struct LoadedMap {
  maps::OccupancyGrid grid;
  std::unique_ptr<PolygonWorld> polygons;
};

LoadedMap loadAnyMap(const fs::path& file, const Common& opt) {
  LoadedMap m;
  if (!fs::exists(file)) throwBadInput(file.string(), "map file does not exist");
  if (file.extension() == ".poly") {
    m.polygons = std::make_unique<PolygonWorld>(readPolygonFile(file));
    if (!(opt.polyResolution > 0)) throw BadInput("--resolution must be > 0");
    const double cells = (m.polygons->xmax - m.polygons->xmin) * (m.polygons->ymax - m.polygons->ymin) /
                         (opt.polyResolution * opt.polyResolution);
    if (cells > opt.maxCells)
      throwBadInput(file.string(), "rasterizing at --resolution gives more than --max-cells cells");
    m.grid = rasterize(*m.polygons, opt.polyResolution);
  } else {
    m.grid = maps::loadMap(file);
  }
  if (m.grid.empty()) throwBadInput(file.string(), "map is empty");
  if (double(m.grid.size()) > opt.maxCells) {
    std::ostringstream ss;
    ss << "map has " << m.grid.width() << " x " << m.grid.height() << " = " << m.grid.size()
       << " cells, more than --max-cells " << size_t(opt.maxCells) << " (planning needs ~40 bytes per cell)";
    throwBadInput(file.string(), ss.str());
  }
  if (m.grid.counts().free == 0 && opt.unknown != "free") throwBadInput(file.string(), "map has no free cell");
  return m;
}

std::unique_ptr<Planner> makeFor(const Common& opt, const LoadedMap& m) {
  if (opt.method == "trapezoid" && m.polygons && opt.robotRadius == 0) return makeTrapezoidPlanner(m.polygons.get());
  PlannerOptions po;
  po.minCellMetres = opt.minCell;
  return makePlanner(opt.method, po);
}

void checkQueryPoint(const CSpace& cs, const Point& world, const std::string& what) {
  const Point g = cs.toGrid(world);
  const int c = int(std::floor(g.x)), r = int(std::floor(g.y));
  std::ostringstream pt;
  pt << "(" << world.x << ", " << world.y << ")";
  if (!cs.inside(c, r)) throw BadInput(what + " " + pt.str() + " is outside the map");
  if (!cs.isFree(c, r))
    throw BadInput(what + " " + pt.str() + " is in collision in C-space (robot radius " +
                   formatNumber(cs.robotRadius) + " m" + (cs.map.isUnknown(c, r) ? ", unknown cell" : "") + ")");
}

/// Runs `body` and records an escaping error in the run log with its exit code.
int logged(RunLog& log, const std::function<int()>& body) {
  try {
    return body();
  } catch (const BadInput& e) {
    log.fail(e.what(), kExitBadInput);
    throw;
  } catch (const NoSolution& e) {
    log.fail(e.what(), kExitNoSolution);
    throw;
  } catch (const std::exception& e) {
    log.fail(e.what(), kExitInternal);
    throw;
  }
}

void validateCommon(const Common& opt) {
  const auto names = plannerNames();
  if (std::find(names.begin(), names.end(), opt.method) == names.end()) makePlanner(opt.method);  // throws
  if (opt.unknown != "free" && opt.unknown != "occupied") throw BadInput("--unknown must be 'free' or 'occupied'");
  if (!(opt.robotRadius >= 0)) throw BadInput("--robot-radius must be >= 0");
  if (!(opt.minCell >= 0)) throw BadInput("--min-cell must be >= 0");
}

int runPlan(int argc, char** argv, const Common& opt, const std::string& mapFile, const std::string& startText,
            const std::string& goalText) {
  validateCommon(opt);
  if (mapFile.empty()) throw BadInput("--map is required (or use the 'bench' subcommand)");
  if (startText.empty() || goalText.empty()) throw BadInput("--start and --goal are required");
  const auto s = app::parseNumbers(startText, 2, "--start");
  const auto g = app::parseNumbers(goalText, 2, "--goal");
  RunLog log("amr-plan", argc, argv, opt.outDir);
  return logged(log, [&] {
    log.config() = {{"map", mapFile},          {"method", opt.method},   {"start", s},
                    {"goal", g},               {"robot_radius", opt.robotRadius}, {"unknown", opt.unknown},
                    {"min_cell", opt.minCell}, {"max_cells", opt.maxCells}};
    log.addInput(mapFile);
    if (s == g) throw BadInput("--start and --goal are the same point (" + startText + ")");
    LoadedMap m = loadAnyMap(mapFile, opt);
    const CSpace cs = buildCSpace(m.grid, opt.robotRadius, opt.unknown == "free");
    checkQueryPoint(cs, {s[0], s[1]}, "--start");
    checkQueryPoint(cs, {g[0], g[1]}, "--goal");
    const Query q{cs.toGrid({s[0], s[1]}), cs.toGrid({g[0], g[1]})};
    auto planner = makeFor(opt, m);
    const auto t0 = std::chrono::steady_clock::now();
    planner->setup(cs);
    const double setupMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    Plan plan = planner->solve(q);
    nlohmann::json setup = planner->setupStats();
    for (auto it = setup.begin(); it != setup.end(); ++it) plan.stats[it.key()] = it.value();
    plan.stats["setup_ms"] = setupMs;
    nlohmann::json j = planToJson(cs, plan, opt.method);
    j["time_ms"] = setupMs + plan.timeMs;
    j["query_ms"] = plan.timeMs;
    writeFileAtomically(log.path("plan.json"), j.dump(2) + "\n");
    log.addOutput("plan.json");
    writePlanCsv(cs, plan, log.path("plan.csv"));
    log.addOutput("plan.csv");
    planner->describe(plan);
    drawPlan(cs, plan, q, log.path("plan.png"));
    log.addOutput("plan.png");
    log.metrics() = {{"found", plan.found},          {"length", j["length"]},   {"min_clearance", j["min_clearance"]},
                     {"time_ms", j["time_ms"]},       {"setup_ms", setupMs},     {"query_ms", plan.timeMs},
                     {"waypoints", plan.waypoints.size()}, {"stats", plan.stats}};
    if (!plan.found) throw NoSolution("no path: " + plan.reason);
    const int bad = firstCollision(cs, plan.waypoints);
    if (bad >= 0) throw std::runtime_error("internal: segment " + std::to_string(bad) + " of the path is in collision");
    std::cout << "found path of " << j["length"].get<double>() << " m (" << plan.waypoints.size() << " waypoints) in "
              << j["time_ms"].get<double>() << " ms -> " << opt.outDir << "\n";
    log.finish(kExitOk);
    return kExitOk;
  });
}

std::string hostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "UNKNOWN";
  return buf;
}

int runBench(int argc, char** argv, const Common& opt, const std::string& scenFile, const std::string& mapOverride) {
  validateCommon(opt);
  if (scenFile.empty()) throw BadInput("bench: --scen is required");
  RunLog log("amr-plan bench", argc, argv, opt.outDir);
  return logged(log, [&] {
    log.config() = {{"scen", scenFile}, {"method", opt.method}, {"map", mapOverride},
                    {"robot_radius", opt.robotRadius}, {"min_cell", opt.minCell}};
    log.addInput(scenFile);
    const auto problems = readScen(scenFile);
    // Maps, loaded once each.
    struct MapEntry {
      LoadedMap m;
      CSpace cs;
      std::unique_ptr<Planner> planner;
      double setupMs = 0;
    };
    std::map<std::string, MapEntry> maps;
    auto mapPath = [&](const ScenProblem& p) {
      if (!mapOverride.empty()) return fs::path(mapOverride);
      return fs::path(scenFile).parent_path() / p.map;
    };
    for (const auto& p : problems) {
      const fs::path mp = mapPath(p);
      if (maps.count(mp.string())) continue;
      if (!fs::exists(mp))
        throwBadInput(scenFile, long(p.id + 2), "names map '" + p.map + "' but " + mp.string() + " does not exist");
      MapEntry e;
      e.m = loadAnyMap(mp, opt);
      if (e.m.grid.width() != p.mapWidth || e.m.grid.height() != p.mapHeight)
        throwBadInput(scenFile, long(p.id + 2), "map size " + std::to_string(p.mapWidth) + "x" +
                                                    std::to_string(p.mapHeight) + " differs from " + mp.string());
      log.addInput(mp);
      e.cs = buildCSpace(e.m.grid, opt.robotRadius, opt.unknown == "free");
      maps.emplace(mp.string(), std::move(e));
    }
    for (auto& [name, e] : maps) {
      e.planner = makeFor(opt, e.m);
      const auto t0 = std::chrono::steady_clock::now();
      e.planner->setup(e.cs);
      e.setupMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    CsvWriter csv(log.path("results.csv"), {"id", "solved", "length", "optimal", "ratio", "time_ms"});
    struct Run {
      bool solved;
      double length, optimal, timeMs, clearance;
      size_t segments;
      bool correct;
    };
    std::vector<Run> runs;
    std::vector<double> ratios;
    double maxAbsErr = 0;
    size_t solved = 0, correct = 0;
    const auto tAll = std::chrono::steady_clock::now();
    Progress progress("bench " + opt.method, problems.size());
    for (const auto& p : problems) {
      MapEntry& e = maps.at(mapPath(p).string());
      const Point s = movingAiCellCentre(p.sx, p.sy, p.mapHeight), g = movingAiCellCentre(p.gx, p.gy, p.mapHeight);
      const Point sg = e.cs.toGrid(e.cs.toWorld(s)), gg = e.cs.toGrid(e.cs.toWorld(g));
      Run run{false, 0, p.optimal, 0, 0, 0, false};
      if (e.cs.pointFree(sg) && e.cs.pointFree(gg)) {
        Plan plan = e.planner->solve({sg, gg});
        run.solved = plan.found;
        run.timeMs = plan.timeMs;
        if (plan.found) {
          run.length = pathLength(plan.waypoints) * e.cs.resolution;
          run.clearance = minClearance(e.cs, plan.waypoints) * e.cs.resolution;
          run.segments = plan.waypoints.size() - 1;
          run.correct = firstCollision(e.cs, plan.waypoints) < 0;
        }
      }
      const double ratio = run.solved && p.optimal > 0 ? run.length / p.optimal : NAN;
      if (run.solved) {
        ++solved;
        correct += run.correct;
        if (std::isfinite(ratio)) ratios.push_back(ratio);
        maxAbsErr = std::max(maxAbsErr, std::abs(run.length - p.optimal));
      }
      csv.row({double(p.id), run.solved ? 1.0 : 0.0, run.solved ? run.length : NAN, p.optimal, ratio, run.timeMs});
      runs.push_back(run);
      progress.update(runs.size());
    }
    progress.finish();
    const double totalS = std::chrono::duration<double>(std::chrono::steady_clock::now() - tAll).count();
    csv.commit();
    log.addOutput("results.csv");
    std::sort(ratios.begin(), ratios.end());
    auto quant = [&](double q) {
      if (ratios.empty()) return double(NAN);
      const double pos = q * double(ratios.size() - 1);
      const size_t i = size_t(pos);
      const double f = pos - double(i);
      return i + 1 < ratios.size() ? ratios[i] * (1 - f) + ratios[i + 1] * f : ratios[i];
    };
    double sumT = 0;
    for (const auto& r : runs) sumT += r.timeMs;
    double setupMs = 0;
    for (const auto& [n, e] : maps) setupMs += e.setupMs;
    nlohmann::json summary = {{"method", opt.method},
                              {"scen", scenFile},
                              {"problems", problems.size()},
                              {"solved", solved},
                              {"collision_free", correct},
                              {"median_ratio", quant(0.5)},
                              {"max_ratio", ratios.empty() ? NAN : ratios.back()},
                              {"mean_ratio", ratios.empty() ? NAN : std::accumulate(ratios.begin(), ratios.end(), 0.0) / double(ratios.size())},
                              {"max_abs_length_error", maxAbsErr},
                              {"mean_query_ms", runs.empty() ? 0.0 : sumT / double(runs.size())},
                              {"setup_ms", setupMs},
                              {"robot_radius", opt.robotRadius}};
    writeFileAtomically(log.path("summary.json"), summary.dump(2) + "\n");
    log.addOutput("summary.json");
    // OMPL benchmark log (ompl_benchmark_statistics.py / Planner Arena), one planner, one run per problem.
    {
      std::ostringstream o;
      o << "amr version " << version() << "\n";
      o << "Experiment " << fs::path(scenFile).filename().string() << "\n";
      o << "0 experiment properties\n";
      o << "Running on " << hostName() << "\n";
      o << "Starting at " << isoTimeNow() << "\n";
      o << "<<<|\nMoving AI scenario " << scenFile << ", robot radius " << opt.robotRadius << " m\n|>>>\n";
      o << "<<<|\n|>>>\n";
      o << "0 is the random seed\n";
      o << "0 seconds per run\n";
      o << "0 MB per run\n";
      o << problems.size() << " runs per planner\n";
      o << totalS << " seconds spent to collect the data\n";
      o << "0 enum type\n";
      o << "1 planners\n";
      o << "amr_" << opt.method << "\n";
      o << "1 common properties\n";
      o << "setup time REAL = " << setupMs / 1000.0 << "\n";
      o << "7 properties for each run\n";
      o << "time REAL\nsolved BOOLEAN\nsolution length REAL\nsolution clearance REAL\nsolution segments INTEGER\n"
           "correct solution BOOLEAN\noptimal length REAL\n";
      o << runs.size() << " runs\n";
      for (const auto& r : runs) {
        o << r.timeMs / 1000.0 << "; " << (r.solved ? 1 : 0) << "; ";
        if (r.solved) o << r.length << "; " << r.clearance << "; " << r.segments << "; " << (r.correct ? 1 : 0) << "; ";
        else o << "; ; ; ; ";
        o << r.optimal << "; \n";
      }
      o << ".\n";
      writeFileAtomically(log.path("benchmark.log"), o.str());
      log.addOutput("benchmark.log");
    }
    log.metrics() = summary;
    std::cout << opt.method << ": solved " << solved << "/" << problems.size() << ", median ratio " << quant(0.5)
              << ", max |length - optimal| " << maxAbsErr << " -> " << opt.outDir << "\n";
    log.finish(kExitOk);
    return kExitOk;
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"amr-plan: plans a path for a disc robot on a map image (A*, GVD retraction, trapezoidal and "
               "quadtree decompositions); 'bench' runs Moving AI scenarios",
               "amr-plan"};
  app::setupApp(app);
  Common opt;
  std::string mapFile, start, goal;
  auto addCommon = [&](CLI::App& a) {
    a.add_option("--method", opt.method, "astar | retraction | retraction-exact | trapezoid | quadtree")
        ->capture_default_str();
    a.add_option("--robot-radius", opt.robotRadius, "disc robot radius (m)")->capture_default_str();
    a.add_option("--unknown", opt.unknown, "unknown cells are 'occupied' or 'free'")->capture_default_str();
    a.add_option("--min-cell", opt.minCell, "quadtree: smallest cell size (m); 0 = one grid cell")->capture_default_str();
    a.add_option("--resolution", opt.polyResolution, "cell size (m) when rasterizing a .poly polygon file")
        ->capture_default_str();
    a.add_option("--max-cells", opt.maxCells, "refuse maps with more cells than this")->capture_default_str();
    a.add_option("-o,--output", opt.outDir, "output directory")->capture_default_str();
  };
  app.add_option("--map", mapFile, "map: image (.png/.pgm), ROS .yaml, MRPT .gridmap(.gz), Moving AI .map, .poly");
  app.add_option("--start", start, "start x,y (m)");
  app.add_option("--goal", goal, "goal x,y (m)");
  addCommon(app);
  CLI::App* bench = app.add_subcommand("bench", "run a Moving AI .scen (results.csv, summary.json, benchmark.log)");
  std::string scen, benchMap;
  bench->add_option("--scen", scen, "Moving AI scenario file")->required();
  bench->add_option("--map", benchMap, "map to use (default: the map named in the .scen, next to it)");
  addCommon(*bench);
  return app::guardedMain(app, argc, argv, [&] {
    if (bench->parsed()) return runBench(argc, argv, opt, scen, benchMap);
    return runPlan(argc, argv, opt, mapFile, start, goal);
  });
}
