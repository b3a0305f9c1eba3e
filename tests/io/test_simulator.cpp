#include <gtest/gtest.h>

#include "amr_test_util.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "amr/core/tum.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/maps/ray_casting.hpp"
#include "amr/io/simulator.hpp"
#include "amr/maps/distance_transform.hpp"
#include "amr/maps/map_io.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {
fs::path tmpDir() { return amr::test::scratchDir("sim"); }
/// 12 x 8 m room (0.05 m cells) with walls, a pillar and a partition with a door.
maps::OccupancyGrid room() {
  maps::OccupancyGrid g(240, 160, 0.05, {-1, -2, 0}, maps::OccupancyGrid::kFree);
  for (int c = 0; c < g.width(); ++c)
    for (int r = 0; r < g.height(); ++r) {
      double x, y;
      g.cellCenter(c, r, x, y);
      const bool wall = c < 2 || r < 2 || c >= g.width() - 2 || r >= g.height() - 2;
      const bool pillar = std::hypot(x - 2, y - 1) < 0.6;
      const bool partition = std::abs(x - 6) < 0.1 && !(y > 2.0 && y < 3.4);
      if (wall || pillar || partition) g.at(c, r) = maps::OccupancyGrid::kOccupied;
    }
  return g;
}
std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
}  // namespace

TEST(RayCasting, AxisAndDiagonal) {
  maps::OccupancyGrid g(100, 100, 0.1, {0, 0, 0}, maps::OccupancyGrid::kFree);
  for (int r = 0; r < 100; ++r) g.at(80, r) = maps::OccupancyGrid::kOccupied;  // wall x in [8, 8.1)
  const maps::RayCaster rc(g);
  EXPECT_NEAR(rc.range(1.05, 5.0, 0.0, 30), 6.95, 1e-9);
  EXPECT_NEAR(rc.range(1.05, 5.0, deg2rad(30), 30), 6.95 / std::cos(deg2rad(30)), 1e-9);
  EXPECT_NEAR(rc.range(1.05, 5.0, kPi, 30), 30, 1e-9);  // leaves the grid: no hit
  EXPECT_NEAR(rc.range(1.05, 5.0, 0.0, 3), 3, 1e-9);
  EXPECT_NEAR(rc.range(8.05, 5.0, 0.0, 3), 0, 1e-9);
}

TEST(Simulator, LaserTourIsCollisionFreeAndSensorsMatchTruth) {
  const auto map = room();
  const maps::RayCaster caster(map);
  io::LaserSimOptions o;
  o.steps = 400;
  o.seed = 7;
  o.sensorPose = {0.1, 0.0, 0.0};
  const auto log = io::simulateLaser(map, o);
  ASSERT_EQ(log.steps.size(), 400u);
  ASSERT_EQ(log.truth.size(), 400u);
  // Collision-free: every true pose keeps > 0.15 m from obstacles.
  const auto df = maps::euclideanDistanceTransform(maps::obstacleMask(map, true), map.width(), map.height());
  double len = 0, minClear = 1e9;
  for (size_t i = 0; i < log.truth.size(); ++i) {
    int c, r;
    map.worldToCell(log.truth[i].pose.x, log.truth[i].pose.y, c, r);
    ASSERT_TRUE(map.inside(c, r));
    minClear = std::min(minClear, double(df.at(c, r)) * map.resolution());
    if (i) len += std::hypot(log.truth[i].pose.x - log.truth[i - 1].pose.x, log.truth[i].pose.y - log.truth[i - 1].pose.y);
  }
  EXPECT_GT(minClear, 0.15);
  EXPECT_GT(len, 20.0);  // it moves (0.5 m/s * 0.2 s per step, minus turns)
  // Odometry noise: residuals of the increments have the configured std.
  double sx = 0, syaw = 0;
  for (size_t i = 1; i < log.steps.size(); ++i) {
    const Pose2 d = log.truth[i - 1].pose.between(log.truth[i].pose);
    const auto& inc = log.steps[i].odometry->delta;
    sx += (inc.x - d.x) * (inc.x - d.x) + (inc.y - d.y) * (inc.y - d.y);
    syaw += wrapAngle(inc.yaw - d.yaw) * wrapAngle(inc.yaw - d.yaw);
  }
  const double n = double(log.steps.size() - 1);
  EXPECT_NEAR(std::sqrt(sx / (2 * n)), o.odo.stdXY, 0.1 * o.odo.stdXY);
  EXPECT_NEAR(std::sqrt(syaw / n), o.odo.stdYaw, 0.1 * o.odo.stdYaw);
  // Scans: the range residual against a noise-free cast from the truth has the configured std.
  double ss = 0;
  size_t m = 0;
  for (size_t i = 0; i < log.steps.size(); i += 10) {
    const auto& sc = log.steps[i].scans.at(0);
    const Pose2 s = log.truth[i].pose.compose(sc.sensorPose);
    for (size_t b = 0; b < sc.ranges.size(); ++b) {
      if (!sc.valid[b]) continue;
      const double r = caster.range(s.x, s.y, s.yaw + sc.angleStart + double(b) * sc.angleIncrement, 30);
      ss += (sc.ranges[b] - r) * (sc.ranges[b] - r);
      ++m;
    }
  }
  ASSERT_GT(m, 10000u);
  EXPECT_NEAR(std::sqrt(ss / double(m)), o.rangeStd, 0.1 * o.rangeStd);
}

TEST(Simulator, LandmarkObservationsMatchTruth) {
  const double area[4] = {0, 20, 0, 15};
  io::Rng rng(3);
  const auto lms = io::randomLandmarks(30, area, rng);
  io::LandmarkSimOptions o;
  o.steps = 300;
  o.seed = 5;
  const auto log = io::simulateLandmarks(lms, area, o);
  double sr = 0, sb = 0;
  size_t n = 0;
  for (size_t i = 0; i < log.steps.size(); ++i)
    for (const auto& m : log.steps[i].landmarks.at(0).items) {
      ASSERT_GE(m.id, 0);
      const Pose2 rel = log.truth[i].pose.between({lms[size_t(m.id)].x, lms[size_t(m.id)].y, 0});
      const double r = std::hypot(rel.x, rel.y), b = std::atan2(rel.y, rel.x);
      EXPECT_LE(r, o.maxRange);
      sr += (m.range - r) * (m.range - r);
      sb += wrapAngle(m.bearing - b) * wrapAngle(m.bearing - b);
      ++n;
    }
  ASSERT_GT(n, 500u);
  EXPECT_NEAR(std::sqrt(sr / double(n)), o.rangeStd, 0.1 * o.rangeStd);
  EXPECT_NEAR(std::sqrt(sb / double(n)), o.bearingStd, 0.1 * o.bearingStd);
}

// The app: same seed, same bytes; the rawlog reads back with the stored covariance; bad input exits 2.
TEST(SimulateApp, SameSeedSameBytes) {
  const auto d = tmpDir();
  const auto mapFile = d / "room.yaml";
  maps::saveMap(room(), d / "room.png");
  const std::string bin = std::string(AMR_BIN_DIR) + "/amr-simulate";
  auto run = [&](const std::string& out, int seed, const std::string& extra = "") {
    const std::string cmd = bin + " laser --map " + mapFile.string() + " --steps 60 --seed " + std::to_string(seed) +
                            " -o " + (d / out).string() + " --log-dir " + (d / (out + ".log")).string() + " " +
                            extra + " > /dev/null";
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(run("a.rawlog", 4), 0);
  ASSERT_EQ(run("b.rawlog", 4), 0);
  ASSERT_EQ(run("c.rawlog", 5), 0);
  EXPECT_EQ(slurp(d / "a.rawlog"), slurp(d / "b.rawlog"));
  EXPECT_EQ(slurp(d / "a.gt.tum"), slurp(d / "b.gt.tum"));
  EXPECT_NE(slurp(d / "a.rawlog"), slurp(d / "c.rawlog"));
  const auto steps = io::readRawlog(d / "a.rawlog");
  const auto gt = readTum(d / "a.gt.tum");
  ASSERT_EQ(steps.size(), 60u);
  ASSERT_EQ(gt.size(), 60u);
  ASSERT_TRUE(steps[5].odometry && steps[5].odometry->covariance);
  EXPECT_NEAR((*steps[5].odometry->covariance)(0, 0), 0.02 * 0.02, 1e-3 * 0.02 * 0.02);
  EXPECT_NEAR((*steps[5].odometry->covariance)(2, 2), std::pow(deg2rad(0.5), 2), 1e-3 * std::pow(deg2rad(0.5), 2));
  EXPECT_NEAR(steps[5].t, gt[5].t, 1e-6);
  // Obs layout and landmarks mode.
  ASSERT_EQ(run("o.rawlog", 4, "--format obs"), 0);
  EXPECT_EQ(io::readRawlog(d / "o.rawlog").size(), 60u);
  const std::string lcmd = bin + " landmarks --random 20 --area 0,10,0,10 --steps 50 -o " + (d / "l.rawlog").string() +
                           " > /dev/null";
  ASSERT_EQ(std::system(lcmd.c_str()), 0);
  EXPECT_EQ(io::readLandmarksCsv(d / "l.landmarks.csv").size(), 20u);
  // Bad input: exit status 2.
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " laser --map /nonexistent.yaml -o " + (d / "x.rawlog").string() +
                                     " 2> /dev/null").c_str())),
            2);
}

// The bundled datasets are what datasets/README.md says: regenerating one reproduces its bytes.
TEST(BundledDatasets, ReadBackAndRegenerate) {
  const fs::path ds = fs::path(AMR_SOURCE_DIR) / "datasets";
  const auto laser = io::readRawlog(ds / "office_laser.rawlog");
  const auto gt = readTum(ds / "office_laser.gt.tum");
  ASSERT_EQ(laser.size(), 600u);
  ASSERT_EQ(gt.size(), 600u);
  EXPECT_EQ(laser[10].scans.at(0).ranges.size(), 361u);
  EXPECT_EQ(io::readRawlog(ds / "office_laser_obs.rawlog").size(), 200u);
  // The scans agree with the map from the true poses.
  const auto map = maps::loadMap(fs::path(AMR_SOURCE_DIR) / "maps" / "office.yaml");
  const maps::RayCaster caster(map);
  double ss = 0;
  size_t n = 0;
  for (size_t k = 0; k < laser.size(); k += 25) {
    const auto& sc = laser[k].scans[0];
    const Pose2 s = gt[k].pose.compose(sc.sensorPose);
    for (size_t b = 0; b < sc.ranges.size(); ++b)
      if (sc.valid[b]) {
        const double r = caster.range(s.x, s.y, s.yaw + sc.angleStart + double(b) * sc.angleIncrement, 30);
        ss += (sc.ranges[b] - r) * (sc.ranges[b] - r);
        ++n;
      }
  }
  EXPECT_NEAR(std::sqrt(ss / double(n)), 0.01, 0.002);
  const auto d = tmpDir();
  const std::string cmd = std::string(AMR_BIN_DIR) + "/amr-simulate landmarks --random 40 --area 0,20,0,14 --steps 600 " +
                          "--seed 3 -o " + (d / "landmarks.rawlog").string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(slurp(d / "landmarks.rawlog"), slurp(ds / "landmarks.rawlog"));
  EXPECT_EQ(slurp(d / "landmarks.gt.tum"), slurp(ds / "landmarks.gt.tum"));
  EXPECT_EQ(slurp(d / "landmarks.landmarks.csv"), slurp(ds / "landmarks.landmarks.csv"));
  // The laser dataset drives a tour planned by the project's graph search (amr/core/graph_search.hpp).
  const std::string cmdLaser = std::string(AMR_BIN_DIR) + "/amr-simulate laser --map " +
                               (fs::path(AMR_SOURCE_DIR) / "maps" / "office.yaml").string() +
                               " --steps 600 --seed 1 -o " + (d / "office_laser.rawlog").string() + " > /dev/null";
  ASSERT_EQ(std::system(cmdLaser.c_str()), 0);
  EXPECT_EQ(slurp(d / "office_laser.rawlog"), slurp(ds / "office_laser.rawlog"));
  EXPECT_EQ(slurp(d / "office_laser.gt.tum"), slurp(ds / "office_laser.gt.tum"));
}
