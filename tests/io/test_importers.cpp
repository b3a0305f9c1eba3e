#include <gtest/gtest.h>

#include "amr_test_util.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <mrpt/obs/CRawlog.h>

#include "amr/core/tum.hpp"
#include "amr/io/importers.hpp"
#include "amr/io/occupancy_mapping.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/io/rawlog_writer.hpp"
#include "amr/maps/map_io.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {
const fs::path kShared = amr::test::sharedDatasets();
const fs::path kIntel = kShared / "radish-carmen-corrected-logs/intel-corrected.log.gz";
const fs::path kMrclam6 = kShared / "mrclam-utias/MRCLAM_Dataset6";
const fs::path kVictoria = kShared / "victoria-park/victoria_park_isam.txt";
fs::path tmpDir() { return amr::test::scratchDir("import"); }
int run(const std::string& tool, const std::string& args, std::string* err = nullptr) {
  const auto e = tmpDir() / "stderr.txt";
  const int rc =
      std::system((std::string(AMR_BIN_DIR) + "/" + tool + " " + args + " > /dev/null 2> " + e.string()).c_str());
  if (err) {
    std::ifstream in(e);
    *err = {std::istreambuf_iterator<char>(in), {}};
  }
  return WEXITSTATUS(rc);
}
/// `dst` with a symbolic link to every file of `src` except those whose name starts with `skip`.
fs::path linkedCopyWithout(const fs::path& src, const fs::path& dst, const std::string& skip) {
  fs::create_directories(dst);
  for (const auto& e : fs::directory_iterator(src))
    if (e.path().filename().string().rfind(skip, 0) != 0 && !fs::exists(dst / e.path().filename()))
      fs::create_symlink(e.path(), dst / e.path().filename());
  return dst;
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
}  // namespace

TEST(CarmenImport, IntelScansOdometryAndSharpMap) {
  if (!fs::exists(kIntel)) GTEST_SKIP() << "dataset not found at " << kIntel;
  const auto d = tmpDir();
  const auto out = d / "intel.rawlog";
  ASSERT_EQ(run("amr-import", "carmen " + kIntel.string() + " -o " + out.string()), 0);
  const auto steps = io::readRawlog(out);
  const auto ref = readTum(d / "intel.ref.tum");
  ASSERT_EQ(steps.size(), 910u);  // = the log's FLASER count
  ASSERT_EQ(ref.size(), 910u);
  size_t scans = 0;
  for (const auto& s : steps) scans += s.scans.size();
  EXPECT_EQ(scans, 910u);
  EXPECT_EQ(steps[0].scans[0].ranges.size(), 180u);
  // Odometry increments come from the ODOM lines, not from the corrected poses: they differ from
  // the reference increments by the SLAM correction (SOURCE.md: mean 0.059 m).
  std::vector<double> diff;
  for (size_t k = 1; k < steps.size(); ++k) {
    const Pose2 r = ref[k - 1].pose.between(ref[k].pose);
    const Pose2& o = steps[k].odometry->delta;
    diff.push_back(std::hypot(r.x - o.x, r.y - o.y));
  }
  double mean = 0;
  for (double x : diff) mean += x / double(diff.size());
  std::cout << "intel: mean |odometry - reference increment| " << mean << " m\n";
  EXPECT_GT(mean, 0.01);
  EXPECT_LT(mean, 0.15);
  // amr-map from-rawlog with the reference poses: a sharp map. Reprojected beams from the
  // reference poses land on occupied cells for >= 90 % of the valid beams.
  const auto mapFile = d / "intel_map.yaml";
  ASSERT_EQ(run("amr-map",
                "from-rawlog " + out.string() + " --poses " + (d / "intel.ref.tum").string() + " -o " +
                    mapFile.string() + " --resolution 0.05"),
            0);
  const auto map = maps::loadMap(mapFile);
  std::vector<Pose2> poses;
  for (const auto& r : ref) poses.push_back(r.pose);
  const double hit = io::endpointHitRatio(map, steps, poses);
  std::cout << "intel: endpoints on occupied cells " << hit * 100 << " % (" << map.width() << " x " << map.height()
            << " cells)\n";
  EXPECT_GE(hit, 0.90);
  // The beam convention matters: mirrored beams do not fit the map at all.
  auto mirrored = steps;
  for (auto& s : mirrored)
    for (auto& sc : s.scans) {
      sc.angleStart = -sc.angleStart;
      sc.angleIncrement = -sc.angleIncrement;
    }
  EXPECT_LT(io::endpointHitRatio(map, mirrored, poses), 0.3);
}

TEST(CarmenImport, SyntheticOdometryResetAndRearLaser) {
  const auto f = tmpDir() / "synthetic.log";
  std::ofstream(f) << "# synthetic\n"
                      "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
                      "ODOM 0 0 0 0 0 0 1.0 h 1.0\n"
                      "ODOM 1 0 0 0 0 0 1.5 h 1.5\n"
                      "FLASER 3 1 2 50 0.9 0.1 0.05 0.9 0.1 0.05 1.5 h 1.5\n"
                      "ODOM 0.9 0.1 0.05 0 0 0 0 h 0\n"
                      "ODOM 1.9 0.1 0.05 0 0 0 2.0 h 2.0\n"
                      "RLASER 3 4 5 6 0 0 0 0 0 0 2.0 h 2.0\n"
                      "FLASER 4 1 1 1 1 1.95 0.12 0.06 1.95 0.12 0.06 2.1 h 2.1\n";
  const auto log = io::importCarmen(f);
  ASSERT_EQ(log.steps.size(), 2u);
  // Step 0: the ODOM lines before the first scan moved 1 m straight.
  EXPECT_NEAR(log.steps[0].odometry->delta.x, 1.0, 1e-12);
  EXPECT_NEAR(log.steps[0].odometry->delta.y, 0.0, 1e-12);
  // Step 1: from the re-based pose (0.9, 0.1, 0.05) 1 m along world x, i.e. in the robot frame
  // (cos 0.05, -sin 0.05); the jump of the timestamp-0 line is not motion.
  EXPECT_NEAR(log.steps[1].odometry->delta.x, std::cos(0.05), 1e-12);
  EXPECT_NEAR(log.steps[1].odometry->delta.y, -std::sin(0.05), 1e-12);
  EXPECT_NEAR(log.steps[1].odometry->delta.yaw, 0.0, 1e-12);
  // Beams: 3 (odd) -> -90, 0, +90 deg; the largest reading (50) is no-return.
  const auto& s0 = log.steps[0].scans.at(0);
  EXPECT_NEAR(s0.angleStart, -kPi / 2, 1e-12);
  EXPECT_NEAR(s0.angleIncrement, kPi / 2, 1e-12);
  EXPECT_EQ(s0.valid[0], 1);
  EXPECT_EQ(s0.valid[2], 0);
  // 4 beams (even) -> step 180/4 deg from -90.
  ASSERT_EQ(log.steps[1].scans.size(), 2u);
  EXPECT_NEAR(log.steps[1].scans[0].angleIncrement, kPi / 4, 1e-12);
  EXPECT_NEAR(log.steps[1].scans[1].sensorPose.yaw, kPi, 1e-12);  // the rear laser
  ASSERT_EQ(log.reference.size(), 2u);
  EXPECT_NEAR(log.reference[1].pose.x, 1.95, 1e-12);
  EXPECT_NEAR(log.reference[1].t, 2.1, 1e-12);
}

TEST(CarmenImport, BadLinesExitTwoNamingFileAndLine) {
  const auto d = tmpDir();
  const auto bad = d / "bad.log";
  std::ofstream(bad) << "# CARMEN\nODOM 0 0 0 0 0 0 1.0 host 1.0\nFLASER 5 1 2 3 4 5 0 0 0 0 0\n";
  std::string err;
  EXPECT_EQ(run("amr-import", "carmen " + bad.string() + " -o " + (d / "bad.rawlog").string(), &err), 2);
  EXPECT_NE(err.find("bad.log:3"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "bad.rawlog"));
  std::ofstream(bad) << "ODOM 0 0 zero 0 0 0 1.0 host 1.0\n";
  EXPECT_EQ(run("amr-import", "carmen " + bad.string() + " -o " + (d / "bad.rawlog").string(), &err), 2);
  EXPECT_NE(err.find("bad.log:1"), std::string::npos) << err;
}

TEST(MrclamImport, Dataset6Robot1ReplaysFromGroundTruth) {
  if (!fs::exists(kMrclam6)) GTEST_SKIP() << "dataset not found at " << kMrclam6;
  const auto d = tmpDir();
  const auto out = d / "mrclam6_r1.rawlog";
  ASSERT_EQ(run("amr-import", "mrclam " + kMrclam6.string() + " --robot 1 -o " + out.string()), 0);
  // MRPT itself reads it.
  mrpt::obs::CRawlog raw;
  ASSERT_TRUE(raw.loadFromRawLogFile(out.string()));
  const auto steps = io::readRawlog(out);
  EXPECT_EQ(raw.size(), 2 * steps.size());  // action + sensory frame per step
  const auto gt = readTum(d / "mrclam6_r1.gt.tum");
  const auto lms = io::readLandmarksCsv(d / "mrclam6_r1.landmarks.csv");
  ASSERT_EQ(lms.size(), 15u);
  const auto at = io::posesAtSteps(steps, gt, 1e-6);
  std::vector<double> dr, db;
  for (size_t k = 0; k < steps.size(); ++k) {
    if (!at[k]) continue;
    for (const auto& sc : steps[k].landmarks)
      for (const auto& m : sc.items) {
        const auto it = std::find_if(lms.begin(), lms.end(), [&](const io::Landmark& l) { return l.id == m.id; });
        ASSERT_NE(it, lms.end()) << "id " << m.id;
        const Pose2 rel = at[k]->between({it->x, it->y, 0});
        dr.push_back(std::abs(m.range - std::hypot(rel.x, rel.y)));
        db.push_back(std::abs(wrapAngle(m.bearing - std::atan2(rel.y, rel.x))));
      }
  }
  std::cout << "mrclam6 robot1: " << dr.size() << " landmark measurements, median |range residual| " << median(dr)
            << " m, median |bearing residual| " << median(db) << " rad\n";
  EXPECT_GT(dr.size(), 1000u);
  EXPECT_LE(median(dr), 0.1);
  EXPECT_LE(median(db), 0.05);
}

// --ids unknown: the same measurements, every id -1 (MRPT's INVALID_LANDMARK_ID, so kf-slam associates them).
TEST(MrclamImport, UnknownIdsKeepTheMeasurementsWithoutIds) {
  if (!fs::exists(kMrclam6)) GTEST_SKIP() << "dataset not found at " << kMrclam6;
  io::MrclamOptions known, unknown;
  known.robot = unknown.robot = 2;
  unknown.knownIds = false;
  const auto a = io::importMrclam(kMrclam6, known), b = io::importMrclam(kMrclam6, unknown);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  size_t n = 0;
  for (size_t k = 0; k < a.steps.size(); ++k)
    for (size_t i = 0; i < a.steps[k].landmarks.size(); ++i) {
      const auto &x = a.steps[k].landmarks[i].items, &y = b.steps[k].landmarks[i].items;
      ASSERT_EQ(x.size(), y.size());
      for (size_t j = 0; j < x.size(); ++j, ++n) {
        EXPECT_GE(x[j].id, 6);
        EXPECT_EQ(y[j].id, -1);
        EXPECT_EQ(x[j].range, y[j].range);
        EXPECT_EQ(x[j].bearing, y[j].bearing);
      }
    }
  EXPECT_EQ(n, 3239u);  // robot 2's landmark measurements inside its odometry span
  std::string err;
  EXPECT_EQ(run("amr-import", "mrclam " + kMrclam6.string() + " --ids maybe -o " + (tmpDir() / "i.rawlog").string(), &err), 2);
}

TEST(MrclamImport, MissingFileExitTwo) {
  if (!fs::exists(kMrclam6)) GTEST_SKIP() << "dataset not found at " << kMrclam6;
  const auto d = linkedCopyWithout(kMrclam6, tmpDir() / "partial", "Robot1_Odometry");
  std::string err;
  EXPECT_EQ(run("amr-import", "mrclam " + d.string() + " --robot 1 -o " + (tmpDir() / "p.rawlog").string(), &err), 2);
  EXPECT_NE(err.find("Robot1_Odometry.dat"), std::string::npos) << err;
}

// Several public copies of MRCLAM Datasets 1-5, 8 and 9 lack the large RobotN_Groundtruth.dat: the import goes on
// without Vicon (no reference poses, no .gt.tum, a warning), the same steps and observations as with it.
TEST(MrclamImport, WithoutViconTheStepsStayAndNoReferenceIsWritten) {
  if (!fs::exists(kMrclam6)) GTEST_SKIP() << "dataset not found at " << kMrclam6;
  const auto d = linkedCopyWithout(kMrclam6, tmpDir() / "no_vicon", "Robot1_Groundtruth");
  io::MrclamOptions o;
  const auto with = io::importMrclam(kMrclam6, o), without = io::importMrclam(d, o);
  EXPECT_FALSE(with.reference.empty());
  EXPECT_TRUE(without.reference.empty());
  ASSERT_EQ(without.steps.size(), with.steps.size());
  EXPECT_EQ(without.dropped, with.dropped);
  ASSERT_EQ(without.notes.size(), 1u);
  EXPECT_NE(without.notes[0].find("Robot1_Groundtruth.dat"), std::string::npos);
  std::string err;
  const auto out = tmpDir() / "nv.rawlog";
  fs::create_directories(out.parent_path());
  { std::ofstream(tmpDir() / "nv.gt.tum") << "0 0 0 0 0 0 0 1\n"; }  // a stale reference from an earlier import
  EXPECT_EQ(run("amr-import", "mrclam " + d.string() + " --robot 1 -o " + out.string(), &err), 0) << err;
  EXPECT_NE(err.find("no Vicon reference"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(tmpDir() / "nv.gt.tum"));
  EXPECT_TRUE(fs::exists(tmpDir() / "nv.landmarks.csv"));
}

TEST(VictoriaParkImport, GraphToSteps) {
  if (!fs::exists(kVictoria)) GTEST_SKIP() << "dataset not found at " << kVictoria;
  const auto log = io::importVictoriaPark(kVictoria);
  EXPECT_EQ(log.steps.size(), 6969u);  // 6968 ODOMETRY edges + the first pose
  size_t obs = 0;
  for (const auto& s : log.steps)
    for (const auto& l : s.landmarks) obs += l.items.size();
  EXPECT_EQ(obs, 3640u);
  // LANDMARK 4 5 11.5387 -3.2007: pose 4 is step 4.
  ASSERT_EQ(log.steps[4].landmarks.size(), 1u);
  const auto& m = log.steps[4].landmarks[0].items[0];
  EXPECT_EQ(m.id, 5);
  EXPECT_NEAR(m.range, std::hypot(11.5387, -3.2007), 1e-9);
  EXPECT_NEAR(m.bearing, std::atan2(-3.2007, 11.5387), 1e-9);
  EXPECT_NEAR(log.steps[1].odometry->delta.x, 0.000985144, 1e-12);
  EXPECT_NEAR((*log.steps[1].odometry->covariance)(0, 0), 1e-4, 1e-15);
  // Through the app and back.
  const auto d = tmpDir();
  ASSERT_EQ(run("amr-import", "victoria-park " + kVictoria.string() + " -o " + (d / "vp.rawlog").string()), 0);
  const auto steps = io::readRawlog(d / "vp.rawlog");
  ASSERT_EQ(steps.size(), 6969u);
  EXPECT_NEAR((*steps[1].odometry->covariance)(2, 2), 4e-6, 1e-12);
  EXPECT_EQ(steps[4].landmarks.at(0).items.at(0).id, 5);
  // Every step carries one (possibly empty) range-bearing observation, as MRPT's kf-slam requires.
  size_t empty = 0;
  for (const auto& s : steps) {
    ASSERT_EQ(s.landmarks.size(), 1u);
    empty += s.landmarks[0].items.empty();
  }
  EXPECT_GT(empty, 3000u);
}

TEST(FromRawlog, TruncatedRawlogNeedsAllowTruncated) {
  const auto d = tmpDir();
  // A small laser log in a room, written plain so it can be cut.
  maps::OccupancyGrid room(100, 80, 0.05, {0, 0, 0}, maps::OccupancyGrid::kFree);
  for (int c = 0; c < 100; ++c)
    for (int r = 0; r < 80; ++r)
      if (c < 2 || r < 2 || c >= 98 || r >= 78) room.at(c, r) = maps::OccupancyGrid::kOccupied;
  io::LaserSimOptions o;
  o.steps = 40;
  o.rangeStd = 0;
  const auto sim = io::simulateLaser(room, o);
  {
    io::RawlogWriter w(d / "room.rawlog", io::RawlogFormat::SensoryFrames, 0);
    for (const auto& s : sim.steps) w.write(s);
    w.commit();
  }
  writeTum(d / "room.gt.tum", sim.truth);
  std::ifstream in(d / "room.rawlog", std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  std::ofstream(d / "cut.rawlog", std::ios::binary) << bytes.substr(0, bytes.size() / 2 + 7);
  const std::string args = " --poses " + (d / "room.gt.tum").string() + " --resolution 0.05 -o ";
  std::string err;
  EXPECT_EQ(run("amr-map", "from-rawlog " + (d / "cut.rawlog").string() + args + (d / "m1.yaml").string(),
                &err),
            2);
  EXPECT_NE(err.find("cut.rawlog"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "m1.yaml"));
  EXPECT_EQ(run("amr-map", "from-rawlog " + (d / "cut.rawlog").string() + args +
                                                (d / "m2.yaml").string() + " --allow-truncated",
                &err),
            0);
  EXPECT_NE(err.find("warning"), std::string::npos) << err;
  // The full log maps the room's walls where they are.
  ASSERT_EQ(run("amr-map", "from-rawlog " + (d / "room.rawlog").string() + args + (d / "m3.yaml").string()), 0);
  const auto m = maps::loadMap(d / "m3.yaml");
  std::vector<Pose2> poses;
  for (const auto& p : sim.truth) poses.push_back(p.pose);
  EXPECT_GE(io::endpointHitRatio(m, sim.steps, poses), 0.97);
  // Cells of the true walls that the map calls occupied vs free space called occupied.
  size_t wallOk = 0, wallSeen = 0, freeBad = 0, freeSeen = 0;
  for (int c = 0; c < m.width(); ++c)
    for (int r = 0; r < m.height(); ++r) {
      double x, y;
      m.cellCenter(c, r, x, y);
      int rc, rr;
      room.worldToCell(x, y, rc, rr);
      if (!room.inside(rc, rr) || m.isUnknown(c, r)) continue;
      if (room.isOccupied(rc, rr)) {
        ++wallSeen;
        wallOk += m.isOccupied(c, r);
      } else {
        // Free cells touching a wall may hold endpoints (the wall surface is their border).
        bool nearWall = false;
        for (int dc = -1; dc <= 1; ++dc)
          for (int dr = -1; dr <= 1; ++dr)
            nearWall |= room.inside(rc + dc, rr + dr) && room.isOccupied(rc + dc, rr + dr);
        if (nearWall) continue;
        ++freeSeen;
        freeBad += m.isOccupied(c, r);
      }
    }
  EXPECT_GT(freeSeen, 2000u);
  EXPECT_LT(double(freeBad) / double(freeSeen), 0.01);
  EXPECT_GT(double(wallOk) / double(std::max<size_t>(1, wallSeen)), 0.5);
}
