// Real data (skipped when ../shared/datasets is absent): CARMEN logs imported with libs/io, map built from the
// reference poses, EKF from a start perturbed by 0.3 m / 10 degrees. Issue 4: ray casting with the flags of its
// docs on Intel, ACES, FR079; issue 9: amr-localize's one default setting (likelihood field, recovery by the
// correlative matcher) on Intel, ACES, FR079, Seattle, Belgioioso and Orebro. ATE against the reference <= 0.10 m.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <tuple>

#include "amr/io/importers.hpp"
#include "amr/io/occupancy_mapping.hpp"
#include "amr/localization/ekf_localization.hpp"
#include "amr/localization/localization_run.hpp"
#include "amr_test_util.hpp"

using namespace amr;
using namespace amr::localization;

struct RealLog {
  const char* file;
  int beams;
  double ateBound;  // m
  bool defaults = false;  // amr-localize's defaults (likelihood field) instead of issue 4's ray casting
};
void PrintTo(const RealLog& l, std::ostream* os) { *os << l.file; }

class RealCarmen : public ::testing::TestWithParam<RealLog> {};

TEST_P(RealCarmen, TracksWithinTenCentimetres) {
  const RealLog& L = GetParam();
  const std::filesystem::path log = amr::test::sharedDatasets() / "radish-carmen-corrected-logs" / L.file;
  if (!std::filesystem::exists(log)) GTEST_SKIP() << "dataset radish-carmen-corrected-logs not found at " << log;
  const io::ImportedLog imp = io::importCarmen(log);
  ASSERT_EQ(imp.steps.size(), imp.reference.size());
  std::vector<Pose2> poses;
  for (const auto& r : imp.reference) poses.push_back(r.pose);
  const maps::OccupancyGrid map = io::buildOccupancyMap(imp.steps, poses);
  RayCaster rc(map, 1.5, 3);
  EkfConfig cfg;
  cfg.motion = {0, 0, 0, 0, 0.07 * 0.07, std::pow(deg2rad(4), 2)};
  cfg.scan.maxBeams = L.beams;
  cfg.scan.rangeStd = 0.1;
  cfg.scan.hitOffset = 0.025;
  cfg.scan.iterations = 8;
  cfg.scan.yawSearch = 2;
  cfg.scan.positionSearch = true;
  if (L.defaults) cfg = defaultEkfConfig();
  const LikelihoodField field(map, 1.0);
  const CorrelativeMatcher matcher(field, map);
  EkfLocalizer ekf(cfg, &rc);
  LocalizationRunOptions ro;
  if (L.defaults) {
    ekf.setLikelihoodField(&field);
    ro.matcher = &matcher;
  }
  const Pose2 p0 = poses[0];
  ekf.reset(Pose2{p0.x + 0.3, p0.y, p0.yaw + deg2rad(10)},
            Eigen::Vector3d(0.09, 0.09, std::pow(deg2rad(10), 2)).asDiagonal());
  const auto gt = groundTruthAtSteps(imp.steps, imp.reference, false, L.file);
  bool finite = true;
  const auto sum = runLocalization(ekf, imp.steps, gt, ro, [&](size_t, const StepRecord& r) {
    finite = finite && std::isfinite(r.x.x) && std::isfinite(r.x.y) && std::isfinite(r.x.yaw);
  });
  EXPECT_TRUE(finite);
  ASSERT_EQ(sum.error.count(), imp.steps.size());
  const double ate = sum.error.ateRmse();
  std::cout << L.file << (L.defaults ? " (defaults)" : " (ray casting)") << ": ATE RMSE " << ate << " m over "
            << imp.steps.size() << " steps, " << sum.scanRecoveries << " recoveries\n";
  EXPECT_LT(ate, L.ateBound);
  // A map built from scans has offsets of its surfaces that persist from scan to scan (learnt 0.012-0.028 m on these
  // six logs at 0.05 m cells, whose cell / sqrt(12) is 0.0144 m; 0.7-5.1 mm on simulations cast on the map's own
  // cells, test_mrpt_simulation.cpp).
  if (L.defaults) {
    EXPECT_GT(ekf.mapErrorStd(), 0.5 * map.resolution() / std::sqrt(12.0));
  }
}

// Ray casting, measured with the app (120 beams): Intel 0.053 m, ACES 0.073 m, FR079 0.064 m; ACES runs with 60
// beams here (faster). Defaults (docs/localization.md): Intel 0.035, ACES 0.057-0.061, FR079 0.055, Seattle 0.022,
// Belgioioso 0.035-0.036, Orebro 0.051 m (no odometry: a correlative search every step). FR079 runs once only (the
// longest log), with the defaults.
INSTANTIATE_TEST_SUITE_P(Logs, RealCarmen,
                         ::testing::Values(RealLog{"intel-corrected.log.gz", 120, 0.10},
                                           RealLog{"aces-corrected.log.gz", 60, 0.10},
                                           RealLog{"intel-corrected.log.gz", 120, 0.10, true},
                                           RealLog{"aces-corrected.log.gz", 120, 0.10, true},
                                           RealLog{"freiburg-079-corrected.log.gz", 120, 0.10, true},
                                           RealLog{"seattle-corrected.log.gz", 120, 0.10, true},
                                           RealLog{"belgioioso-corrected.log.gz", 120, 0.10, true},
                                           RealLog{"orebro-corrected.log.gz", 120, 0.10, true}),
                         [](const ::testing::TestParamInfo<RealLog>& i) {
                           return std::string(i.param.file).substr(0, std::string(i.param.file).find('-')) +
                                  (i.param.defaults ? "_defaults" : "_raycast");
                         });

// MRCLAM Datasets 6 and 7 (issue 9), landmarks with known ids, amr-localize's defaults, from the first Vicon pose:
// ATE against Vicon, and the longest stretch in which every observation was gated out although the truth was
// within 3 sigma of the estimate (NEES < chi2_3(0.997) = 14.16). Measured on Dataset 6: 0.176 / 0.193 / 0.228 /
// 0.225 / 0.187 m (mean NEES 2.7-3.9, the motion noise scaled by the landmark innovations, the odometry scales
// learnt); the stretches 0-1.2 s. Robot 4 (an 80-s stretch without landmarks, dead reckoning on velocity commands
// that over-state its turns) was at the 0.25 m without the odometry scales (0.251 m). Dataset 7 (held
// out: no default was chosen on it; absent from the shared folder here, run when present): 0.143 / 0.145 /
// 0.221 / 0.232 / 0.195 m, stretches 0-0.5 s.
class RealMrclam : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(RealMrclam, KnownIdsTrackVicon) {
  const auto [dataset, robot] = GetParam();
  const auto dir = amr::test::sharedDatasets() / "mrclam-utias" / ("MRCLAM_Dataset" + std::to_string(dataset));
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "MRCLAM dataset not found at " << dir;
  io::MrclamOptions mo;
  mo.robot = robot;
  const io::ImportedLog imp = io::importMrclam(dir, mo);
  LandmarkMap map;
  map.landmarks = imp.landmarks;
  EkfLocalizer ekf(defaultEkfConfig(), nullptr, &map);
  const auto gt = groundTruthAtSteps(imp.steps, imp.reference, false, "mrclam");
  size_t first = 0;
  while (first < gt.size() && !gt[first]) ++first;
  ASSERT_LT(first, gt.size());
  ekf.reset(*gt[first], Eigen::Vector3d(0.01, 0.01, std::pow(deg2rad(5), 2)).asDiagonal());
  double starvedSince = -1, longestConsistentStarved = 0;
  bool finite = true;
  const auto sum = runLocalization(ekf, imp.steps, gt, {}, [&](size_t k, const StepRecord& r) {
    finite = finite && std::isfinite(r.x.x) && std::isfinite(r.x.y) && std::isfinite(r.x.yaw);
    const bool allGated = r.landmarks.used == 0 && r.landmarks.rejected > 0;
    const bool consistent = std::isfinite(r.nees) && r.nees < 14.16;
    if (allGated && consistent) {
      if (starvedSince < 0) starvedSince = imp.steps[k].t;
      longestConsistentStarved = std::max(longestConsistentStarved, imp.steps[k].t - starvedSince);
    } else if (r.landmarks.used > 0 || !consistent) {
      starvedSince = -1;
    }
  });
  EXPECT_TRUE(finite);
  const double ate = sum.error.ateRmse();
  std::cout << "MRCLAM " << dataset << " robot " << robot << ": ATE " << ate << " m, longest consistent gated-out stretch "
            << longestConsistentStarved << " s, " << sum.landmarkRecoveries << " re-gatings\n";
  EXPECT_LT(ate, 0.25);  // the acceptance of issue 9, on every robot (robot 4 needs the odometry scales)
  EXPECT_LE(longestConsistentStarved, 10.0);
}

INSTANTIATE_TEST_SUITE_P(Datasets, RealMrclam, ::testing::Combine(::testing::Values(6, 7), ::testing::Range(1, 6)),
                         [](const auto& i) {
                           return "Dataset" + std::to_string(std::get<0>(i.param)) + "_robot" +
                                  std::to_string(std::get<1>(i.param));
                         });
