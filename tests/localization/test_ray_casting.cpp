#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>

#include "amr/maps/ray_casting.hpp"
#include "amr/localization/scan_model.hpp"
#include "synthetic.hpp"

using namespace amr;
using namespace amr::localization;
using namespace amr::maps;
using amr::maps::OccupancyGrid;

namespace {
// Reference: march in 1/200-cell steps (from t0), first occupied / unknown / outside cell.
RayHit bruteForce(const OccupancyGrid& g, double x, double y, double a, double maxR, double t0 = 0,
                  double step = 0) {
  if (step <= 0) step = g.resolution() / 200;
  for (double t = t0; t < maxR; t += step) {
    int c, r;
    g.worldToCell(x + t * std::cos(a), y + t * std::sin(a), c, r);
    if (!g.inside(c, r)) return {RayResult::OutOfMap, t};
    if (g.isOccupied(c, r)) return {RayResult::Hit, t};
    if (g.isUnknown(c, r)) return {RayResult::Unknown, t};
  }
  return {RayResult::MaxRange, maxR};
}
}  // namespace

TEST(RayCasting, AxisAlignedWallsExact) {
  // Free 10 m x 10 m square inside a one-cell wall, 0.1 m cells, origin (0, 0).
  OccupancyGrid g(100, 100, 0.1, Pose2{}, OccupancyGrid::kOccupied);
  synth::fillRect(g, 0.1, 0.1, 9.9, 9.9, OccupancyGrid::kFree);
  RayCaster rc(g);
  // From (5, 5) the inner wall faces are at x = 0.1, 9.9 and y = 0.1, 9.9.
  EXPECT_NEAR(rc.cast(5, 5, 0, 20).range, 4.9, 1e-9);
  EXPECT_NEAR(rc.cast(5, 5, kPi, 20).range, 4.9, 1e-9);
  EXPECT_NEAR(rc.cast(5, 5, kPi / 2, 20).range, 4.9, 1e-9);
  EXPECT_NEAR(rc.cast(5.0, 3.0, -kPi / 2, 20).range, 2.9, 1e-9);
  EXPECT_NEAR(rc.cast(5, 5, kPi / 4, 20).range, 4.9 * std::sqrt(2.0), 1e-9);
  const RayHit h = rc.cast(5, 5, 0.3, 20, true);
  EXPECT_EQ(h.result, RayResult::Hit);
  EXPECT_NEAR(h.range, 4.9 / std::cos(0.3), 1e-9);
  EXPECT_NEAR(h.nx, -1.0, 1e-6);  // wall at x = 9.9 faces -x
  EXPECT_NEAR(h.ny, 0.0, 1e-6);
  EXPECT_EQ(rc.cast(5, 5, 0, 3).result, RayResult::MaxRange);
  EXPECT_DOUBLE_EQ(rc.cast(5, 5, 0, 3).range, 3.0);
}

TEST(RayCasting, MatchesBruteForceOnRoom) {
  const OccupancyGrid g = synth::roomMap();
  RayCaster rc(g);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> X(0.3, 19.7), Y(0.3, 13.7), A(-kPi, kPi);
  int n = 0, hits = 0;
  while (n < 400) {
    const double x = X(rng), y = Y(rng);
    int c, r;
    g.worldToCell(x, y, c, r);
    if (!g.isFree(c, r)) continue;
    const double a = A(rng);
    const RayHit f = rc.cast(x, y, a, 15);
    const RayHit b = bruteForce(g, x, y, a, 15);
    ASSERT_EQ(int(f.result), int(b.result)) << x << " " << y << " " << a;
    EXPECT_NEAR(f.range, b.range, g.resolution() / 100);
    hits += f.result == RayResult::Hit;
    ++n;
  }
  EXPECT_GT(hits, 300);
}

TEST(RayCasting, MatchesBruteForceWithOpenBordersAndUnknownCells) {
  // No outer wall: rays leave the map (OutOfMap, or MaxRange when the border is beyond range), meet
  // unknown patches and one-cell speckles; starts anywhere in free space, also next to obstacles.
  OccupancyGrid g(160, 100, 0.05, Pose2{-2, 1, 0}, OccupancyGrid::kFree);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> Cc(0, g.width() - 1), Rr(0, g.height() - 1), L(1, 12);
  for (int k = 0; k < 40; ++k) {
    const int c0 = Cc(rng), r0 = Rr(rng), w = L(rng), h = k % 4 == 0 ? 1 : L(rng);
    const int8_t v = k % 5 == 0 ? OccupancyGrid::kUnknown : OccupancyGrid::kOccupied;
    for (int r = r0; r < std::min(g.height(), r0 + h); ++r)
      for (int c = c0; c < std::min(g.width(), c0 + w); ++c) g.at(c, r) = v;
  }
  RayCaster rc(g);
  std::uniform_real_distribution<double> X(-2, 6), Y(1, 6), A(-kPi, kPi), M(0.5, 9);
  int n = 0, counts[4] = {0, 0, 0, 0};
  while (n < 3000) {
    const double x = X(rng), y = Y(rng);
    int c, r;
    g.worldToCell(x, y, c, r);
    if (!g.isFree(c, r)) continue;
    const double a = A(rng), maxR = M(rng);
    const RayHit f = rc.cast(x, y, a, maxR);
    RayHit b = bruteForce(g, x, y, a, maxR);
    // The march can step over the corner of a cell the ray clips by less than its step: look again there
    // with 1/200000-cell steps.
    if (b.result != f.result && std::abs(b.range - f.range) < g.resolution() / 50)
      b = bruteForce(g, x, y, a, maxR, std::max(0.0, f.range - g.resolution() / 100), g.resolution() / 2e5);
    ASSERT_EQ(int(f.result), int(b.result)) << x << " " << y << " " << a << " " << maxR << ": " << f.range << " vs " << b.range;
    EXPECT_NEAR(f.range, b.range, g.resolution() / 100) << x << " " << y << " " << a << " " << maxR;
    ++counts[int(f.result)];
    ++n;
  }
  for (int k = 0; k < 4; ++k) EXPECT_GT(counts[k], 100) << "result " << k;  // every outcome is exercised
}

TEST(RayCasting, UnknownOutsideAndInsideObstacle) {
  OccupancyGrid g(50, 50, 0.1, Pose2{}, OccupancyGrid::kFree);
  synth::fillRect(g, 3.0, 0, 5, 5, OccupancyGrid::kUnknown);
  RayCaster rc(g);
  RayHit h = rc.cast(1.05, 2.55, 0, 10);
  EXPECT_EQ(h.result, RayResult::Unknown);
  EXPECT_NEAR(h.range, 3.0 - 1.05, 1e-9);
  h = rc.cast(1.05, 2.55, kPi, 10);
  EXPECT_EQ(h.result, RayResult::OutOfMap);
  EXPECT_NEAR(h.range, 1.05, 1e-9);
  EXPECT_EQ(rc.cast(-3, 2, 0, 10).result, RayResult::OutOfMap);
  synth::fillRect(g, 1.0, 1.0, 1.2, 1.2, OccupancyGrid::kOccupied);
  RayCaster rc2(g);
  h = rc2.cast(1.05, 1.05, 0.5, 10);
  EXPECT_EQ(h.result, RayResult::Hit);
  EXPECT_EQ(h.range, 0.0);
}

TEST(RayCasting, RotatedGridOrigin) {
  // Same room with the grid rotated by 30 degrees: ranges are invariant when the ray rotates too.
  OccupancyGrid g(100, 100, 0.1, Pose2{}, OccupancyGrid::kOccupied);
  synth::fillRect(g, 0.1, 0.1, 9.9, 9.9, OccupancyGrid::kFree);
  OccupancyGrid gr = g;
  const Pose2 o{2, -1, deg2rad(30)};
  gr.setOrigin(o);
  RayCaster a(g), b(gr);
  double wx, wy;
  o.transformPoint(4, 6, wx, wy);
  for (double ang : {0.0, 0.7, 2.0, -2.5}) EXPECT_NEAR(a.cast(4, 6, ang, 20).range, b.cast(wx, wy, ang + o.yaw, 20).range, 1e-9);
}

TEST(ScanModel, AnalyticJacobianMatchesNumeric) {
  // A room whose grid is rotated by 25 degrees: the walls are slanted in the world but exact in the grid,
  // so the ray-cast range is smooth and central differences are the truth. The sensor is off the origin.
  OccupancyGrid g(300, 240, 0.05, Pose2{}, OccupancyGrid::kOccupied);
  synth::fillRect(g, 0.5, 0.5, 14.5, 11.5, OccupancyGrid::kFree);
  synth::fillRect(g, 6, 4, 8, 6, OccupancyGrid::kOccupied);
  g.setOrigin(Pose2{1, -2, deg2rad(25)});  // rotate after drawing: the walls stay grid-aligned
  RayCaster rc(g);
  Scan s;
  s.angleStart = -kPi;
  s.angleIncrement = 2 * kPi / 180;
  s.maxRange = 30;
  s.ranges.assign(180, 5.0f);
  s.sensorPose = {0.2, 0.05, 0.1};
  ScanModelConfig cfg;
  cfg.minIncidence = 0.3;
  int compared = 0, agree = 0;
  for (const Pose2& gridPose : {Pose2{3, 3, 0.3}, Pose2{10, 9, -2.0}, Pose2{2.5, 9, 1.0}}) {
    const Pose2 x = g.origin().compose(gridPose);
    for (int k = 0; k < 180; ++k) {
      const BeamPrediction p = predictBeam(rc, x, s, k, cfg);
      if (p.status != BeamStatus::Used) continue;
      const Eigen::RowVector3d Jn = numericBeamJacobian(rc, x, s, k, cfg, 1e-4);
      const Eigen::RowVector3d Jn2 = numericBeamJacobian(rc, x, s, k, cfg, 2e-4);
      if ((Jn - Jn2).norm() > 1e-3 * (1 + Jn.norm())) continue;  // straddles a corner
      // Within a few cells of a corner the normal (distance-field gradient) blends both faces: count those.
      agree += (p.H - Jn).norm() < 2e-3 * (1 + Jn.norm());
      ++compared;
    }
  }
  EXPECT_GT(compared, 400);
  EXPECT_GT(double(agree) / compared, 0.95) << agree << " of " << compared;
}

TEST(ScanModel, NormalOfRasterisedSlantedWall) {
  // A 0.3 m thick wall at -41 degrees drawn into 5 cm cells: the estimated normal must follow the ideal line.
  OccupancyGrid g(300, 300, 0.05, Pose2{}, OccupancyGrid::kFree);
  synth::fillSegment(g, 3, 11, 11, 4, 0.15);
  RayCaster rc(g);
  const double tx = 8, ty = -7, L = std::hypot(tx, ty);
  const double nx = -ty / L, ny = tx / L;  // normal towards the lower-left side where the robot is
  std::vector<double> err;
  for (int i = 0; i < 200; ++i) {
    const double a = deg2rad(10 + 70.0 * i / 199);
    const RayHit h = rc.cast(4, 4, a, 20, true);
    if (h.result != RayResult::Hit) continue;
    const double hx = 4 + h.range * std::cos(a);
    if (hx < 3.5 || hx > 10.5) continue;  // away from the segment's round ends
    err.push_back(rad2deg(std::acos(std::min(1.0, -(h.nx * nx + h.ny * ny)))));
  }
  ASSERT_GT(err.size(), 100u);
  std::sort(err.begin(), err.end());
  std::cout << "normal error median " << err[err.size() / 2] << " deg, 90% " << err[err.size() * 9 / 10] << "\n";
  EXPECT_LT(err[err.size() / 2], 5.0);  // measured 3.8
  EXPECT_LT(err[err.size() * 9 / 10], 15.0);  // measured 12.7
}

TEST(ScanModel, MeasuredBeamValidity) {
  Scan s;
  s.maxRange = 10;
  s.ranges = {1.0f, std::nanf(""), -1.0f, 10.0f, 0.001f, 3.0f};
  s.valid = {1, 1, 1, 1, 1, 0};
  ScanModelConfig c;
  EXPECT_EQ(measuredStatus(s, 0, c), BeamStatus::Used);
  EXPECT_EQ(measuredStatus(s, 1, c), BeamStatus::Invalid);
  EXPECT_EQ(measuredStatus(s, 2, c), BeamStatus::Invalid);
  EXPECT_EQ(measuredStatus(s, 3, c), BeamStatus::NoReturn);
  EXPECT_EQ(measuredStatus(s, 4, c), BeamStatus::Invalid);
  EXPECT_EQ(measuredStatus(s, 5, c), BeamStatus::Invalid);
  c.beamStep = 2;
  EXPECT_EQ(selectBeams(s, c), (std::vector<int>{0, 2, 4}));
  c.maxBeams = 2;
  EXPECT_EQ(selectBeams(s, c).size(), 2u);
}

TEST(RayCasting, SpecklesAndUnknownGapsFromScanMaps) {
  // A map "built from scans": a wall, one occupied speckle (a person) and an unknown speckle in free space.
  OccupancyGrid g(100, 40, 0.05, Pose2{}, OccupancyGrid::kFree);
  synth::fillRect(g, 4.0, 0, 4.2, 2, OccupancyGrid::kOccupied);
  g.at(40, 20) = OccupancyGrid::kOccupied;  // x = 2.0..2.05
  g.at(60, 20) = OccupancyGrid::kUnknown;   // x = 3.0..3.05
  RayCaster plain(g);
  EXPECT_NEAR(plain.cast(0.5, 1.025, 0, 10).range, 1.5, 1e-9);  // stops at the speckle
  RayCaster clean(g, 1.5, 3);
  const RayHit h = clean.cast(0.5, 1.025, 0, 10);
  EXPECT_EQ(h.result, RayResult::Hit);
  EXPECT_NEAR(h.range, 3.5, 1e-9);  // through both, onto the wall
  EXPECT_EQ(clean.stateAt(2.02, 1.02), 0);
  EXPECT_EQ(clean.stateAt(4.1, 1.0), 1);  // the wall stays
}

// The beam model (Probabilistic Robotics Table 6.1) that recovery trials compare hypotheses with: a crowd that
// shortens most of the beams leaves the true pose the likeliest, and a beam ending 1 m short of the wall it should
// reach (an object the map lacks) costs far less than one ending 1 m behind it (through a mapped surface).
TEST(ScanModel, BeamModelKeepsACrowdedTruthAboveWrongPoses) {
  const OccupancyGrid g = synth::roomMap();
  const RayCaster rc(g);
  std::mt19937 rng(3);
  const Pose2 truth{9.0, 6.5, 0.4};
  Scan s = synth::simulateScan(rc, truth, 181, kPi, 30.0, 0.02, rng);
  const int shortened = synth::occludeByDiscs(
      s, truth, {{9.8, 6.9, 0.3}, {9.2, 7.6, 0.3}, {8.3, 7.0, 0.3}, {9.9, 5.9, 0.25}, {8.6, 7.9, 0.3}});
  ASSERT_GT(shortened, 90);  // most of the scan hits the crowd
  const ScanModelConfig c;
  const double atTruth = beamModelLogLikelihood(rc, truth, s, c);
  for (const Pose2& wrong : {Pose2{9.5, 6.5, 0.4}, Pose2{10.0, 6.0, 0.9}, Pose2{10.5, 7.5, 1.8}})
    EXPECT_GT(atTruth, beamModelLogLikelihood(rc, wrong, s, c) + 10) << wrong.x << " " << wrong.y;

  Scan one;
  one.angleStart = 0, one.angleIncrement = 0.01, one.maxRange = 30;
  const Pose2 x{5, 7, 0};  // facing the wall at x = 20, 15 m away
  one.ranges = {14.0f};
  const double shortBy1 = beamModelLogLikelihood(rc, x, one, c);
  one.ranges = {16.0f};
  const double longBy1 = beamModelLogLikelihood(rc, x, one, c);
  one.ranges = {15.0f};
  const double hit = beamModelLogLikelihood(rc, x, one, c);
  EXPECT_GT(hit, shortBy1);
  EXPECT_GT(shortBy1, longBy1 + 0.5);  // -5.3 against -6.4: the short return ~3x likelier
}
