// OMPL's PRM, RRT or RRTConnect on a query list, as the peer of `amr-plan bench --queries` in amr-eval
// manifests (same queries, same C-space and validity rule: bench/planning/ompl_runner.hpp). PRM keeps its
// roadmap from query to query, as amr-plan bench's prm does; the trees start empty for each query.
// Usage: peer-ompl-planner QUERIES.csv MAP RADIUS PLANNER SEED OUT_DIR [TIME_LIMIT_S]
//   writes OUT_DIR/metrics.json with amr-plan bench's summary names (success_rate, collision_free,
//   mean_time_ms, median_time_ms, median_length, ...); queries are sx,sy,gx,gy in metres, one per line.
//        peer-ompl-planner --make-queries MAP RADIUS N SEED   prints N random connected queries (CSV).
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/maps/map_io.hpp"
#include "../planning/ompl_runner.hpp"

using namespace amr;
using namespace amr::planning;

int main(int argc, char** argv) {
  try {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    if (argc == 6 && std::string(argv[1]) == "--make-queries") {
      const CSpace cs = buildCSpace(maps::loadMap(argv[2]), std::stod(argv[3]), false);
      std::printf("sx,sy,gx,gy\n");
      for (const auto& q : bench::randomQueries(cs, std::stoi(argv[4]), std::stoull(argv[5]))) {
        const Point s = cs.toWorld(q.start), g = cs.toWorld(q.goal);
        std::printf("%s,%s,%s,%s\n", formatNumber(s.x).c_str(), formatNumber(s.y).c_str(), formatNumber(g.x).c_str(),
                    formatNumber(g.y).c_str());
      }
      return 0;
    }
    if (argc != 7 && argc != 8) {
      std::fprintf(stderr,
                   "usage: %s QUERIES.csv MAP RADIUS PLANNER SEED OUT_DIR [TIME_LIMIT_S]\n"
                   "       %s --make-queries MAP RADIUS N SEED\n",
                   argv[0], argv[0]);
      return 2;
    }
    const CSpace cs = buildCSpace(maps::loadMap(argv[2]), std::stod(argv[3]), false);
    const std::string planner = argv[4];
    ompl::RNG::setSeed(std::stoul(argv[5]));
    const double limitS = argc == 8 ? std::stod(argv[7]) : 5.0;
    std::ifstream in(argv[1]);
    if (!in) throw std::runtime_error(std::string(argv[1]) + ": cannot read the query file");
    std::vector<BenchQuery> qs;
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '#' || (qs.empty() && std::isalpha(static_cast<unsigned char>(line[0])))) continue;
      const auto f = splitCsvLine(line);
      if (f.size() != 4) throw std::runtime_error(std::string(argv[1]) + ": expected sx,sy,gx,gy in '" + line + "'");
      double v[4];
      for (int k = 0; k < 4; ++k) v[k] = parseCsvNumber(f[k], argv[1], long(qs.size() + 1), "query");
      qs.push_back({int(qs.size()), cs.toGrid({v[0], v[1]}), cs.toGrid({v[2], v[3]}), NAN});
    }
    bench::OmplRunner runner(cs);
    runner.use(planner);
    std::vector<BenchRun> runs;
    for (const auto& q : qs) runs.push_back(runner.run(planner, q, limitS, true));
    nlohmann::json m = summarizeRuns(runs);
    ensureDirectory(argv[6]);
    writeFileAtomically(std::filesystem::path(argv[6]) / "metrics.json", m.dump(2) + "\n");
    std::printf("OMPL %s: solved %d/%zu, collision-free %d, median %.3f ms\n", planner.c_str(), m["solved"].get<int>(),
                runs.size(), m["collision_free"].get<int>(), m["median_time_ms"].get<double>());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "peer-ompl-planner: error: %s\n", e.what());
    return 2;
  }
}
