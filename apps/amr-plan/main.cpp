// amr-plan: from map images to plans (every planner of the registry in libs/planning), and the benchmark
// of Moving AI scenarios or query lists (results.csv, summary.json, OMPL benchmark log).
#include <algorithm>
#include <array>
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
#include "amr/planning/benchmark.hpp"
#include "amr/planning/bspline.hpp"
#include "amr/planning/movingai.hpp"
#include "amr/planning/plan_output.hpp"
#include "amr/planning/planner.hpp"
#include "amr/planning/prm.hpp"
#include "amr/planning/shortcut.hpp"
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
  std::map<std::string, double> params;  // planner parameters given on the command line
  std::string seedText = "1";
  uint64_t seed = 1;
  double maxTimeMs = 0;
  double maxIterations = 0;
  bool smooth = false;
  bool spline = false;
  std::string roadmap;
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
  if (double(m.grid.size()) <= opt.maxCells) keepFreedMemory(kHeapBytesPerCell * m.grid.size());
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

std::unique_ptr<Planner> makeFor(const std::string& method, const Common& opt, const LoadedMap& m) {
  if (method == "trapezoid" && m.polygons && opt.robotRadius == 0) return makeTrapezoidPlanner(m.polygons.get());
  return makePlanner(method, opt.params);
}

SolveOptions solveOptions(const Common& opt, uint64_t seed) {
  SolveOptions so;
  so.seed = seed;
  so.maxTimeMs = opt.maxTimeMs;
  so.maxIterations = size_t(opt.maxIterations);
  return so;
}

std::vector<std::string> splitMethods(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string m; std::getline(ss, m, ',');)
    if (!m.empty()) out.push_back(m);
  if (out.empty()) throw BadInput("--method is empty");
  return out;
}

void checkQueryPoint(const CSpace& cs, const Point& world, const std::string& what) {
  const Point g = cs.toGrid(world);
  const int c = int(std::floor(g.x)), r = int(std::floor(g.y));
  std::ostringstream pt;
  pt << "(" << world.x << ", " << world.y << ")";
  if (!cs.inside(c, r)) throw BadInput(what + " " + pt.str() + " is outside the map");
  if (!cs.pointFree(g))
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

void validateCommon(Common& opt) {
  for (const auto& m : splitMethods(opt.method)) makePlanner(m, opt.params);  // throws on a bad name or value
  if (opt.unknown != "free" && opt.unknown != "occupied") throw BadInput("--unknown must be 'free' or 'occupied'");
  if (!(opt.robotRadius >= 0)) throw BadInput("--robot-radius must be >= 0");
  size_t used = 0;
  try {
    if (opt.seedText.empty() || opt.seedText[0] == '-') throw std::invalid_argument("negative");
    opt.seed = std::stoull(opt.seedText, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != opt.seedText.size())
    throw BadInput("--seed: '" + opt.seedText + "' is not a non-negative integer");
  if (!(opt.maxTimeMs >= 0)) throw BadInput("--max-time must be >= 0");
  if (!(opt.maxIterations >= 0)) throw BadInput("--max-iterations must be >= 0");
}

int runPlan(int argc, char** argv, Common& opt, const std::string& mapFile, const std::string& startText,
            const std::string& goalText) {
  validateCommon(opt);
  if (mapFile.empty()) throw BadInput("--map is required (or use the 'bench' subcommand)");
  if (startText.empty() || goalText.empty()) throw BadInput("--start and --goal are required");
  // x,y or x,y,heading (rad; used by rrt-unicycle)
  auto pose = [](const std::string& text, const std::string& what) {
    const size_t n = size_t(std::count(text.begin(), text.end(), ',')) + 1;
    std::vector<double> v = app::parseNumbers(text, n == 3 ? 3 : 2, what);
    if (v.size() == 2) v.push_back(0);
    return v;
  };
  const auto s = pose(startText, "--start");
  const auto g = pose(goalText, "--goal");
  RunLog log("amr-plan", argc, argv, opt.outDir);
  return logged(log, [&] {
    log.config() = {{"map", mapFile},          {"method", opt.method},   {"start", s},
                    {"goal", g},               {"robot_radius", opt.robotRadius}, {"unknown", opt.unknown},
                    {"params", opt.params},    {"max_cells", opt.maxCells},  {"seed", opt.seed},
                    {"max_time_ms", opt.maxTimeMs}, {"max_iterations", opt.maxIterations}, {"smooth", opt.smooth},
                    {"spline", opt.spline}, {"roadmap", opt.roadmap}};
    log.addInput(mapFile);
    if (s[0] == g[0] && s[1] == g[1]) throw BadInput("--start and --goal are the same point (" + startText + ")");
    LoadedMap m = loadAnyMap(mapFile, opt);
    const CSpace cs = buildCSpace(m.grid, opt.robotRadius, opt.unknown == "free");
    checkQueryPoint(cs, {s[0], s[1]}, "--start");
    checkQueryPoint(cs, {g[0], g[1]}, "--goal");
    const double yaw = m.grid.origin().yaw;  // headings are in the world frame, the grid may be rotated
    const Query q{cs.toGrid({s[0], s[1]}), cs.toGrid({g[0], g[1]}), s[2] - yaw, g[2] - yaw};
    auto planner = makeFor(opt.method, opt, m);
    auto* prm = dynamic_cast<PrmPlanner*>(planner.get());
    if (!opt.roadmap.empty() && !prm) throw BadInput("--roadmap is for --method prm");
    if (app::stopAfterCheck("amr-plan")) return kExitOk;
    const auto t0 = std::chrono::steady_clock::now();
    planner->setup(cs);
    const bool reuse = prm && !opt.roadmap.empty() && fs::exists(opt.roadmap);
    if (reuse) {
      prm->loadRoadmap(opt.roadmap);
      log.addInput(opt.roadmap);
    }
    const size_t loadedNodes = prm ? prm->roadmapNodes() : 0;
    const double setupMs = msSince(t0);
    Plan plan = planner->solve(q, solveOptions(opt, opt.seed));
    nlohmann::json setup = planner->setupStats();
    for (auto it = setup.begin(); it != setup.end(); ++it) plan.stats[it.key()] = it.value();
    plan.stats["setup_ms"] = setupMs;
    if (prm && !opt.roadmap.empty()) {
      plan.stats["roadmap_loaded_nodes"] = loadedNodes;
      prm->saveRoadmap(opt.roadmap);
    }
    nlohmann::json j = planToJson(cs, plan, opt.method);
    if (plan.found && (opt.smooth || opt.spline) && plan.controls.empty()) {
      // The raw path stays in the statistics; plan.json/csv/png carry the smoothed one.
      const auto t1 = std::chrono::steady_clock::now();
      Polyline sm = shortcutPath(cs, plan.waypoints, opt.seed);
      if (opt.spline) {
        j["shortcut_length"] = pathLength(sm) * cs.resolution;
        const SplineFit fit = fitBSpline(cs, sm);
        sm = fit.path;
        plan.stats["spline_fitted"] = fit.fitted;
        plan.stats["spline_refinements"] = fit.refinements;
        plan.stats["spline_max_curvature"] = fit.maxCurvature / cs.resolution;  // 1/m
      }
      const double smoothMs = msSince(t1);
      j["raw_length"] = j["length"];
      j["raw_waypoints"] = j["waypoints"];
      plan.rawWaypoints = plan.waypoints;
      plan.waypoints = sm;
      plan.stats["smooth_ms"] = smoothMs;
      const nlohmann::json js = planToJson(cs, plan, opt.method);
      for (const char* k : {"waypoints", "length", "min_clearance", "stats"}) j[k] = js[k];
    }
    j["time_ms"] = setupMs + plan.timeMs;
    j["query_ms"] = plan.timeMs;
    // Checked before anything is written: a colliding path is an internal failure, not a result.
    if (const int bad = plan.found ? firstCollision(cs, plan.waypoints) : -1; bad >= 0)
      throw std::runtime_error("internal: segment " + std::to_string(bad) + " of the path is in collision");
    writeFileAtomically(log.path("plan.json"), j.dump(2) + "\n");
    log.addOutput("plan.json");
    writePlanCsv(cs, plan, log.path("plan.csv"));
    log.addOutput("plan.csv");
    planner->describe(plan);
    drawPlan(cs, plan, q, log.path("plan.png"));
    log.addOutput("plan.png");
    log.metrics() = {{"found", plan.found},          {"length", j["length"]},   {"min_clearance", j["min_clearance"]},
                     {"raw_length", j.value("raw_length", j["length"])},
                     {"time_ms", j["time_ms"]},       {"setup_ms", setupMs},     {"query_ms", plan.timeMs},
                     {"waypoints", plan.waypoints.size()}, {"stats", plan.stats}};
    if (!plan.found) throw NoSolution("no path: " + plan.reason);
    std::cout << "found path of " << j["length"].get<double>() << " m";
    if (j.contains("raw_length")) std::cout << " (smoothed; raw " << j["raw_length"].get<double>() << " m)";
    std::cout << " (" << plan.waypoints.size() << " waypoints) in " << j["time_ms"].get<double>() << " ms -> "
              << opt.outDir << "\n";
    log.finish(kExitOk);
    return kExitOk;
  });
}

/// Q.csv: one query "sx,sy,gx,gy" (metres) per line; a first line that is not numeric is a header.
std::vector<std::array<double, 4>> readQueries(const std::string& file) {
  std::ifstream in(file);
  if (!in) throwBadInput(file, "cannot read the query file");
  std::vector<std::array<double, 4>> out;
  std::string line;
  for (long n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::array<double, 4> q{};
    std::stringstream ss(line);
    std::string f;
    int k = 0;
    bool ok = true;
    for (; k < 4 && std::getline(ss, f, ','); ++k) {
      char* end = nullptr;
      q[size_t(k)] = std::strtod(f.c_str(), &end);
      if (end == f.c_str() || !std::isfinite(q[size_t(k)])) ok = false;
    }
    if (!ok && out.empty() && n == 1) continue;  // header
    if (!ok || k != 4) throwBadInput(file, n, "expected sx,sy,gx,gy (four numbers, metres)");
    out.push_back(q);
  }
  if (out.empty()) throwBadInput(file, "no query");
  return out;
}

int runBench(int argc, char** argv, Common& opt, const std::string& scenFile, const std::string& queryFile,
             const std::string& mapOverride, int seeds) {
  validateCommon(opt);
  if (scenFile.empty() == queryFile.empty()) throw BadInput("bench: give exactly one of --scen and --queries");
  if (!queryFile.empty() && mapOverride.empty()) throw BadInput("bench: --queries needs --map");
  if (seeds < 1) throw BadInput("bench: --seeds must be >= 1");
  const std::vector<std::string> methods = splitMethods(opt.method);
  RunLog log("amr-plan bench", argc, argv, opt.outDir);
  return logged(log, [&] {
    log.config() = {{"scen", scenFile}, {"queries", queryFile}, {"method", opt.method}, {"map", mapOverride},
                    {"robot_radius", opt.robotRadius}, {"params", opt.params}, {"seed", opt.seed}, {"seeds", seeds},
                    {"max_time_ms", opt.maxTimeMs}, {"max_iterations", opt.maxIterations}, {"smooth", opt.smooth}};
    struct MapEntry {
      LoadedMap m;
      CSpace cs;
      std::vector<std::unique_ptr<Planner>> planners;  // one per method
    };
    std::map<std::string, MapEntry> maps;
    std::vector<std::pair<std::string, BenchQuery>> queries;  // (map key, query)
    auto addMap = [&](const fs::path& mp) -> MapEntry& {
      auto it = maps.find(mp.string());
      if (it != maps.end()) return it->second;
      MapEntry e;
      e.m = loadAnyMap(mp, opt);
      log.addInput(mp);
      e.cs = buildCSpace(e.m.grid, opt.robotRadius, opt.unknown == "free");
      return maps.emplace(mp.string(), std::move(e)).first->second;
    };
    if (!scenFile.empty()) {
      log.addInput(scenFile);
      for (const auto& p : readScen(scenFile)) {
        const fs::path mp = !mapOverride.empty() ? fs::path(mapOverride) : fs::path(scenFile).parent_path() / p.map;
        if (!fs::exists(mp))
          throwBadInput(scenFile, long(p.id + 2), "names map '" + p.map + "' but " + mp.string() + " does not exist");
        MapEntry& e = addMap(mp);
        if (e.m.grid.width() != p.mapWidth || e.m.grid.height() != p.mapHeight)
          throwBadInput(scenFile, long(p.id + 2), "map size " + std::to_string(p.mapWidth) + "x" +
                                                      std::to_string(p.mapHeight) + " differs from " + mp.string());
        const Point s = movingAiCellCentre(p.sx, p.sy, p.mapHeight), g = movingAiCellCentre(p.gx, p.gy, p.mapHeight);
        queries.push_back({mp.string(), {int(p.id), e.cs.toGrid(e.cs.toWorld(s)), e.cs.toGrid(e.cs.toWorld(g)), p.optimal}});
      }
    } else {
      log.addInput(queryFile);
      if (!fs::exists(mapOverride)) throwBadInput(mapOverride, "map file does not exist");
      MapEntry& e = addMap(mapOverride);
      int id = 0;
      for (const auto& q : readQueries(queryFile))
        queries.push_back({mapOverride, {id++, e.cs.toGrid({q[0], q[1]}), e.cs.toGrid({q[2], q[3]}), NAN}});
    }
    if (app::stopAfterCheck("amr-plan bench")) return kExitOk;
    BenchExperiment ex;
    ex.name = fs::path(scenFile.empty() ? queryFile : scenFile).filename().string();
    ex.setup = "queries " + (scenFile.empty() ? queryFile + " on " + mapOverride : scenFile) + ", robot radius " +
               formatNumber(opt.robotRadius) + " m, valid = the robot's disc free (cells of the C-space grid)";
    ex.timeLimitS = opt.maxTimeMs / 1000.0;
    for (auto& [name, e] : maps)
      for (const auto& method : methods) {
        e.planners.push_back(makeFor(method, opt, e.m));
        const auto t0 = std::chrono::steady_clock::now();
        e.planners.back()->setup(e.cs);
        ex.setupMs["amr_" + method] += msSince(t0);
      }
    CsvWriter csv(log.path("results.csv"),
                  {"id", "method", "seed", "solved", "length", "optimal", "ratio", "time_ms", "smoothed_length"});
    const auto tAll = std::chrono::steady_clock::now();
    Progress progress("bench " + opt.method, queries.size() * methods.size() * size_t(seeds));
    // Methods alternate run by run, so every method sees the same machine load.
    for (int k = 0; k < seeds; ++k)
      for (const auto& [mapKey, q] : queries) {
        MapEntry& e = maps.at(mapKey);
        for (size_t mi = 0; mi < methods.size(); ++mi) {
          const BenchRun r = runBenchQuery(e.cs, *e.planners[mi], "amr_" + methods[mi], q,
                                           solveOptions(opt, opt.seed + uint64_t(k)), opt.smooth);
          csv.row({double(q.id), double(mi), double(r.seed), r.solved ? 1.0 : 0.0, r.length, r.optimal,
                   r.solved && r.optimal > 0 ? r.length / r.optimal : NAN, r.timeMs, r.smoothLength});
          ex.runs.push_back(r);
          progress.update(ex.runs.size());
        }
      }
    progress.finish();
    ex.totalS = std::chrono::duration<double>(std::chrono::steady_clock::now() - tAll).count();
    csv.commit();
    log.addOutput("results.csv");
    nlohmann::json summary = {{"scen", scenFile}, {"queries", queryFile}, {"problems", queries.size()},
                              {"seeds", seeds}, {"robot_radius", opt.robotRadius}, {"methods", nlohmann::json::object()}};
    for (const auto& method : methods) {
      std::vector<BenchRun> rs;
      for (const auto& r : ex.runs)
        if (r.planner == "amr_" + method) rs.push_back(r);
      nlohmann::json sm = summarizeRuns(rs);
      sm["setup_ms"] = ex.setupMs["amr_" + method];
      summary["methods"][method] = sm;
      std::cout << method << ": solved " << sm["solved"] << "/" << rs.size() << ", collision-free "
                << sm["collision_free"] << ", median time " << sm["median_time_ms"] << " ms, median length "
                << sm["median_length"] << " m";
      if (sm.contains("median_ratio")) std::cout << ", median ratio " << sm["median_ratio"];
      std::cout << "\n";
    }
    if (methods.size() == 1)  // flat keys as before for one method
      for (auto it = summary["methods"][methods[0]].begin(); it != summary["methods"][methods[0]].end(); ++it)
        summary[it.key()] = it.value();
    writeFileAtomically(log.path("summary.json"), summary.dump(2) + "\n");
    log.addOutput("summary.json");
    writeOmplLog(log.path("benchmark.log"), ex);
    log.addOutput("benchmark.log");
    log.metrics() = summary;
    std::cout << "-> " << opt.outDir << "\n";
    log.finish(kExitOk);
    return kExitOk;
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"amr-plan: plans a path for a disc robot on a map image; 'bench' runs Moving AI scenarios or a "
               "query list with one or several methods and seeds",
               "amr-plan"};
  app::setupApp(app);
  app::addCheckFlag(app);
  keepFreedMemory();  // full-grid buffers reuse freed pages (fewer page faults in the GVD build)
  Common opt;
  std::string mapFile, start, goal;
  std::string methodHelp = "planner:";
  for (const auto& i : plannerRegistry()) methodHelp += "\n  " + i.name + ": " + i.help;
  // Planner parameters from the registry, each option once (shared names share one value).
  std::vector<PlannerParam> params;
  for (const auto& i : plannerRegistry())
    for (const auto& p : i.params)
      if (std::none_of(params.begin(), params.end(), [&](const PlannerParam& q) { return q.name == p.name; }))
        params.push_back(p);
  auto addCommon = [&](CLI::App& a, bool bench) {
    a.add_option("--method", opt.method, bench ? methodHelp + "\n(bench: a comma-separated list)" : methodHelp)
        ->capture_default_str();
    a.add_option("--robot-radius", opt.robotRadius, "disc robot radius (m)")->capture_default_str();
    a.add_option("--unknown", opt.unknown, "unknown cells are 'occupied' or 'free'")->capture_default_str();
    for (const auto& p : params)
      a.add_option_function<double>("--" + p.name, [&, name = p.name](double v) { opt.params[name] = v; },
                                    p.help + " [" + formatNumber(p.value) + "]");
    a.add_option("--seed", opt.seedText, "seed of every random choice (same seed, same plan)")->capture_default_str();
    a.add_option("--max-time", opt.maxTimeMs, "sampling planners: time budget per query (ms), 0 = none")
        ->capture_default_str();
    a.add_option("--max-iterations", opt.maxIterations, "sampling planners: iteration budget per query, 0 = none")
        ->capture_default_str();
    a.add_flag("--smooth", opt.smooth, "shortcut the path (reported separately from the raw path)");
    if (!bench)
      a.add_flag("--spline", opt.spline,
                 "--smooth, then fit a cubic B-spline kept collision-free (curvature in stats.spline_max_curvature)");
    a.add_option("--resolution", opt.polyResolution, "cell size (m) when rasterizing a .poly polygon file")
        ->capture_default_str();
    a.add_option("--max-cells", opt.maxCells, "refuse maps with more cells than this")->capture_default_str();
    a.add_option("-o,--output", opt.outDir, "output directory")->capture_default_str();
  };
  app.add_option("--map", mapFile, "map: image (.png/.pgm), ROS .yaml, MRPT .gridmap(.gz), Moving AI .map, .poly");
  app.add_option("--start", start, "start x,y (m) or x,y,heading (m, rad; heading used by rrt-unicycle)");
  app.add_option("--goal", goal, "goal x,y (m) or x,y,heading (m, rad)");
  app.add_option("--roadmap", opt.roadmap,
                 "prm: roadmap file, loaded when it exists (it must be of the same map and robot), saved after the "
                 "query (grown when the query needed more nodes)");
  addCommon(app, false);
  CLI::App* bench = app.add_subcommand("bench", "run a Moving AI .scen or a query list (results.csv, summary.json, "
                                                "benchmark.log)");
  std::string scen, queryFile, benchMap;
  int seeds = 1;
  bench->add_option("--scen", scen, "Moving AI scenario file");
  bench->add_option("--queries", queryFile, "CSV of queries sx,sy,gx,gy (m), one per line (needs --map)");
  bench->add_option("--map", benchMap, "map to use (default for --scen: the map named in the .scen, next to it)");
  bench->add_option("--seeds", seeds, "runs per query with seeds --seed, --seed+1, ...")->capture_default_str();
  addCommon(*bench, true);
  return app::guardedMain(app, argc, argv, [&] {
    if (bench->parsed()) return runBench(argc, argv, opt, scen, queryFile, benchMap, seeds);
    return runPlan(argc, argv, opt, mapFile, start, goal);
  });
}
