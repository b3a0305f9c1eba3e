// amr-import: public datasets (CARMEN logs, UTIAS MRCLAM, Victoria Park iSAM graph) -> MRPT rawlogs.
#include <iostream>

#include "amr/core/app.hpp"
#include "amr/core/error.hpp"
#include "amr/core/progress.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/tum.hpp"
#include "amr/io/importers.hpp"
#include "amr/io/occupancy_mapping.hpp"
#include "amr/io/rawlog_writer.hpp"
#include "amr/maps/map_canvas.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {

size_t countObs(const io::ImportedLog& log, size_t& scans) {
  size_t n = 0;
  scans = 0;
  for (const auto& s : log.steps) {
    scans += s.scans.size();
    for (const auto& l : s.landmarks) n += l.items.size();
  }
  return n;
}

void writeRawlog(const io::ImportedLog& log, const fs::path& out, io::RawlogFormat fmt) {
  io::RawlogWriter w(out, fmt);
  Progress progress("writing " + out.filename().string(), log.steps.size());
  for (size_t i = 0; i < log.steps.size(); ++i) {
    w.write(log.steps[i]);
    if (i % 256 == 0) progress.update(i);
  }
  progress.finish();
  w.commit();
}

std::vector<StampedPose2> deadReckoning(const io::ImportedLog& log, const Pose2& start) {
  std::vector<StampedPose2> out;
  Pose2 p = start;
  for (const auto& s : log.steps) {
    if (s.odometry) p = p.compose(s.odometry->delta);
    out.push_back({s.t, p});
  }
  return out;
}

/// Picture of paths (and landmarks) on an empty canvas sized to them.
void drawPaths(const std::vector<std::pair<std::vector<StampedPose2>, std::string>>& paths,
               const std::vector<io::Landmark>& lms, const fs::path& png) {
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  auto grow = [&](double x, double y) {
    xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  };
  for (const auto& [p, c] : paths)
    for (const auto& s : p) grow(s.pose.x, s.pose.y);
  for (const auto& l : lms) grow(l.x, l.y);
  if (xmin > xmax) return;
  const double span = std::max(xmax - xmin, ymax - ymin) + 2, res = span / 900;
  maps::OccupancyGrid g(int((xmax - xmin + 2) / res) + 1, int((ymax - ymin + 2) / res) + 1, res,
                        {xmin - 1, ymin - 1, 0}, maps::OccupancyGrid::kFree);
  maps::MapCanvas canvas(g, 1);
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (const auto& [p, c] : paths) {
    std::vector<cv::Point2d> pts;
    for (const auto& s : p) pts.push_back({s.pose.x, s.pose.y});
    canvas.polyline(pts, maps::MapCanvas::color(c), 1);
  }
  for (const auto& l : lms) canvas.circle(l.x, l.y, 5, maps::MapCanvas::color("blue"));
  canvas.save(png);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Import public datasets into MRPT rawlogs (+ reference trajectories and landmark maps)"};
  app.name("amr-import");
  app::setupApp(app);
  app::addCheckFlag(app);
  app.require_subcommand(1);
  std::string input, out, logDir, format = "sf";
  io::CarmenOptions co;
  io::MrclamOptions mo;
  io::VictoriaParkOptions vo;
  auto common = [&](CLI::App* s) {
    s->add_option("-o,--output", out, "Output rawlog")->required();
    s->add_option("--format", format, "Rawlog layout: sf or obs")->capture_default_str();
    s->add_option("--log-dir", logDir, "Where run.json and the PNG go (default OUT.run/)");
  };
  auto* carmen = app.add_subcommand("carmen", "CARMEN ODOM/FLASER/RLASER log (plain or .gz) -> rawlog + OUT.ref.tum");
  carmen->add_option("log", input, "CARMEN log")->required();
  carmen->add_option("--max-range", co.maxRange, "Readings >= this are no-return (0 = auto: the log's largest)")
      ->capture_default_str();
  carmen->add_flag("--centred-beams", co.centredBeams, "Even beam counts symmetric about the heading");
  common(carmen);
  auto* mrclam = app.add_subcommand("mrclam", "UTIAS MRCLAM dataset folder -> rawlog + OUT.gt.tum + OUT.landmarks.csv");
  mrclam->add_option("dir", input, "MRCLAM_DatasetN folder")->required();
  mrclam->add_option("--robot", mo.robot, "Robot 1..5")->capture_default_str();
  mrclam->add_option("--max-step-dt", mo.maxStepDt, "Longest time between steps (s)")->capture_default_str();
  std::string mrclamIds = "known";
  mrclam->add_option("--ids", mrclamIds, "known | unknown landmark ids in the observations (unknown: for data association)")
      ->check(CLI::IsMember({"known", "unknown"}))
      ->capture_default_str();
  common(mrclam);
  auto* vp = app.add_subcommand("victoria-park",
                                "iSAM-style victoria_park text graph -> rawlog + OUT.odo.tum (+ OUT.gps.tum with --gps)");
  vp->add_option("file", input, "victoria_park_isam.txt")->required();
  vp->add_option("--dt", vo.dt, "Time per step (the file has none) when --dr is not given")->capture_default_str();
  vp->add_option("--dr", vo.deadReckoning, "aa3_dr.mat: time the steps by the distance driven (dataset clock, s)");
  vp->add_option("--gps", vo.gps, "aa3_gpsx.mat: write the GPS fixes as OUT.gps.tum (x east, y north, yaw 0)");
  vp->add_option("--wheelbase", vo.wheelbase, "Car model L for --dr (m)")->capture_default_str();
  vp->add_option("--encoder-offset", vo.encoderOffset, "Car model H for --dr (m)")->capture_default_str();
  common(vp);

  return app::guardedMain(app, argc, argv, [&]() {
    const fs::path outPath(out);
    RunLog run("amr-import", argc, argv, logDir.empty() ? io::rawlogSibling(outPath, ".run") : fs::path(logDir));
    const auto fmt = io::parseRawlogFormat(format);
    io::ImportedLog log;
    if (carmen->parsed()) {
      run.addInput(input);
      log = io::importCarmen(input, co);
      if (app::stopAfterCheck("amr-import")) return 0;  // the import is the validation
      run.config() = {{"mode", "carmen"}, {"max_range", co.maxRange}, {"centred_beams", co.centredBeams}};
      writeRawlog(log, outPath, fmt);
      writeTum(io::rawlogSibling(outPath, ".ref.tum"), log.reference);
      // Scan overlay: a map from the reference poses with every 50th scan's endpoints on it,
      // to check the beam angle convention by eye (a wrong one smears walls).
      std::vector<Pose2> poses;
      for (const auto& r : log.reference) poses.push_back(r.pose);
      io::OccupancyMappingOptions mo2;
      mo2.resolution = 0.1;
      const auto map = io::buildOccupancyMap(log.steps, poses, mo2);
      const double hit = io::endpointHitRatio(map, log.steps, poses);
      maps::MapCanvas canvas(map);
      for (size_t k = 0; k < log.steps.size(); k += 50)
        for (const auto& s : log.steps[k].scans) {
          const Pose2 sp = poses[k].compose(s.sensorPose);
          for (size_t b = 0; b < s.ranges.size(); ++b)
            if (s.valid[b]) {
              const double a = sp.yaw + s.angleStart + double(b) * s.angleIncrement;
              canvas.circle(sp.x + s.ranges[b] * std::cos(a), sp.y + s.ranges[b] * std::sin(a), 1.5,
                            maps::MapCanvas::color("red"));
            }
        }
      canvas.legend({{"every 50th scan from the reference poses", maps::MapCanvas::color("red")}});
      canvas.save(run.path("overlay.png"));
      run.addOutput("overlay.png");
      run.metrics()["endpoint_hit_ratio_0.1m"] = hit;
      std::cout << "scan endpoints on occupied cells (0.1 m map from the reference poses): " << hit * 100 << " %\n";
    } else if (mrclam->parsed()) {
      mo.knownIds = mrclamIds == "known";
      log = io::importMrclam(input, mo);
      if (app::stopAfterCheck("amr-import")) return 0;  // the import is the validation
      run.config() = {{"mode", "mrclam"}, {"robot", mo.robot}, {"max_step_dt", mo.maxStepDt}, {"ids", mrclamIds}};
      writeRawlog(log, outPath, fmt);
      const auto gtPath = io::rawlogSibling(outPath, ".gt.tum");
      if (!log.reference.empty())
        writeTum(gtPath, log.reference);
      else
        std::filesystem::remove(gtPath);  // no reference: a stale one from an earlier import would not match
      io::writeLandmarksCsv(io::rawlogSibling(outPath, ".landmarks.csv"), log.landmarks);
      const Pose2 start = log.reference.empty() ? Pose2{} : log.reference.front().pose;
      drawPaths({{log.reference, "green"}, {deadReckoning(log, start), "red"}}, log.landmarks, run.path("paths.png"));
      run.addOutput("paths.png");
    } else {
      run.addInput(input);
      for (const auto& f : {vo.deadReckoning, vo.gps})
        if (!f.empty()) run.addInput(f.string());
      log = io::importVictoriaPark(input, vo);
      if (app::stopAfterCheck("amr-import")) return 0;  // the import is the validation
      run.config() = {{"mode", "victoria-park"},         {"dt", vo.dt},
                      {"dr", vo.deadReckoning.string()}, {"gps", vo.gps.string()},
                      {"wheelbase", vo.wheelbase},       {"encoder_offset", vo.encoderOffset}};
      if (!vo.gps.empty() && vo.deadReckoning.empty())
        run.warn("--gps without --dr: the steps have nominal times (--dt), not the GPS clock");
      writeRawlog(log, outPath, fmt);
      const auto dr = deadReckoning(log, {});
      writeTum(io::rawlogSibling(outPath, ".odo.tum"), dr);
      if (!vo.gps.empty()) writeTum(io::rawlogSibling(outPath, ".gps.tum"), log.reference);
      drawPaths({{dr, "red"}}, {}, run.path("paths.png"));
      run.addOutput("paths.png");
    }
    size_t scans = 0;
    const size_t obs = countObs(log, scans);
    run.metrics()["steps"] = log.steps.size();
    run.metrics()["scans"] = scans;
    run.metrics()["range_bearing_observations"] = obs;
    run.metrics()["dropped_measurements"] = log.dropped;
    run.metrics()["reference_poses"] = log.reference.size();
    for (const auto& [k, v] : log.metrics) run.metrics()[k] = v;
    for (const auto& n : log.notes) run.warn(n);
    std::cout << "wrote " << out << ": " << log.steps.size() << " steps, " << scans << " scans, " << obs
              << " range-bearing observations";
    if (log.dropped) std::cout << " (" << log.dropped << " measurements dropped)";
    std::cout << "\n";
    run.finish(0);
    return 0;
  });
}
