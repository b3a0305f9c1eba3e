// Correlative search (libs/localization/src/correlative_search.cpp) on a synthetic room: from a centre up to
// 3.4 m / 69 deg away, the 3.5 m / 92 deg window of a step without odometry must find the true pose to two cells and
// a degree. The coarse lattice steps 0.25 m; without its max-filtered table it stepped over the narrow peak
// of the true pose (exp(-f^2/2 0.1^2) per endpoint) and kept a wrong one (here 1 of the 60 poses, 4.6 m off).
#include <gtest/gtest.h>

#include <random>

#include "amr/localization/correlative_search.hpp"
#include "synthetic.hpp"

using namespace amr;
using namespace amr::localization;

TEST(CorrelativeSearch, FindsThePoseInTheUnknownMotionWindow) {
  const maps::OccupancyGrid map = synth::roomMap();
  const RayCaster rc(map);
  const LikelihoodField field(map, 1.0);
  const CorrelativeMatcher matcher(field, map);
  const CorrelativeSearchOptions window{3.5, 1.6, 90, 2};  // LocalizationRunOptions::unknownMotionWindow
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(1, 19), uy(1, 13), uyaw(-kPi, kPi), uoff(-2.4, 2.4), urot(-1.2, 1.2);
  int tried = 0, found = 0;
  while (tried < 60) {
    const Pose2 truth{ux(rng), uy(rng), uyaw(rng)};
    if (rc.clearance(truth.x, truth.y) < 0.4) continue;
    ++tried;
    const Scan scan = synth::simulateScan(rc, truth, 181, kPi, 30.0, 0.01, rng);
    const Pose2 centre{truth.x + uoff(rng), truth.y + uoff(rng), wrapAngle(truth.yaw + urot(rng))};
    const CorrelativeMatch m = matcher.search(scan, centre, window);
    const bool ok = std::hypot(m.pose.x - truth.x, m.pose.y - truth.y) < 0.1 &&
                    std::abs(wrapAngle(m.pose.yaw - truth.yaw)) < deg2rad(1.0);
    found += ok;
    if (!ok)
      std::cout << "missed: truth " << truth.x << " " << truth.y << " " << truth.yaw << ", found " << m.pose.x << " "
                << m.pose.y << " " << m.pose.yaw << " (score " << m.score << ", at the truth "
                << matcher.score(scan, truth, window.maxBeams) << ")\n";
  }
  EXPECT_EQ(found, tried);
}
