// amr-localize with its defaults on scans made by MRPT's ray caster (COccupancyGridMap2D::laserScanSimulator,
// through amr::io::resimulateScansWithMrpt), not by ours: the bundled maps (office, maze, polygons, u_trap,
// narrow_passage) read at 0.05 m and at 0.10 m cells, 400 steps of amr-simulate's tour (as
// bench/localization/sim_mrpt.sh), start 0.28 m / 5 deg off; pf-localization's ATE on the bench's runs is
// 0.064-0.100 m. On the 0.10-m maze the multi-start alone converges 0.4 m along the corridor from this start
// (ATE 0.164 m): the correlative search over the wide prior
// finds the true pose's basin; on office's 0.2 m walls the search scores endpoints past a wall's middle by their depth
// behind its near face (it had matched 0.15 m inside the wall from this start: ATE 0.014 / 0.027 m at 0.05 / 0.10 m,
// now 0.008 / 0.014 m).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "amr/core/tum.hpp"
#include "amr/io/mrpt_scan_simulation.hpp"
#include "amr/io/rawlog_writer.hpp"
#include "amr/io/simulator.hpp"
#include "amr/maps/map_io.hpp"
#include "amr_test_util.hpp"

namespace fs = std::filesystem;
using namespace amr;

struct MrptSim {
  const char* image;
  double resolution, ateBound;
  bool neesInBand;
};
void PrintTo(const MrptSim& m, std::ostream* os) { *os << m.image << "@" << m.resolution; }

// amr-localize's run.json metrics on 400 steps of amr-simulate's tour of `map` whose scans MRPT's ray caster made
// (in `dir`, with range noise `rangeStd`, declared in the scans), started 0.28 m / 5 deg off with sigma 0.3 m /
// 10 deg. An empty `mapFile`: the map is built from those scans at the true poses (amr-map from-rawlog).
nlohmann::json localizeOnMrptScans(const maps::OccupancyGrid& map, fs::path mapFile, const fs::path& dir,
                                   double rangeStd = 0.01) {
  io::LaserSimOptions so;
  so.steps = 400;
  so.seed = 3;
  io::SimulatedLog sim = io::simulateLaser(map, so);
  std::vector<std::optional<Pose2>> truth;
  for (const auto& t : sim.truth) truth.emplace_back(t.pose);
  EXPECT_EQ(io::resimulateScansWithMrpt(sim.steps, truth, map, rangeStd, 3), sim.steps.size());
  {
    io::RawlogWriter w(dir / "sim.rawlog");
    for (const auto& s : sim.steps) w.write(s);
    w.commit();
  }
  writeTum(dir / "gt.tum", sim.truth);
  if (mapFile.empty()) {
    mapFile = dir / "from_scans.yaml";
    const auto built = test::runApp("amr-map", "from-rawlog " + (dir / "sim.rawlog").string() + " --poses " +
                                                   (dir / "gt.tum").string() + " -o " + mapFile.string());
    EXPECT_EQ(built.code, 0) << built.output;
  }
  const test::AppResult r = test::runApp("amr-localize", "--rawlog " + (dir / "sim.rawlog").string() + " --map " +
                                                            mapFile.string() + " --gt " + (dir / "gt.tum").string() +
                                                            " -o " + (dir / "out").string() +
                                                            " --init-offset 0.2,-0.2,5 --init-std 0.3,0.3,10");
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream f(dir / "out" / "run.json");
  return nlohmann::json::parse(f)["metrics"];
}

class MrptSimulation : public ::testing::TestWithParam<MrptSim> {};

// A noisy laser (sigma 0.3 m, declared in the scans) on the maze, the map built from its own scans: the field's
// sigma follows the declared one (0.103 m, 0.142 m without the range bias; with the field's own 0.1 m the gates cut
// the larger errors and the track was lost, 2.92 m).
TEST(MrptSimulationNoisyLaser, MazeStaysTrackedOnAMapFromItsScans) {
  const fs::path dir = test::tempDir("mrpt_sim_noisy_maze");
  const maps::OccupancyGrid map = maps::loadMap(fs::path(AMR_SOURCE_DIR) / "maps" / "maze.yaml");
  const auto m = localizeOnMrptScans(map, {}, dir, 0.3);
  EXPECT_LT(m["ate_rmse_m"].get<double>(), 0.2);
}

TEST_P(MrptSimulation, DefaultsTrackScansFromMrptsRayCaster) {
  const MrptSim& P = GetParam();
  const fs::path bin = AMR_BIN_DIR;
  ASSERT_TRUE(fs::exists(bin / "amr-localize")) << "amr-localize not built in " << bin;
  const fs::path dir = test::tempDir(std::string("mrpt_sim_") + std::to_string(int(P.resolution * 100)) + P.image);
  maps::MapLoadOptions lo;
  lo.resolution = P.resolution;
  const maps::OccupancyGrid map = maps::loadMap(fs::path(AMR_SOURCE_DIR) / "maps" / P.image, lo);
  maps::saveMap(map, dir / "map.yaml");
  const auto m = localizeOnMrptScans(map, dir / "map.yaml", dir);
  const double ate = m["ate_rmse_m"];
  std::cout << P.image << " at " << P.resolution << " m: ATE " << ate << " m, mean NEES " << double(m["nees_mean"])
            << "\n";
  EXPECT_LT(ate, P.ateBound);
  // Mean NEES (the scan's information from its residuals, the surfaces' offsets that persist from scan to scan,
  // split covariance intersection): inside the band on office at 0.10 m and the maze at 0.05 and 0.10 m (2.83 / 2.83
  // / 3.15), office at 0.05 m on its lower edge (2.78 against 2.765), below it on narrow_passage at 0.10 m (2.67) and
  // u_trap (2.30), above it on polygons (3.98 / 4.74: its oblique edges are staircases of cells). With every run's
  // offset counted as persistent (the offsets' whole scatter within a scan, of which MRPT's ray caster makes most anew
  // at every step: its ranges are whole multiples of a 0.8-cell ray step) the covariance was 2-3x too wide: 0.99-3.39.
  // Without the behind-surface check (BeamStatus::BehindSurface) the field fitted the far faces of the office's
  // thick walls with a few-mm sigma (single steps of NEES 400-6400).
  const double nees = m["nees_mean"], bandLo = m["nees_band95"][0], bandHi = m["nees_band95"][1];
  if (P.neesInBand) {
    EXPECT_GT(nees, bandLo);
    EXPECT_LT(nees, bandHi);
  }
  EXPECT_LT(nees, 2 * bandHi);
  EXPECT_GT(nees, bandLo / 1.5);
  // These scans are cast on the map's own cells: what persists of its surfaces' offsets is below half of a cell's
  // sigma (0.7-5.1 mm; maps built from real scans: 12-28 mm, test_real.cpp).
  EXPECT_LT(double(m["map_error_std_m"]), 0.5 * P.resolution / std::sqrt(12.0));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Maps, MrptSimulation,
                         ::testing::Values(MrptSim{"office.png", 0.05, 0.012, false},
                                           MrptSim{"office.png", 0.10, 0.022, true},
                                           MrptSim{"maze.png", 0.05, 0.012, true},
                                           MrptSim{"maze.png", 0.10, 0.02, true},
                                           MrptSim{"polygons.png", 0.05, 0.01, false},
                                           MrptSim{"polygons.png", 0.10, 0.015, false},
                                           MrptSim{"u_trap.png", 0.05, 0.01, false},
                                           MrptSim{"narrow_passage.png", 0.10, 0.012, false}),
                         [](const ::testing::TestParamInfo<MrptSim>& i) {
                           return std::string(i.param.image).substr(0, std::string(i.param.image).find('.')) +
                                  (i.param.resolution < 0.07 ? "_5cm" : "_10cm");
                         });

// Maps drawn elsewhere (../shared/datasets/ros-occupancy-maps, skipped when absent): the ROS navigation sample maps
// depot (0.05 m) and warehouse (0.03 m, its origin off MRPT's cell lattice), made by SLAM with ragged walls and
// sparse clutter, scans from MRPT's ray caster as above. The truncated least-squares step control lets the
// iteration converge where the prior-weighted one stopped 0.4 deg off (depot: ATE 0.0131 -> 0.0113 m, mean NEES
// 122 -> 69); the NEES stays far above the band on these maps (multiple near-equal fits of a ragged wall), 91 / 181
// since only the surfaces' persistent offsets widen the covariance (69 / 148 with their whole scatter).
struct RosMap {
  const char* name;
  double ateBound, neesBound;
};
void PrintTo(const RosMap& m, std::ostream* os) { *os << m.name; }

class MrptSimulationRosMaps : public ::testing::TestWithParam<RosMap> {};

TEST_P(MrptSimulationRosMaps, DefaultsTrackScansFromMrptsRayCaster) {
  const RosMap& P = GetParam();
  const fs::path yaml = amr::test::sharedDatasets() / "ros-occupancy-maps" / (std::string(P.name) + ".yaml");
  if (!fs::exists(yaml)) GTEST_SKIP() << "dataset ros-occupancy-maps not found at " << yaml;
  const fs::path dir = test::tempDir(std::string("mrpt_sim_ros_") + P.name);
  const auto m = localizeOnMrptScans(maps::loadMap(yaml), yaml, dir);
  std::cout << P.name << ": ATE " << double(m["ate_rmse_m"]) << " m, mean NEES " << double(m["nees_mean"]) << "\n";
  EXPECT_LT(double(m["ate_rmse_m"]), P.ateBound);
  EXPECT_LT(double(m["nees_mean"]), P.neesBound);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Maps, MrptSimulationRosMaps,
                         ::testing::Values(RosMap{"depot", 0.013, 120}, RosMap{"warehouse", 0.011, 200}),
                         [](const ::testing::TestParamInfo<RosMap>& i) { return std::string(i.param.name); });

// MRPT puts a grid's origin on a multiple of its resolution (-15.1 -> -15.09 for warehouse's 0.03 m): the
// resimulation moves the robot with the map, so that MRPT casts from the same cells whatever the origin (before,
// from a pose up to half a cell off: warehouse's ATE against the truth 0.0179 m, now 0.0085 m). The two ray casters
// differ by a fraction of a cell on the same grid (MRPT marches its rays): the test compares that difference at an
// origin on the lattice and at one off it.
double medianMrptMinusOurs(const Pose2& origin) {
  maps::MapLoadOptions lo;
  lo.resolution = 0.05;
  lo.origin = origin;
  const maps::OccupancyGrid map = maps::loadMap(fs::path(AMR_SOURCE_DIR) / "maps" / "office.png", lo);
  io::LaserSimOptions so;
  so.steps = 40;
  so.seed = 3;
  so.rangeStd = 0;
  io::SimulatedLog sim = io::simulateLaser(map, so);
  const std::vector<io::RawlogStep> ours = sim.steps;
  std::vector<std::optional<Pose2>> truth;
  for (const auto& t : sim.truth) truth.emplace_back(t.pose);
  EXPECT_EQ(io::resimulateScansWithMrpt(sim.steps, truth, map, 0.0, 3), sim.steps.size());
  std::vector<double> diff;
  for (size_t k = 0; k < ours.size(); ++k) {
    const auto &a = ours[k].scans.front(), &b = sim.steps[k].scans.front();
    for (size_t i = 0; i < a.ranges.size() && i < b.ranges.size(); ++i)
      if (a.valid[i] && b.valid[i]) diff.push_back(double(b.ranges[i]) - double(a.ranges[i]));
  }
  EXPECT_GT(diff.size(), 1000u);
  std::nth_element(diff.begin(), diff.begin() + long(diff.size() / 2), diff.end());
  return diff[diff.size() / 2];
}

TEST(MrptResimulation, FollowsTheGridOriginMrptSnapsTo) {
  const double onLattice = medianMrptMinusOurs({0.0, 0.0, 0.0}), off = medianMrptMinusOurs({-0.03, 0.02, 0.0});
  std::cout << "median MRPT - ours: origin on the lattice " << onLattice << " m, off it " << off << " m\n";
  EXPECT_LT(std::abs(onLattice), 0.05);  // under a cell
  EXPECT_NEAR(off, onLattice, 0.002);
}

// MRPT's graphslam-engine demos (mrpt-common): laser logs made by MRPT's own simulator on a map we did not draw,
// with their ground truth ("t x y yaw" rows). The map is built from `simul`'s scans at the true poses
// (amr-map from-rawlog); amr-localize with its defaults tracks `simul` and the noisier range_030_bearing_015 on
// it from a start 0.28 m / 5 deg off: ATE 0.027 / 0.054 m (pf-localization, 2000 particles, on the same rawlogs
// and map: 0.060 / 0.065 m). The map's surfaces lie 1.1 cells in front of the endpoints (field_bias_m -0.056):
// with the endpoint offset bounded at half a cell, as it was, simul's path ran 4.6 cm behind the truth (0.053 m).
// range_030_bearing_015 declares a 0.3 m range sigma, above the field's 0.1 m: taken as the beams' sigma, its
// gates keep the beams they cut before (0.067 m, mean NEES 8.2 -> 5.4).
TEST(MrptGraphSlamDemos, DefaultsTrackMrptSimulatedLogsOnAMapBuiltFromOne) {
  const fs::path d = "/usr/share/mrpt/datasets/graphslam-engine-demos/action_observations_map";
  if (!fs::exists(d / "simul.rawlog")) GTEST_SKIP() << "MRPT dataset not found at " << d;
  const fs::path dir = test::tempDir("mrpt_graphslam_demos");
  const auto toTum = [&](const std::string& name) {
    std::vector<StampedPose2> gt;
    std::ifstream in(d / (name + ".rawlog.GT.txt"));
    for (double t, x, y, yaw; in >> t >> x >> y >> yaw;) gt.push_back({t, {x, y, yaw}});
    EXPECT_GT(gt.size(), 1000u) << name;
    writeTum(dir / (name + ".tum"), gt);
    return (dir / (name + ".tum")).string();
  };
  const std::string map = (dir / "simul.yaml").string();
  const auto built = test::runApp("amr-map", "from-rawlog " + (d / "simul.rawlog").string() + " --poses " +
                                                 toTum("simul") + " -o " + map);
  ASSERT_EQ(built.code, 0) << built.output;
  for (const auto& [name, bound] : {std::pair<std::string, double>{"simul", 0.04}, {"range_030_bearing_015", 0.065}}) {
    const std::string out = (dir / ("loc_" + name)).string();
    const auto r = test::runApp("amr-localize", "--rawlog " + (d / (name + ".rawlog")).string() + " --map " + map +
                                                    " --gt " + toTum(name) + " -o " + out +
                                                    " --init-offset 0.2,-0.2,5 --init-std 0.3,0.3,10");
    ASSERT_EQ(r.code, 0) << r.output;
    std::ifstream f(fs::path(out) / "run.json");
    const auto m = nlohmann::json::parse(f)["metrics"];
    EXPECT_LT(m["ate_rmse_m"].get<double>(), bound) << name;
    EXPECT_GT(m["gt_matched_steps"].get<int>(), 1400) << name;
    if (name == "simul") {
      // A face-on beam's endpoint (incidence 0) lies at the field's offset minus the range bias: more than 4 cm in
      // front of the zero level, where the noisy scans grew the walls.
      EXPECT_LT(m["field_bias_m"].get<double>() - m["range_bias_m"].get<double>(), -0.04);
    }
  }
}
