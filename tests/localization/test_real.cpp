// Real data (skipped when ../shared/datasets is absent): the ACES CARMEN log imported with libs/io, map built
// from the reference poses, EKF from a start perturbed by 0.3 m / 10 degrees, 60 beams per scan.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>

#include "amr/io/importers.hpp"
#include "amr/io/occupancy_mapping.hpp"
#include "amr/localization/ekf_localization.hpp"
#include "amr/localization/rawlog_scan.hpp"

using namespace amr;
using namespace amr::localization;

TEST(RealCarmen, AcesTracksWithinTenCentimetres) {
  const std::filesystem::path log =
      std::filesystem::path(AMR_SHARED_DATASETS) / "radish-carmen-corrected-logs" / "aces-corrected.log.gz";
  if (!std::filesystem::exists(log)) GTEST_SKIP() << "dataset radish-carmen-corrected-logs not found at " << log;
  const io::ImportedLog imp = io::importCarmen(log);
  ASSERT_EQ(imp.steps.size(), imp.reference.size());
  std::vector<Pose2> poses;
  for (const auto& r : imp.reference) poses.push_back(r.pose);
  const maps::OccupancyGrid map = io::buildOccupancyMap(imp.steps, poses);
  RayCaster rc(map, 1.5, 3);
  EkfConfig cfg;
  cfg.motion = {0, 0, 0, 0, 0.07 * 0.07, std::pow(deg2rad(4), 2)};
  cfg.scan.maxBeams = 60;
  cfg.scan.rangeStd = 0.1;
  cfg.scan.hitOffset = 0.025;
  cfg.scan.iterations = 8;
  cfg.scan.yawSearch = 2;
  cfg.scan.positionSearch = true;
  EkfLocalizer ekf(cfg, &rc);
  const Pose2 p0 = poses[0];
  ekf.reset(Pose2{p0.x + 0.3, p0.y, p0.yaw + deg2rad(10)},
            Eigen::Vector3d(0.09, 0.09, std::pow(deg2rad(10), 2)).asDiagonal());
  double sumSq = 0;
  for (size_t k = 0; k < imp.steps.size(); ++k) {
    const auto& s = imp.steps[k];
    if (k > 0 && s.odometry) ekf.predictOdometry(s.odometry->delta);
    for (const auto& r : s.scans) {
      ekf.updateScan(scanFromRawlog(r));
    }
    const Pose2& e = ekf.pose();
    ASSERT_TRUE(std::isfinite(e.x) && std::isfinite(e.y) && std::isfinite(e.yaw));
    sumSq += std::pow(e.x - poses[k].x, 2) + std::pow(e.y - poses[k].y, 2);
  }
  const double ate = std::sqrt(sumSq / double(imp.steps.size()));
  std::cout << "ACES ATE RMSE " << ate << " m over " << imp.steps.size() << " steps\n";
  EXPECT_LT(ate, 0.10);
}
