#include <gtest/gtest.h>

#include "amr_test_util.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <zlib.h>

#include "amr/core/error.hpp"
#include "amr/io/planarity.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/io/rawlog_writer.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {
const fs::path kMrpt = "/usr/share/mrpt/datasets";
fs::path tmpDir() { return amr::test::scratchDir("io"); }
}  // namespace

TEST(RawlogReader, LocalizationDemo) {
  const auto f = kMrpt / "localization_demo.rawlog";
  if (!fs::exists(f)) GTEST_SKIP() << "MRPT dataset not found at " << f;
  const auto steps = io::readRawlog(f);
  size_t scans = 0, odo = 0;
  double dist = 0;
  for (const auto& s : steps) {
    scans += s.scans.size();
    if (s.odometry) {
      ++odo;
      dist += std::hypot(s.odometry->delta.x, s.odometry->delta.y);
      ASSERT_TRUE(s.odometry->covariance.has_value());
    }
    for (const auto& sc : s.scans) {
      ASSERT_GT(sc.ranges.size(), 10u);
      EXPECT_EQ(sc.ranges.size(), sc.valid.size());
      EXPECT_NEAR(std::abs(sc.angleIncrement) * double(sc.ranges.size() - 1), kPi, 0.05);
    }
  }
  std::cout << "localization_demo: " << steps.size() << " steps, " << scans << " scans, odometry " << dist << " m\n";
  EXPECT_EQ(steps.size(), 37u);
  EXPECT_EQ(odo, steps.size());
  EXPECT_GE(scans, steps.size());
  EXPECT_NEAR(dist, 13.0, 0.1);
}

TEST(RawlogReader, KfSlamDemo) {
  const auto f = kMrpt / "kf-slam_demo.rawlog";
  if (!fs::exists(f)) GTEST_SKIP() << "MRPT dataset not found at " << f;
  const auto steps = io::readRawlog(f);
  size_t obs = 0, withId = 0;
  for (const auto& s : steps)
    for (const auto& l : s.landmarks)
      for (const auto& m : l.items) {
        ++obs;
        withId += m.id >= 0;
        EXPECT_GT(m.range, 0);
        EXPECT_LE(std::abs(m.bearing), kPi);
      }
  std::cout << "kf-slam_demo: " << steps.size() << " steps, " << obs << " range-bearing observations (" << withId
            << " with an id)\n";
  EXPECT_EQ(withId, obs);  // kf-slam_demo's landmarks carry their ids
  EXPECT_GT(steps.size(), 50u);
  EXPECT_GT(obs, 100u);
}

TEST(RawlogReader, ThreeDActionsGivePlanarOdometry) {
  const auto f = kMrpt / "kf-slam_6D_demo.rawlog";
  if (!fs::exists(f)) GTEST_SKIP() << "MRPT dataset not found at " << f;
  const auto steps = io::readRawlog(f);
  size_t odo = 0, cov = 0;
  for (const auto& s : steps) {
    odo += s.odometry.has_value();
    cov += s.odometry && s.odometry->covariance;
  }
  EXPECT_EQ(steps.size(), 601u);
  EXPECT_EQ(odo, 600u);
  EXPECT_EQ(cov, 600u);
}

TEST(Planarity, ThreeDMotionIsRefusedAndElevatedReadingsAreProjected) {
  // MRPT's 6-D demo moves in z, pitch and roll: refused, naming the file.
  const auto f = kMrpt / "kf-slam_6D_demo.rawlog";
  if (fs::exists(f)) {
    auto steps = io::readRawlog(f);
    try {
      io::projectToPlane(steps, f.string());
      ADD_FAILURE() << "a 3-D rawlog passed as planar";
    } catch (const BadInput& e) {
      EXPECT_NE(std::string(e.what()).find("kf-slam_6D_demo.rawlog"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("moves in 3-D"), std::string::npos) << e.what();
    }
  }
  // A planar robot seeing a landmark 30 deg above its sensor at 2 m: its horizontal range is 2 cos 30 deg.
  std::vector<io::RawlogStep> steps(2);
  steps[1].odometry = io::OdometryIncrement{{0.1, 0, 0.01}, std::nullopt};
  io::RangeBearingScan sc;
  sc.items = {{1, 2.0, 0.3}, {2, 3.0, -0.2}};
  sc.items[0].elevation = deg2rad(30);
  steps[1].landmarks.push_back(sc);
  const auto p = io::projectToPlane(steps, "x.rawlog");
  EXPECT_EQ(p.projected, 1u);
  EXPECT_NEAR(steps[1].landmarks[0].items[0].range, 2.0 * std::cos(deg2rad(30)), 1e-12);
  EXPECT_EQ(steps[1].landmarks[0].items[1].range, 3.0);
  EXPECT_NE(p.projectionNote().find("30.0 deg"), std::string::npos) << p.projectionNote();
  steps[1].odometry->outOfPlane = {0, 0.01, 0};  // 0.6 deg of pitch in one step
  EXPECT_THROW(io::projectToPlane(steps, "x.rawlog"), BadInput);
}

TEST(RawlogReader, MissingFileIsBadInput) {
  EXPECT_THROW(io::RawlogReader("/nonexistent/x.rawlog"), BadInput);
}

io::RawlogStep makeStep(int k) {
  io::RawlogStep s;
  s.t = 100.0 + k;
  io::OdometryIncrement inc;
  inc.delta = {0.1 * k, -0.01 * k, 0.02};
  Eigen::Matrix3d c = Eigen::Matrix3d::Identity() * 1e-3;
  c(0, 1) = c(1, 0) = 2e-4;
  inc.covariance = c;
  s.odometry = inc;
  io::RangeScan sc;
  sc.t = s.t;
  sc.sensorPose = {0.2, 0.1, 0.3};
  sc.angleStart = -kPi / 2;
  sc.angleIncrement = kPi / 180;
  sc.maxRange = 20;
  for (int b = 0; b < 181; ++b) {
    sc.ranges.push_back(float(1 + 0.01 * b + k));
    sc.valid.push_back(b % 7 ? 1 : 0);
  }
  s.scans.push_back(sc);
  io::RangeBearingScan lb;
  lb.t = s.t;
  lb.items = {{3, 2.5, 0.4, std::nullopt}, {-1, 4.0, -1.2, std::nullopt}};
  if (k % 2) lb.items[0].covariance = (Eigen::Matrix2d() << 0.04, 0.001, 0.001, 1e-4).finished();
  lb.rangeStd = 0.1;
  lb.bearingStd = 0.01;
  s.landmarks.push_back(lb);
  return s;
}

class RoundTrip : public ::testing::TestWithParam<io::RawlogFormat> {};

TEST_P(RoundTrip, WriteThenRead) {
  const auto f = tmpDir() / (GetParam() == io::RawlogFormat::SensoryFrames ? "rt_sf.rawlog" : "rt_obs.rawlog");
  {
    io::RawlogWriter w(f, GetParam());
    for (int k = 0; k < 5; ++k) w.write(makeStep(k));
    w.commit();
  }
  const auto steps = io::readRawlog(f);
  ASSERT_EQ(steps.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    const auto ref = makeStep(k);
    const auto& s = steps[size_t(k)];
    EXPECT_NEAR(s.t, ref.t, 1e-6);
    if (GetParam() == io::RawlogFormat::SensoryFrames || k > 0) {
      ASSERT_TRUE(s.odometry);
      EXPECT_NEAR(s.odometry->delta.x, ref.odometry->delta.x, 1e-9);
      EXPECT_NEAR(s.odometry->delta.y, ref.odometry->delta.y, 1e-9);
      EXPECT_NEAR(s.odometry->delta.yaw, ref.odometry->delta.yaw, 1e-9);
      if (GetParam() == io::RawlogFormat::SensoryFrames) {
        ASSERT_TRUE(s.odometry->covariance);
        EXPECT_NEAR((*s.odometry->covariance - *ref.odometry->covariance).norm(), 0, 1e-12);
      }
    }
    ASSERT_EQ(s.scans.size(), 1u);
    const auto& a = s.scans[0];
    const auto& b = ref.scans[0];
    ASSERT_EQ(a.ranges.size(), b.ranges.size());
    for (size_t i = 0; i < a.ranges.size(); ++i) {
      EXPECT_FLOAT_EQ(a.ranges[i], b.ranges[i]);
      EXPECT_EQ(a.valid[i], b.valid[i]);
      // Same beam direction in the robot frame.
      const double ta = a.sensorPose.yaw + a.angleStart + double(i) * a.angleIncrement;
      const double tb = b.sensorPose.yaw + b.angleStart + double(i) * b.angleIncrement;
      EXPECT_NEAR(wrapAngle(ta - tb), 0, 1e-6);
    }
    ASSERT_EQ(s.landmarks.size(), 1u);
    ASSERT_EQ(s.landmarks[0].items.size(), 2u);
    EXPECT_EQ(s.landmarks[0].items[0].id, 3);
    EXPECT_EQ(s.landmarks[0].items[1].id, -1);
    EXPECT_NEAR(s.landmarks[0].items[1].bearing, -1.2, 1e-6);
    // One measurement with its own covariance: all carry one (the others the declared sigmas), none is declared.
    const auto& l = s.landmarks[0];
    if (k % 2) {
      ASSERT_TRUE(l.items[0].covariance && l.items[1].covariance);
      EXPECT_NEAR((*l.items[0].covariance - *ref.landmarks[0].items[0].covariance).norm(), 0, 1e-12);
      EXPECT_NEAR((*l.items[1].covariance - Eigen::Vector2d(0.01, 1e-4).asDiagonal().toDenseMatrix()).norm(), 0, 1e-9);
      EXPECT_EQ(l.rangeStd, 0);
    } else {
      EXPECT_FALSE(l.items[0].covariance || l.items[1].covariance);
      EXPECT_NEAR(l.rangeStd, 0.1, 1e-6);
      EXPECT_NEAR(l.bearingStd, 0.01, 1e-6);
    }
  }
}
INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip,
                         ::testing::Values(io::RawlogFormat::SensoryFrames, io::RawlogFormat::Observations));

TEST(RawlogReader, TruncatedFile) {
  const auto d = tmpDir();
  const auto f = d / "full.rawlog";
  {
    io::RawlogWriter w(f, io::RawlogFormat::SensoryFrames, 0);  // plain, so we can cut bytes
    for (int k = 0; k < 10; ++k) w.write(makeStep(k));
    w.commit();
  }
  std::ifstream in(f, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const auto cut = d / "cut.rawlog";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  try {
    io::readRawlog(cut);
    FAIL() << "expected BadInput";
  } catch (const BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("cut.rawlog"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("object #"), std::string::npos) << e.what();
  }
  io::RawlogReader r(cut, {true});
  io::RawlogStep s;
  size_t n = 0;
  while (r.next(s)) ++n;
  EXPECT_TRUE(r.truncated());
  EXPECT_GE(n, 5u);
  EXPECT_LT(n, 10u);
  // Not a rawlog at all.
  const auto junk = d / "junk.rawlog";
  std::ofstream(junk) << "hello, this is not a rawlog\n";
  EXPECT_THROW(io::readRawlog(junk), BadInput);
}

// A damaged length must not make MRPT allocate what it declares: a scan whose beam count reads 2^30
// (4 GiB of floats) is refused as bad input before any memory is taken (amr/core/allocation_limit.hpp).
TEST(RawlogReader, HugeDeclaredLengthIsBadInput) {
  const auto d = tmpDir();
  const auto f = d / "scan.rawlog";
  {
    io::RawlogWriter w(f, io::RawlogFormat::SensoryFrames, 0);
    auto s = makeStep(0);
    s.scans[0].ranges.assign(12345, 2.0f);  // a beam count whose 4 bytes are unique in the file
    s.scans[0].valid.assign(12345, 1);
    w.write(s);
    w.commit();
  }
  std::string bytes;  // the rawlog uncompressed (the writer always writes gzip)
  {
    gzFile gz = gzopen(f.c_str(), "rb");
    ASSERT_NE(gz, nullptr);
    char buf[4096];
    for (int n; (n = gzread(gz, buf, sizeof buf)) > 0;) bytes.append(buf, size_t(n));
    gzclose(gz);
  }
  const std::string n12345("\x39\x30\x00\x00", 4);
  const auto at = bytes.find(n12345);
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(bytes.find(n12345, at + 1), std::string::npos);
  bytes.replace(at, 4, std::string("\x00\x00\x00\x40", 4));
  const auto bad = d / "huge.rawlog";
  std::ofstream(bad, std::ios::binary) << bytes;
  try {
    io::readRawlog(bad);
    FAIL() << "expected BadInput";
  } catch (const BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("declares a length larger than the file can hold"), std::string::npos)
        << e.what();
  }
}
