// amr-map from-rawlog: occupancy grid mapping with known poses (libs/io occupancy_mapping.cpp).
// Registered on the amr-map app by amr::mapapp::addFromRawlogCommand; the work runs in the
// subcommand's callback, which maps errors to the house exit codes itself (2 bad input, 1 other).
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "amr/core/error.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/tum.hpp"
#include "amr/io/occupancy_mapping.hpp"
#include "amr/maps/map_canvas.hpp"
#include "amr/maps/map_io.hpp"

namespace amr::mapapp {

namespace {
struct FromRawlogArgs {
  std::string rawlog, poses, out, logDir;
  double maxDt = 0.05;
  bool allowTruncated = false, raw = false;
  io::OccupancyMappingOptions opt;
};

std::filesystem::path defaultLogDir(const FromRawlogArgs& a) {
  if (!a.logDir.empty()) return a.logDir;
  std::filesystem::path stem(a.out);
  stem.replace_extension();
  return stem.string() + ".run";
}

int runFromRawlog(const FromRawlogArgs& a, RunLog& run) {
  namespace fs = std::filesystem;
  const fs::path out(a.out);
  run.addInput(a.rawlog);
  run.addInput(a.poses);
  io::RawlogReaderOptions ro;
  ro.allowTruncated = a.allowTruncated;
  const auto steps = io::readRawlog(a.rawlog, ro);
  const auto traj = readTum(a.poses);
  if (traj.empty()) throwBadInput(a.poses, "no poses");
  const auto at = io::posesAtSteps(steps, traj, a.maxDt);
  std::vector<io::RawlogStep> used;
  std::vector<Pose2> poses;
  for (size_t k = 0; k < steps.size(); ++k)
    if (at[k] && !steps[k].scans.empty()) {
      used.push_back(steps[k]);
      poses.push_back(*at[k]);
    }
  if (used.empty())
    throwBadInput(a.poses, "no pose matches the time of any laser scan of " + a.rawlog + " (see --max-dt)");
  io::OccupancyMappingOptions opt = a.opt;
  opt.trinary = !a.raw;
  size_t beams = 0;
  const auto map = io::buildOccupancyMap(used, poses, opt, &beams);
  maps::saveMap(map, out);
  const double hit = io::endpointHitRatio(map, used, poses, opt.maxRange);
  const auto c = map.counts();
  run.config() = {{"resolution", opt.resolution}, {"log_odds_hit", opt.logOddsHit},
                  {"log_odds_miss", opt.logOddsMiss}, {"max_range", opt.maxRange},
                  {"free_short", opt.freeShort}, {"max_dt", a.maxDt}, {"raw", a.raw}};
  run.metrics() = {{"scans_used", used.size()}, {"steps", steps.size()}, {"beams_used", beams},
                   {"endpoint_hit_ratio", hit}, {"width", map.width()}, {"height", map.height()},
                   {"occupied", c.occupied}, {"free", c.free}, {"unknown", c.unknown}};
  maps::MapCanvas canvas(map);
  std::vector<cv::Point2d> path;
  for (const auto& p : poses) path.push_back({p.x, p.y});
  canvas.polyline(path, maps::MapCanvas::color("green"), 1);
  canvas.legend({{"poses", maps::MapCanvas::color("green")}});
  canvas.save(run.path("map.png"));
  run.addOutput("map.png");
  std::cout << "wrote " << a.out << ": " << map.width() << " x " << map.height() << " cells from " << used.size()
            << " scans (" << beams << " beams); endpoints on occupied cells " << hit * 100 << " %\n";
  run.finish(0);
  return 0;
}
}  // namespace

void addFromRawlogCommand(CLI::App& app) {
  auto args = std::make_shared<FromRawlogArgs>();
  auto* sub = app.add_subcommand("from-rawlog", "Occupancy grid from a rawlog's laser scans and known poses (TUM)");
  sub->add_option("rawlog", args->rawlog, "Rawlog with 2-D laser scans")->required();
  sub->add_option("--poses", args->poses, "Robot poses (TUM), matched to the scans by timestamp")->required();
  sub->add_option("-o,--output", args->out, "Output map (.yaml/.png/.pgm/.gridmap[.gz]/.map)")->required();
  sub->add_option("--resolution", args->opt.resolution, "Cell size (m)")->capture_default_str();
  sub->add_option("--max-range", args->opt.maxRange, "Ignore beams longer than this (0 = sensor max)")
      ->capture_default_str();
  sub->add_option("--hit", args->opt.logOddsHit, "Log-odds added at a beam's endpoint")->capture_default_str();
  sub->add_option("--miss", args->opt.logOddsMiss, "Log-odds added along a beam")->capture_default_str();
  sub->add_option("--free-short", args->opt.freeShort, "Stop clearing this far before the endpoint (m)")
      ->capture_default_str();
  sub->add_option("--max-dt", args->maxDt, "Pose/scan time tolerance before interpolating (s)")->capture_default_str();
  sub->add_flag("--raw", args->raw, "Keep occupancy probabilities (0..100) instead of free/occupied/unknown");
  sub->add_flag("--allow-truncated", args->allowTruncated, "Use a damaged rawlog up to the damage (with a warning)");
  sub->add_option("--log-dir", args->logDir, "Where run.json and map.png go (default MAP.run/)");
  sub->callback([args, &app]() {
    // Rebuild argv for run.json from what CLI11 saw.
    std::vector<std::string> words{app.get_name(), "from-rawlog", args->rawlog, "--poses", args->poses, "-o", args->out};
    std::vector<const char*> argv;
    for (const auto& w : words) argv.push_back(w.c_str());
    int code = 0;
    std::string msg;
    std::unique_ptr<RunLog> run;
    try {
      run = std::make_unique<RunLog>("amr-map", int(argv.size()), argv.data(), defaultLogDir(*args));
      code = runFromRawlog(*args, *run);
    } catch (const BadInput& e) {
      code = kExitBadInput, msg = e.what();
    } catch (const NoSolution& e) {
      code = kExitNoSolution, msg = e.what();
    } catch (const std::exception& e) {
      code = kExitInternal, msg = e.what();
    }
    if (code != 0) {
      std::cerr << app.get_name() << ": error: " << msg << "\n";
      if (run && !run->finished()) {
        try {
          run->fail(msg, code);
        } catch (...) {
        }
      }
      run.reset();
      std::exit(code);
    }
  });
}

}  // namespace amr::mapapp
