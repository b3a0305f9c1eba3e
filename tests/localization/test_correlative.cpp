// Correlative search (libs/localization/src/correlative_search.cpp) on a synthetic room: from a centre up to
// 3.4 m / 69 deg away, the 3.5 m / 92 deg window of a step without odometry must find the true pose to two cells and
// a degree. The coarse lattice steps 0.25 m; without its max-filtered table it stepped over the narrow peak
// of the true pose (exp(-f^2/2 0.1^2) per endpoint) and kept a wrong one (here 1 of the 60 poses, 4.6 m off).
#include <gtest/gtest.h>

#include <random>

#include "amr/localization/correlative_search.hpp"
#include "amr/localization/localization_run.hpp"
#include "synthetic.hpp"

using namespace amr;
using namespace amr::localization;

namespace {
// A simulated scan as the rawlog reader gives it.
io::RangeScan rangeScan(const Scan& scan, double t) {
  io::RangeScan rs;
  rs.t = t;
  rs.angleStart = scan.angleStart;
  rs.angleIncrement = scan.angleIncrement;
  rs.maxRange = float(scan.maxRange);
  rs.ranges = scan.ranges;
  return rs;
}
}  // namespace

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

// The branch and bound over the coarse lattice (Hess et al. 2016) prunes nodes by an upper bound only, so its
// best lattice point is the exhaustive lattice's; the three runner-up candidates it refines as well are kept
// separate by a greedy rule whose outcome depends on the order points are met in, so a few searches end on
// another, nearly as good, match. Recovery and unknown-motion windows, and small windows near the map's border
// (endpoints outside the map: the padded bounds).
TEST(CorrelativeSearch, BranchAndBoundFindsTheExhaustiveLatticesMatch) {
  const maps::OccupancyGrid map = synth::roomMap();
  const RayCaster rc(map);
  const LikelihoodField field(map, 1.0);
  const CorrelativeMatcher matcher(field, map);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.3, 19.7), uy(0.3, 13.7), uyaw(-kPi, kPi), uoff(-1.2, 1.2),
      urot(-1.0, 1.0);
  int same = 0, tried = 0;
  double worst = 0;  // the largest score the branch and bound's match falls short of the exhaustive one's by
  const LocalizationRunOptions defaults;
  for (const CorrelativeSearchOptions window : {defaults.recoveryWindow, defaults.unknownMotionWindow,
                                                CorrelativeSearchOptions{0.5, 0.3, 60, 1}}) {
    for (int k = 0; k < 25; ++k) {
      Pose2 truth{ux(rng), uy(rng), uyaw(rng)};
      while (rc.clearance(truth.x, truth.y) < 0.2) truth = {ux(rng), uy(rng), uyaw(rng)};
      const Scan scan = synth::simulateScan(rc, truth, 181, kPi, 30.0, 0.01, rng);
      const Pose2 centre{truth.x + uoff(rng), truth.y + uoff(rng), wrapAngle(truth.yaw + urot(rng))};
      CorrelativeSearchOptions exhaustive = window;
      exhaustive.branchAndBound = false;
      const CorrelativeMatch a = matcher.search(scan, centre, window), b = matcher.search(scan, centre, exhaustive);
      ++tried;
      same += a.pose.x == b.pose.x && a.pose.y == b.pose.y && a.pose.yaw == b.pose.yaw && a.score == b.score;
      worst = std::max(worst, b.score - a.score);
    }
  }
  EXPECT_GE(same, tried - 3);
  EXPECT_LT(worst, 0.002);
}

// A corridor's end wall 0.3 m thick with free space beyond it: shifted by the wall's thickness toward it, the scan's
// endpoints on that wall lie on its far face, and the table's unsigned distance scores them as surfaces (the side
// walls do not tell along the corridor). The beams would have stopped at the near face: the ray-aware score
// (endpoints past an obstacle's middle) ranks the true pose first, with the search's prior centred on the wrong one.
TEST(CorrelativeSearch, AThickWallsFarFaceIsNoSurface) {
  maps::OccupancyGrid map(800, 200, 0.05, Pose2{0, 0, 0}, maps::OccupancyGrid::kFree);
  synth::fillRect(map, 0, 3.0, 40, 3.3, maps::OccupancyGrid::kOccupied);   // side walls, free on both sides
  synth::fillRect(map, 0, 5.3, 40, 5.6, maps::OccupancyGrid::kOccupied);
  synth::fillRect(map, 30, 3.3, 30.3, 5.3, maps::OccupancyGrid::kOccupied);  // the end wall, free beyond it
  const RayCaster rc(map);
  const LikelihoodField field(map, 1.0);
  const CorrelativeMatcher matcher(field, map);
  std::mt19937 rng(3);
  const Pose2 truth{28.5, 4.3, 0.0}, farFace{28.8, 4.3, 0.0};
  const Scan scan = synth::simulateScan(rc, truth, 181, kPi, 8.0, 0.005, rng);
  EXPECT_GT(matcher.score(scan, truth), 0.9);
  EXPECT_LT(matcher.score(scan, farFace), matcher.score(scan, truth) - 0.05);
  const CorrelativeMatch m = matcher.search(scan, farFace, CorrelativeSearchOptions{0.75, 0.4, 90, 2});
  EXPECT_LT(std::hypot(m.pose.x - truth.x, m.pose.y - truth.y), 0.06) << "found " << m.pose.x << " " << m.pose.y;
}

// occludedBeams: beams shortened by people the map does not hold are counted, beams on the map's walls are not
// (the room's walls are > 0.3 m beyond every disc here).
TEST(ScanModelOcclusion, CountsTheBeamsThatEndInFreeSpace) {
  const maps::OccupancyGrid map = synth::roomMap();
  const RayCaster rc(map);
  std::mt19937 rng(5);
  const Pose2 x{8, 6, 0.3};
  Scan scan = synth::simulateScan(rc, x, 181, kPi, 30.0, 0.01, rng);
  ScanModelConfig cfg;
  cfg.maxBeams = 0;  // every beam
  EXPECT_EQ(occludedBeams(rc, x, scan, cfg, 0.3), 0);
  const int hit = synth::occludeByDiscs(scan, x, {{{9, 6.5, 0.25}}, {{8.2, 7.2, 0.25}}, {{7.0, 5.4, 0.25}}});
  ASSERT_GT(hit, 20);
  EXPECT_EQ(occludedBeams(rc, x, scan, cfg, 0.3), hit);
}

// The recovery of runLocalization on a tour of the room while a crowd (seven discs 0.6-1.2 m around the robot, not
// in the map) hides 177 of the 181 beams for 25 steps: the rejected beams end in free space, in front of the map's
// surfaces, so the filter keeps its track on the beams that reach the walls and the odometry; it must not jump to
// a pose where the crowd's endpoints happen to line up with walls (CARMEN FHW, a museum: 1.9 m / 59 deg).
TEST(Recovery, ACrowdAroundTheRobotIsNotALostTrack) {
  const maps::OccupancyGrid map = synth::roomMap();
  const RayCaster rc(map);
  const LikelihoodField field(map, 1.0);
  const CorrelativeMatcher matcher(field, map);
  EkfConfig cfg = defaultEkfConfig();
  EkfLocalizer ekf(cfg, &rc);
  ekf.setLikelihoodField(&field);
  std::mt19937 rng(17);
  std::normal_distribution<double> N(0, 1);
  std::vector<io::RawlogStep> steps;
  std::vector<std::optional<Pose2>> gt;
  Pose2 truth{2, 2, 0.2};
  int occluded = 0;
  for (int k = 0; k < 120; ++k) {
    const Pose2 inc = k == 0 ? Pose2{} : Pose2{0.12, 0.0, k < 60 ? 0.0 : 0.02};
    truth = truth.compose(inc);
    io::RawlogStep s;
    s.t = k;
    if (k > 0) {
      s.odometry.emplace();
      s.odometry->delta = {inc.x + 0.003 * N(rng), inc.y + 0.003 * N(rng), inc.yaw + 0.002 * N(rng)};
    }
    Scan scan = synth::simulateScan(rc, truth, 181, kPi, 30.0, 0.01, rng);
    if (k >= 40 && k < 65) {  // the crowd walks with the robot
      std::vector<std::array<double, 3>> crowd;
      for (int i = 0; i < 7; ++i) {
        const double a = truth.yaw - 1.5 + 0.5 * i, r = 0.6 + 0.15 * ((i + k) % 5);
        crowd.push_back({truth.x + r * std::cos(a), truth.y + r * std::sin(a), 0.25});
      }
      occluded += synth::occludeByDiscs(scan, truth, crowd);
    }
    s.scans.push_back(rangeScan(scan, s.t));
    steps.push_back(std::move(s));
    gt.push_back(truth);
  }
  ekf.reset(*gt[0], Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
  LocalizationRunOptions ro;
  ro.matcher = &matcher;
  double maxErr = 0;
  const auto sum = runLocalization(ekf, steps, gt, ro, [&](size_t k, const StepRecord& r) {
    maxErr = std::max(maxErr, std::hypot(r.x.x - gt[k]->x, r.x.y - gt[k]->y));
  });
  std::cout << "crowd: " << occluded / 25 << " of 181 beams occluded a step; max error " << maxErr << " m, ATE " << sum.error.ateRmse() << " m, " << sum.recoveryTries
            << " searches, " << sum.scanRecoveries << " adopted\n";
  EXPECT_LT(maxErr, 0.1);
  EXPECT_EQ(sum.recoveryTries, 0u);  // with the occluded beams counted as missing: 25 searches (none adopted)
  EXPECT_EQ(sum.scanRecoveries, 0u);
}

// A recovery on trial that was right: the robot is carried 1.3 m off and turned 29 deg (no odometry of it), the
// filter loses the scans, a search finds the robot; the estimate it replaced keeps running beside it for five scans, explains them
// worse by the beam model (ScanModel.BeamModelKeepsACrowdedTruthAboveWrongPoses) and stays replaced. (The trial's
// other outcome, a wrong recovery undone, is CARMEN FHW's: docs/localization.md.)
TEST(Recovery, ARightRecoveryPassesItsTrial) {
  const maps::OccupancyGrid map = synth::roomMap();
  const RayCaster rc(map);
  const LikelihoodField field(map, 1.0);
  const CorrelativeMatcher matcher(field, map);
  const EkfConfig cfg = defaultEkfConfig();
  std::mt19937 rng(17);
  std::normal_distribution<double> N(0, 1);
  std::vector<io::RawlogStep> steps;
  std::vector<std::optional<Pose2>> gt;
  Pose2 truth{6, 4, 0.3};
  for (int k = 0; k < 80; ++k) {
    const Pose2 inc = k == 0 ? Pose2{} : Pose2{0.08, 0.0, 0.01};
    truth = truth.compose(inc);
    if (k == 40) truth = truth.compose({1.0, -0.8, 0.5});  // carried off between two scans
    io::RawlogStep s;
    s.t = k;
    if (k > 0) {
      s.odometry.emplace();
      s.odometry->delta = {inc.x + 0.003 * N(rng), inc.y + 0.003 * N(rng), inc.yaw + 0.002 * N(rng)};
    }
    const Scan scan = synth::simulateScan(rc, truth, 181, kPi, 30.0, 0.01, rng);
    s.scans.push_back(rangeScan(scan, s.t));
    steps.push_back(std::move(s));
    gt.push_back(truth);
  }
  for (int trialScans : {0, 5}) {
    EkfLocalizer ekf(cfg, &rc);
    ekf.setLikelihoodField(&field);
    ekf.reset(*gt[0], Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
    LocalizationRunOptions ro;
    ro.matcher = &matcher;
    ro.recoveryTrialScans = trialScans;
    double maxErrAfter = 0;
    std::vector<Pose2> path;
    const auto sum = runLocalization(ekf, steps, gt, ro, [&](size_t k, const StepRecord& r) {
      EXPECT_EQ(k, path.size());  // every step's record, in order, held back or not
      path.push_back(r.x);
      if (k >= 42) maxErrAfter = std::max(maxErrAfter, std::hypot(r.x.x - gt[k]->x, r.x.y - gt[k]->y));
    });
    std::cout << "trial " << trialScans << ": max error from step 42 " << maxErrAfter << " m, ATE "
              << sum.error.ateRmse() << " m, " << sum.recoveryTries << " searches, " << sum.scanRecoveries
              << " adopted, " << sum.recoveriesReverted << " reverted\n";
    EXPECT_EQ(path.size(), steps.size());
    EXPECT_GE(sum.scanRecoveries, 1u);
    EXPECT_EQ(sum.recoveriesReverted, 0u);
    EXPECT_LT(maxErrAfter, 0.05);
  }
}
