// Time matching and the CARMEN importer on logs whose timestamps cannot order the scans (issue 9):
// constant / low-precision (Belgioioso), zero and denormal (Orebro), garbled re-base lines (Intel). Every
// pose-by-time matching refuses a many-to-one matching (amr::matchTimes / posesAtSteps / associateByTime).
#include <gtest/gtest.h>

#include "amr_test_util.hpp"

#include <filesystem>
#include <fstream>

#include "amr/core/error.hpp"
#include "amr/core/time_matching.hpp"
#include "amr/eval/trajectory_metrics.hpp"
#include "amr/io/importers.hpp"
#include "amr/io/occupancy_mapping.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {
const fs::path kCarmen = amr::test::sharedDatasets() / "radish-carmen-corrected-logs";
fs::path tmpFile(const std::string& name) { return amr::test::scratchDir("time") / name; }
bool anyNoteHas(const io::ImportedLog& log, const std::string& s) {
  for (const auto& n : log.notes)
    if (n.find(s) != std::string::npos) return true;
  return false;
}
bool strictlyIncreasing(const io::ImportedLog& log) {
  for (size_t k = 1; k < log.steps.size(); ++k)
    if (!(log.steps[k].t > log.steps[k - 1].t) || log.reference[k].t != log.steps[k].t) return false;
  return true;
}
}  // namespace

TEST(TimeMatching, InterpolatesSnapsOnceAndRefusesManyToOne) {
  const std::vector<double> ref = {0, 1, 2, 3};
  TimeMatchOptions o;
  o.snapDt = 0.1;
  // 0.95 and 1.02 are both within 0.1 of sample 1: only the nearer one takes it as is.
  const auto m = matchTimes({0.5, 0.95, 1.02, 3.5}, ref, o, "test");
  ASSERT_TRUE(m[0] && m[1] && m[2]);
  EXPECT_EQ(m[0]->a, 0u);
  EXPECT_EQ(m[0]->b, 1u);
  EXPECT_NEAR(m[0]->u, 0.5, 1e-12);
  EXPECT_EQ(m[2]->a, 1u);  // 1.02 is the nearest to sample 1: taken as is
  EXPECT_EQ(m[2]->b, 1u);
  EXPECT_EQ(m[1]->a, 0u);  // 0.95 interpolates instead of collapsing onto sample 1 as well
  EXPECT_NEAR(m[1]->u, 0.95, 1e-12);
  EXPECT_FALSE(m[3]);  // outside the span
  // Every step at one time: refused, with a message that says why.
  try {
    matchTimes({1.5, 1.5, 1.5}, ref, o, "steps.rawlog");
    FAIL() << "a many-to-one matching was accepted";
  } catch (const BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("many-to-one"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3 steps"), std::string::npos) << e.what();
  }
  EXPECT_THROW(matchTimes({0.5}, {0, 1, 1, 2}, o, "ref.tum"), BadInput);  // repeated reference times
  // A pose half-way in time is half-way in space, heading along the shorter arc.
  const Pose2 p = interpolatePose({0, 0, 3.0}, {2, 4, -3.0}, 0.5);
  EXPECT_NEAR(p.x, 1, 1e-12);
  EXPECT_NEAR(p.y, 2, 1e-12);
  EXPECT_NEAR(std::abs(p.yaw), kPi, 1e-9);
}

TEST(TimeMatching, PosesAtStepsAndAssociateByTimeRefuseConstantTimes) {
  std::vector<io::RawlogStep> steps(4);
  for (auto& s : steps) s.t = 1.13486e9;
  const std::vector<StampedPose2> traj = {{1.13486e9 - 1, {0, 0, 0}}, {1.13486e9 + 1, {1, 0, 0}}};
  EXPECT_THROW(io::posesAtSteps(steps, traj), BadInput);
  std::vector<StampedPose2> est(3, StampedPose2{5.0, {}});
  const std::vector<StampedPose2> gt = {{4.99, {}}, {5.0, {}}, {5.01, {}}};
  EXPECT_THROW(eval::associateByTime(est, gt, 0.02), BadInput);
  // Distinct times: one-to-one as before.
  est[1].t = 4.99, est[2].t = 5.01;
  EXPECT_EQ(eval::associateByTime(est, gt, 0.02).size(), 3u);
}

TEST(CarmenTimes, SynthesisedTimesDenormalsAndRebaseByPose) {
  const auto f = tmpFile("constant.log");
  // Constant low-precision FLASER times; the re-base line after the first scan has a denormal timestamp
  // (it must neither stop the import nor count as motion).
  std::ofstream(f) << "ODOM 0 0 0 0 0 0 1.13486e+09 h 1.13486e+09\n"
                      "ODOM 1 0 0 0 0 0 1.13486e+09 h 1.13486e+09\n"
                      "FLASER 3 1 2 50 0.9 0.1 0.05 0.9 0.1 0.05 1.13486e+09 h 1.13486e+09\n"
                      "ODOM 0.9 0.1 0.05 0 0 0 7.42699e-313 h 7.42699e-313\n"
                      "ODOM 1.9 0.1 0.05 0 0 0 1.13486e+09 h 1.13486e+09\n"
                      "FLASER 3 1 1 1 1.95 0.12 0.06 1.95 0.12 0.06 1.13486e+09 h 1.13486e+09\n"
                      "FLASER 3 1 1 1 1.95 0.12 0.06 1.95 0.12 0.06 1.13486e+09 h 1.13486e+09\n";
  const auto log = io::importCarmen(f);
  ASSERT_EQ(log.steps.size(), 3u);
  EXPECT_TRUE(strictlyIncreasing(log));
  EXPECT_DOUBLE_EQ(log.steps[2].t, 2.0);
  EXPECT_TRUE(anyNoteHas(log, "synthesised monotone times")) << log.notes.front();
  EXPECT_NEAR(log.steps[1].odometry->delta.x, std::cos(0.05), 1e-12);  // 1 m along x from the re-based pose
  EXPECT_NEAR(log.steps[1].odometry->delta.yaw, 0.0, 1e-12);
  // The synthesised times match one-to-one.
  const auto at = io::posesAtSteps(log.steps, log.reference, 1e-6);
  for (size_t k = 0; k < at.size(); ++k) {
    ASSERT_TRUE(at[k]);
    EXPECT_DOUBLE_EQ(at[k]->x, log.reference[k].pose.x);
  }
}

TEST(CarmenTimes, AFewOutOfOrderScansGoHalfWay) {
  const auto f = tmpFile("order.log");
  std::ofstream o(f);
  const double t[] = {10, 11, 12, 11.9, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32,
                      33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56,
                      57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80,
                      81, 82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96, 97, 98, 99, 100, 101, 102, 103,
                      104, 105, 106, 107, 108, 109, 110};
  for (double v : t) o << "FLASER 3 1 2 50 0 0 0 0 0 0 " << v << " h " << v << "\n";
  o.close();
  const auto log = io::importCarmen(f);
  ASSERT_EQ(log.steps.size(), std::size(t));
  EXPECT_TRUE(strictlyIncreasing(log));
  EXPECT_DOUBLE_EQ(log.steps[2].t, 12);  // the others keep their time
  EXPECT_DOUBLE_EQ(log.steps[3].t, 13);  // half-way between 12 and 14
  EXPECT_TRUE(anyNoteHas(log, "half-way"));
}

class CarmenBadTimes : public ::testing::TestWithParam<const char*> {};

TEST_P(CarmenBadTimes, ImportsWithMonotoneTimesAndMapsFromItsPoses) {
  const fs::path log = kCarmen / GetParam();
  if (!fs::exists(log)) GTEST_SKIP() << "dataset radish-carmen-corrected-logs not found at " << log;
  const io::ImportedLog imp = io::importCarmen(log);
  ASSERT_EQ(imp.steps.size(), imp.reference.size());
  EXPECT_TRUE(strictlyIncreasing(imp));
  EXPECT_TRUE(anyNoteHas(imp, "synthesised monotone times"));
  const auto at = io::posesAtSteps(imp.steps, imp.reference, 0.05);
  std::vector<Pose2> poses;
  for (size_t k = 0; k < at.size(); ++k) {
    ASSERT_TRUE(at[k]) << "step " << k;
    EXPECT_EQ(at[k]->x, imp.reference[k].pose.x);
    poses.push_back(*at[k]);
  }
  // A sharp map: most scan endpoints fall on occupied cells of the map built from the matched poses.
  const auto map = io::buildOccupancyMap(imp.steps, poses);
  const double hit = io::endpointHitRatio(map, imp.steps, poses, 0);
  std::cout << GetParam() << ": " << imp.steps.size() << " scans, endpoints on occupied cells " << hit * 100 << " %\n";
  EXPECT_GT(hit, 0.6);
}

INSTANTIATE_TEST_SUITE_P(Logs, CarmenBadTimes,
                         ::testing::Values("belgioioso-corrected.log.gz", "orebro-corrected.log.gz"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           const std::string s = i.param;
                           return s.substr(0, s.find('-'));
                         });
