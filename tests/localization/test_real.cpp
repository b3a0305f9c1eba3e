// Real data (skipped when ../shared/datasets is absent): the Intel, ACES and FR079 CARMEN logs imported with
// libs/io, map built from the reference poses, EKF (the flags of docs/localization.md) from a start perturbed by
// 0.3 m / 10 degrees. Acceptance of issue 4: ATE against the reference <= 0.10 m on each.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>

#include "amr/io/importers.hpp"
#include "amr/io/occupancy_mapping.hpp"
#include "amr/localization/ekf_localization.hpp"
#include "amr/localization/localization_run.hpp"

using namespace amr;
using namespace amr::localization;

struct RealLog {
  const char* file;
  int beams;
  double ateBound;  // m
};
void PrintTo(const RealLog& l, std::ostream* os) { *os << l.file; }

class RealCarmen : public ::testing::TestWithParam<RealLog> {};

TEST_P(RealCarmen, TracksWithinTenCentimetres) {
  const RealLog& L = GetParam();
  const std::filesystem::path log = std::filesystem::path(AMR_SHARED_DATASETS) / "radish-carmen-corrected-logs" / L.file;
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
  EkfLocalizer ekf(cfg, &rc);
  const Pose2 p0 = poses[0];
  ekf.reset(Pose2{p0.x + 0.3, p0.y, p0.yaw + deg2rad(10)},
            Eigen::Vector3d(0.09, 0.09, std::pow(deg2rad(10), 2)).asDiagonal());
  const auto gt = groundTruthAtSteps(imp.steps, imp.reference, false, L.file);
  bool finite = true;
  const auto sum = runLocalization(ekf, imp.steps, gt, {}, [&](size_t, const StepRecord& r) {
    finite = finite && std::isfinite(r.x.x) && std::isfinite(r.x.y) && std::isfinite(r.x.yaw);
  });
  EXPECT_TRUE(finite);
  ASSERT_EQ(sum.error.count(), imp.steps.size());
  const double ate = sum.error.ateRmse();
  std::cout << L.file << ": ATE RMSE " << ate << " m over " << imp.steps.size() << " steps\n";
  EXPECT_LT(ate, L.ateBound);
}

// Measured with the app (120 beams): Intel 0.053 m, ACES 0.073 m, FR079 0.064 m. ACES runs with 60 beams (faster);
// FR079 needs 120 (with 60 it loses track in a corridor).
INSTANTIATE_TEST_SUITE_P(Logs, RealCarmen,
                         ::testing::Values(RealLog{"intel-corrected.log.gz", 120, 0.10},
                                           RealLog{"aces-corrected.log.gz", 60, 0.10},
                                           RealLog{"freiburg-079-corrected.log.gz", 120, 0.10}),
                         [](const ::testing::TestParamInfo<RealLog>& i) {
                           return std::string(i.param.file).substr(0, std::string(i.param.file).find('-'));
                         });
