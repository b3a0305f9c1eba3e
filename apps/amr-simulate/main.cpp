// amr-simulate: simulated rawlogs (laser on a map, or range-bearing landmarks) with ground truth.
#include <iostream>

#include "amr/core/app.hpp"
#include "amr/core/error.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/tum.hpp"
#include "amr/io/rawlog_writer.hpp"
#include "amr/io/simulator.hpp"
#include "amr/maps/map_canvas.hpp"
#include "amr/maps/map_io.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {

void writeAll(const io::SimulatedLog& log, const fs::path& out, io::RawlogFormat fmt, RunLog& run) {
  io::RawlogWriter w(out, fmt);
  for (const auto& s : log.steps) w.write(s);
  w.commit();
  writeTum(io::rawlogSibling(out, ".gt.tum"), log.truth);
  writeTum(io::rawlogSibling(out, ".odo.tum"), log.odometry);  // dead reckoning from the noisy increments
  run.metrics()["steps"] = log.steps.size();
  double len = 0, drift = 0;
  for (size_t i = 1; i < log.truth.size(); ++i)
    len += std::hypot(log.truth[i].pose.x - log.truth[i - 1].pose.x, log.truth[i].pose.y - log.truth[i - 1].pose.y);
  if (!log.truth.empty())
    drift = std::hypot(log.truth.back().pose.x - log.odometry.back().pose.x,
                       log.truth.back().pose.y - log.odometry.back().pose.y);
  run.metrics()["path_length_m"] = len;
  run.metrics()["final_odometry_drift_m"] = drift;
  std::cout << "wrote " << out.string() << ": " << log.steps.size() << " steps, path " << len
            << " m, final odometry drift " << drift << " m\n";
}

void drawPaths(maps::MapCanvas& c, const io::SimulatedLog& log) {
  std::vector<cv::Point2d> gt, od;
  for (const auto& p : log.truth) gt.push_back({p.pose.x, p.pose.y});
  for (const auto& p : log.odometry) od.push_back({p.pose.x, p.pose.y});
  c.polyline(od, maps::MapCanvas::color("red"), 1);
  c.polyline(gt, maps::MapCanvas::color("green"), 2);
  c.legend({{"ground truth", maps::MapCanvas::color("green")}, {"odometry", maps::MapCanvas::color("red")}});
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulated MRPT rawlogs with ground truth: laser scans ray-cast on a map, or landmarks"};
  app.name("amr-simulate");
  app::setupApp(app);
  app::addCheckFlag(app);
  app.require_subcommand(1);
  std::string out, logDir, format = "sf", sensorPose = "0,0,0", odoScale = "1,1";
  uint64_t seed = 1;
  double odoXY = 0.02, odoYawDeg = 0.5, speed = 0.5, dt = 0.2;

  auto common = [&](CLI::App* s) {
    s->add_option("-o,--output", out, "Output rawlog (OUT.gt.tum and OUT.odo.tum are written beside it)")->required();
    s->add_option("--seed", seed, "Random seed")->capture_default_str();
    s->add_option("--odo-std-xy", odoXY, "Odometry noise per step, x and y (m)")->capture_default_str();
    s->add_option("--odo-std-yaw-deg", odoYawDeg, "Odometry noise per step, yaw (deg)")->capture_default_str();
    s->add_option("--odo-scale", odoScale,
                  "Systematic odometry error: each step reports S x its distance and T x its turn (S,T)")
        ->capture_default_str();
    s->add_option("--format", format, "Rawlog layout: sf (action/sensory frame) or obs (observations)")
        ->capture_default_str();
    s->add_option("--sensor-pose", sensorPose, "Sensor pose on the robot x,y,yaw_deg")->capture_default_str();
    s->add_option("--speed", speed, "Cruise speed (m/s)")->capture_default_str();
    s->add_option("--dt", dt, "Time per step (s)")->capture_default_str();
    s->add_option("--log-dir", logDir, "Where run.json and preview.png go (default OUT.run/)");
  };

  io::LaserSimOptions lo;
  std::string mapFile;
  double fovDeg = 180, maxRange = 30, rangeStd = 0.01;
  auto* laser = app.add_subcommand("laser", "Unicycle touring the free space of MAP with a 2-D laser");
  laser->add_option("--map", mapFile, "Map (image, YAML, .gridmap, .map)")->required();
  const auto count = CLI::Range(1, 100000000);  // an unsigned option would wrap "-5" round to 2^64 - 5
  laser->add_option("--steps", lo.steps, "Number of steps")->capture_default_str()->check(count);
  laser->add_option("--beams", lo.beams, "Beams per scan")->capture_default_str()->check(count);
  laser->add_option("--fov-deg", fovDeg, "Field of view (deg)")->capture_default_str();
  laser->add_option("--max-range", maxRange, "Maximum range (m)")->capture_default_str();
  laser->add_option("--range-std", rangeStd, "Range noise (m)")->capture_default_str();
  common(laser);

  io::LandmarkSimOptions ko;
  std::string lmFile, areaText = "0,20,0,20", ids = "known";
  size_t nRandom = 0;
  double lmFovDeg = 180, lmMaxRange = 6, lmRangeStd = 0.05, bearingStdDeg = 1.0;
  auto* lmk = app.add_subcommand("landmarks", "Unicycle touring an area with a range-bearing sensor");
  lmk->add_option("--landmarks", lmFile, "Landmarks CSV id,x,y");
  lmk->add_option("--random", nRandom, "Or: N random landmarks in --area")->check(count);
  lmk->add_option("--area", areaText, "xmin,xmax,ymin,ymax of the area toured")->capture_default_str();
  lmk->add_option("--steps", ko.steps, "Number of steps")->capture_default_str()->check(count);
  lmk->add_option("--max-range", lmMaxRange, "Maximum range (m)")->capture_default_str();
  lmk->add_option("--fov-deg", lmFovDeg, "Field of view (deg)")->capture_default_str();
  lmk->add_option("--range-std", lmRangeStd, "Range noise (m)")->capture_default_str();
  lmk->add_option("--bearing-std-deg", bearingStdDeg, "Bearing noise (deg)")->capture_default_str();
  lmk->add_option("--ids", ids, "known | unknown landmark ids in the observations")
      ->check(CLI::IsMember({"known", "unknown"}))
      ->capture_default_str();
  common(lmk);

  return app::guardedMain(app, argc, argv, [&]() {
    const fs::path outPath(out);
    RunLog run("amr-simulate", argc, argv, logDir.empty() ? io::rawlogSibling(outPath, ".run") : fs::path(logDir));
    const auto fmt = io::parseRawlogFormat(format);
    const auto sp = app::parseNumbers(sensorPose, 3, "--sensor-pose");
    const Pose2 sensor{sp[0], sp[1], deg2rad(sp[2])};
    const auto scale = app::parseNumbers(odoScale, 2, "--odo-scale");
    io::OdometryNoise noise{odoXY, deg2rad(odoYawDeg), scale[0], scale[1]};
    if (odoXY < 0 || odoYawDeg < 0) throw BadInput("--odo-std-xy/--odo-std-yaw-deg must be >= 0");
    if (!(scale[0] > 0) || !(scale[1] > 0)) throw BadInput("--odo-scale: both factors must be > 0");
    if (speed <= 0 || dt <= 0) throw BadInput("--speed and --dt must be > 0");
    if (laser->parsed()) {
      const auto map = maps::loadMap(mapFile);
      run.addInput(mapFile);
      lo.fov = deg2rad(fovDeg);
      lo.maxRange = maxRange;
      lo.rangeStd = rangeStd;
      lo.odo = noise;
      lo.sensorPose = sensor;
      lo.seed = seed;
      lo.tour.speed = speed;
      lo.tour.dt = dt;
      if (lo.fov <= 0 || lo.fov > 2 * kPi) throw BadInput("--fov-deg must be in (0, 360]");
      if (maxRange <= 0 || rangeStd < 0) throw BadInput("--max-range must be > 0 and --range-std >= 0");
      run.config() = {{"mode", "laser"}, {"map", mapFile}, {"steps", lo.steps}, {"beams", lo.beams},
                      {"fov_deg", fovDeg}, {"max_range", maxRange}, {"range_std", rangeStd},
                      {"odo_std_xy", odoXY}, {"odo_std_yaw_deg", odoYawDeg}, {"odo_scale", odoScale},
                      {"seed", seed}, {"format", format}};
      if (app::stopAfterCheck("amr-simulate laser")) return 0;
      const auto log = io::simulateLaser(map, lo);
      writeAll(log, outPath, fmt, run);
      maps::MapCanvas c(map);
      drawPaths(c, log);
      c.save(run.path("preview.png"));
      run.addOutput("preview.png");
    } else {
      const auto area = app::parseNumbers(areaText, 4, "--area");
      const double a[4] = {area[0], area[1], area[2], area[3]};
      if (!(a[1] > a[0] && a[3] > a[2])) throw BadInput("--area: need xmin < xmax and ymin < ymax");
      std::vector<io::Landmark> lms;
      if (!lmFile.empty()) {
        lms = io::readLandmarksCsv(lmFile);
        run.addInput(lmFile);
      } else if (nRandom > 0) {
        io::Rng lr(seed ^ 0x9e3779b97f4a7c15ull);
        lms = io::randomLandmarks(nRandom, a, lr);
      } else {
        throw BadInput("give --landmarks FILE or --random N");
      }
      ko.maxRange = lmMaxRange;
      ko.fov = deg2rad(lmFovDeg);
      ko.rangeStd = lmRangeStd;
      ko.bearingStd = deg2rad(bearingStdDeg);
      ko.knownIds = ids == "known";
      ko.odo = noise;
      ko.sensorPose = sensor;
      ko.seed = seed;
      ko.tour.speed = speed;
      ko.tour.dt = dt;
      run.config() = {{"mode", "landmarks"}, {"landmarks", lms.size()}, {"area", area}, {"steps", ko.steps},
                      {"max_range", lmMaxRange}, {"fov_deg", lmFovDeg}, {"range_std", lmRangeStd},
                      {"bearing_std_deg", bearingStdDeg}, {"ids", ids}, {"odo_scale", odoScale}, {"seed", seed},
                      {"format", format}};
      if (app::stopAfterCheck("amr-simulate landmarks")) return 0;
      const auto log = io::simulateLandmarks(lms, a, ko);
      writeAll(log, outPath, fmt, run);
      io::writeLandmarksCsv(io::rawlogSibling(outPath, ".landmarks.csv"), lms);
      size_t nObs = 0;
      for (const auto& s : log.steps)
        for (const auto& l : s.landmarks) nObs += l.items.size();
      run.metrics()["landmarks"] = lms.size();
      run.metrics()["observations"] = nObs;
      // Picture: the area as an empty grid with landmarks and paths.
      const double res = std::max(a[1] - a[0], a[3] - a[2]) / 800.0;
      maps::OccupancyGrid g(int((a[1] - a[0]) / res) + 1, int((a[3] - a[2]) / res) + 1, res, {a[0], a[2], 0},
                            maps::OccupancyGrid::kFree);
      maps::MapCanvas c(g, 1);
      drawPaths(c, log);
      for (const auto& l : lms) c.circle(l.x, l.y, 4, maps::MapCanvas::color("blue"));
      c.save(run.path("preview.png"));
      run.addOutput("preview.png");
    }
    run.finish(0);
    return 0;
  });
}
