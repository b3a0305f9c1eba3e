// bench_io: rawlog reading, laser simulation (ray casting) and known-pose occupancy mapping,
// each against MRPT doing the same job. Prints a table; run from anywhere after building:
//   build/bin/bench_io
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>

#include "amr/core/tum.hpp"
#include "amr/io/importers.hpp"
#include "amr/io/occupancy_mapping.hpp"
#include "amr/maps/ray_casting.hpp"
#include "amr/io/rawlog_writer.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/maps/mrpt_conversion.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {
template <class F>
double bestMs(int reps, F f) {
  double best = 1e300;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}
void row(const char* what, double ours, double mrpt, const char* unit = "ms") {
  std::printf("| %-52s | %10.2f %s | %10.2f %s | %6.2fx |\n", what, ours, unit, mrpt, unit, mrpt / ours);
}
}  // namespace

int main() {
  const fs::path ds = fs::path(AMR_SOURCE_DIR) / "datasets";
  const fs::path tmp = fs::temp_directory_path() / "amr_bench_io";
  fs::create_directories(tmp);
  std::printf("| task | amr | MRPT | MRPT/amr |\n|---|---|---|---|\n");

  // 1. Reading a rawlog: our streaming reader vs CRawlog::loadFromRawLogFile.
  const auto laserLog = ds / "office_laser.rawlog";
  size_t n1 = 0, n2 = 0;
  const double ours1 = bestMs(5, [&] { n1 = io::readRawlog(laserLog).size(); });
  const double mrpt1 = bestMs(5, [&] {
    mrpt::obs::CRawlog r;
    r.loadFromRawLogFile(laserLog.string());
    n2 = r.size();
  });
  row("read office_laser.rawlog (600 steps x 361 beams)", ours1, mrpt1);

  // 2. Simulating 361-beam scans on the office map: RayCaster vs laserScanSimulator.
  const auto map = maps::loadMap(ds / ".." / "maps" / "office.yaml");
  const maps::RayCaster caster(map);
  mrpt::maps::COccupancyGridMap2D mg;
  maps::toMrpt(map, mg);
  const auto gt = readTum(ds / "office_laser.gt.tum");
  double sink = 0;
  const double ours2 = bestMs(3, [&] {
    for (const auto& p : gt)
      for (int b = 0; b < 361; ++b) sink += caster.range(p.pose.x, p.pose.y, p.pose.yaw - kPi / 2 + b * kPi / 360, 30);
  });
  const double mrpt2 = bestMs(3, [&] {
    mrpt::obs::CObservation2DRangeScan sc;
    sc.aperture = float(kPi);
    sc.maxRange = 30;
    for (const auto& p : gt) {
      mg.laserScanSimulator(sc, mrpt::poses::CPose2D(p.pose.x, p.pose.y, p.pose.yaw), 0.5f, 361);
      sink += sc.getScanRange(0);
    }
  });
  row("simulate 600 scans x 361 beams on office (20x12 m)", ours2, mrpt2);

  // 3. Known-pose mapping of the Intel log (when the shared dataset is present).
  const fs::path intel = fs::path(AMR_SHARED_DATASETS) / "radish-carmen-corrected-logs/intel-corrected.log.gz";
  if (fs::exists(intel)) {
    const auto log = io::importCarmen(intel);
    std::vector<Pose2> poses;
    for (const auto& r : log.reference) poses.push_back(r.pose);
    io::OccupancyMappingOptions opt;
    opt.resolution = 0.05;
    opt.maxRange = 15;
    maps::OccupancyGrid ours;
    const double ours3 = bestMs(3, [&] { ours = io::buildOccupancyMap(log.steps, poses, opt); });
    // MRPT: the same scans and poses into a COccupancyGridMap2D of the same extent.
    io::RawlogWriter w(tmp / "intel.rawlog");
    for (const auto& s : log.steps) w.write(s);
    w.commit();
    mrpt::obs::CRawlog raw;
    raw.loadFromRawLogFile((tmp / "intel.rawlog").string());
    std::vector<mrpt::obs::CObservation2DRangeScan::Ptr> scans;
    for (size_t i = 0; i < raw.size(); ++i)
      if (raw.getType(i) == mrpt::obs::CRawlog::etSensoryFrame)
        scans.push_back(raw.getAsObservations(i)->getObservationByClass<mrpt::obs::CObservation2DRangeScan>());
    double xmin, ymin, xmax, ymax;
    ours.bounds(xmin, ymin, xmax, ymax);
    mrpt::maps::COccupancyGridMap2D theirs;
    const double mrpt3 = bestMs(3, [&] {
      theirs.setSize(float(xmin), float(xmax), float(ymin), float(ymax), 0.05f);
      theirs.insertionOptions.maxDistanceInsertion = 15;
      for (size_t k = 0; k < scans.size(); ++k)
        theirs.insertObservation(*scans[k], mrpt::poses::CPose3D(poses[k].x, poses[k].y, 0, poses[k].yaw, 0, 0));
    });
    row("map Intel, 910 scans, 0.05 m, beams <= 15 m", ours3, mrpt3);
    // Sharpness of both maps by the same yardstick (MRPT's map thresholded like ours: p >= 0.65).
    auto mrptGrid = maps::fromMrpt(theirs);
    for (auto& c : mrptGrid.cells())
      if (c >= 0) c = c >= 65 ? maps::OccupancyGrid::kOccupied : c <= 35 ? maps::OccupancyGrid::kFree : maps::OccupancyGrid::kUnknown;
    std::printf("| %-52s | %10.1f %%  | %10.1f %%  |        |\n", "Intel endpoints on occupied cells (<= 15 m)",
                100 * io::endpointHitRatio(ours, log.steps, poses, 15),
                100 * io::endpointHitRatio(mrptGrid, log.steps, poses, 15));
  } else {
    std::printf("(Intel log not found at %s: mapping rows skipped)\n", intel.c_str());
  }
  std::printf("\n(steps read: %zu / %zu entries; checksum %g)\n", n1, n2, sink);
  return 0;
}
