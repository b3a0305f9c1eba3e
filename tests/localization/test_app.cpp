// App-level tests: amr-simulate (io) makes a small rawlog on a synthetic map, amr-localize runs on it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "amr/core/tum.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/localization/correlative_search.hpp"
#include "amr/localization/rawlog_scan.hpp"
#include "amr/maps/map_io.hpp"
#include "amr_test_util.hpp"
#include "synthetic.hpp"

namespace fs = std::filesystem;
using namespace amr;

namespace {
int run(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
struct AppFixture : ::testing::Test {
  fs::path dir, bin = AMR_BIN_DIR;
  void SetUp() override {
    // The apps are declared (APPS in CMakeLists.txt) and built before this test: missing is a failure.
    ASSERT_TRUE(fs::exists(bin / "amr-simulate") && fs::exists(bin / "amr-localize")) << "apps not built in " << bin;
    dir = amr::test::tempDir(std::string("loc_app_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    maps::saveMap(localization::synth::roomMap(), dir / "room.yaml");
  }
  void TearDown() override {
    if (!dir.empty()) fs::remove_all(dir);
  }
  std::string loc() const { return (bin / "amr-localize").string(); }
};
}  // namespace

TEST_F(AppFixture, SimulatedRunAndBadInputs) {
  ASSERT_EQ(run((bin / "amr-simulate").string() + " laser --map " + (dir / "room.yaml").string() + " -o " +
                (dir / "sim.rawlog").string() + " --steps 150 --seed 5"),
            0);
  const std::string base = loc() + " --rawlog " + (dir / "sim.rawlog").string() + " --map " + (dir / "room.yaml").string();
  ASSERT_EQ(run(base + " --gt " + (dir / "sim.gt.tum").string() + " --init-offset 0.2,-0.2,5 --init-std 0.3,0.3,10 -o " +
                (dir / "out").string()),
            0);
  std::ifstream f(dir / "out" / "run.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_LT(j["metrics"]["ate_rmse_m"].get<double>(), 0.05);
  EXPECT_TRUE(fs::exists(dir / "out" / "trajectory.tum"));
  EXPECT_TRUE(fs::exists(dir / "out" / "steps.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "localization.png"));
  // Initial pose inside the box at 4..5 x 3..5, outside the map: exit 2.
  EXPECT_EQ(run(base + " --init 4.5,4,0 -o " + (dir / "bad1").string()), 2);
  EXPECT_EQ(run(base + " --init 60,60,0 -o " + (dir / "bad2").string()), 2);
  // No initial pose: a global correlative search of the first scan finds the start, and the run says so.
  ASSERT_EQ(run(base + " -o " + (dir / "global").string()), 0);
  {
    std::ifstream g(dir / "global" / "run.json");
    const auto jg = nlohmann::json::parse(g);
    EXPECT_NE(jg["warnings"].dump().find("global correlative search"), std::string::npos);
    const auto first = readTum(dir / "global" / "trajectory.tum").front().pose;
    const auto truth = readTum(dir / "sim.gt.tum").front().pose;
    EXPECT_LT(std::hypot(first.x - truth.x, first.y - truth.y), 0.1);
  }
  EXPECT_EQ(run(base + " --init 2,2,0 --integration rk4 -o " + (dir / "bad4").string()), 2);
  EXPECT_EQ(run(base + " --init 2,2,0 --scan-information bogus -o " + (dir / "bad5").string()), 2);
  EXPECT_EQ(run(base + " --init 2,2,0 --map-error-std nan -o " + (dir / "bad6").string()), 2);
}

TEST_F(AppFixture, MapButNoScansIsBadInput) {
  ASSERT_EQ(run((bin / "amr-simulate").string() + " landmarks --random 10 -o " + (dir / "lm.rawlog").string() +
                " --steps 20 --seed 2"),
            0);
  EXPECT_EQ(run(loc() + " --rawlog " + (dir / "lm.rawlog").string() + " --map " + (dir / "room.yaml").string() +
                " --init 2,2,0 -o " + (dir / "bad").string()),
            2);
}

TEST_F(AppFixture, OdometryCovarianceFromTheRawlog) {
  // Odometry 2.5x noisier than the default motion model (0.05 m, 2 deg per step; the simulator stores that
  // covariance in each CActionRobotMovement2D) and only 20 beams, ray casting with issue 4's tight odometry floor:
  // with that model the filter is overconfident; with --odo-cov it uses the stored covariance and does better.
  ASSERT_EQ(run((bin / "amr-simulate").string() + " laser --map " + (dir / "room.yaml").string() + " -o " +
                (dir / "noisy.rawlog").string() + " --steps 300 --seed 4 --odo-std-xy 0.05 --odo-std-yaw-deg 2"),
            0);
  const std::string base = loc() + " --rawlog " + (dir / "noisy.rawlog").string() + " --map " +
                           (dir / "room.yaml").string() + " --gt " + (dir / "noisy.gt.tum").string() +
                           " --beams 20 --range-std 0.012 --model raycast --odo-floor 0.02,0.5";
  ASSERT_EQ(run(base + " -o " + (dir / "model").string()), 0);
  ASSERT_EQ(run(base + " --odo-cov -o " + (dir / "cov").string()), 0);
  auto metrics = [&](const char* sub) {
    std::ifstream f(dir / sub / "run.json");
    return nlohmann::json::parse(f)["metrics"];
  };
  const auto m = metrics("model"), c = metrics("cov");
  EXPECT_EQ(c["odometry_covariance_steps"].get<int>(), 299);  // every step but the first (not applied)
  EXPECT_LT(c["ate_rmse_m"].get<double>(), 0.03);
  EXPECT_LT(c["ate_rmse_m"].get<double>(), m["ate_rmse_m"].get<double>());
  std::cout << "ATE default model " << m["ate_rmse_m"] << " m (NEES " << m["nees_mean"] << "), --odo-cov "
            << c["ate_rmse_m"] << " m (NEES " << c["nees_mean"] << ")\n";
}

// Issue 9: the bundled office simulation (datasets/office_laser.rawlog, exact ray-cast hits on the cell face, an
// unknown strip the simulator's rays stop at) with amr-localize's defaults (likelihood field) tracks to within a
// centimetre. Before the unknown regions counted as surfaces and the endpoint bias was learnt: 0.18 m.
TEST_F(AppFixture, BundledOfficeSimulationWithDefaults) {
  const fs::path src = AMR_SOURCE_DIR;
  ASSERT_EQ(run(loc() + " --rawlog " + (src / "datasets/office_laser.rawlog").string() + " --map " +
                (src / "maps/office.yaml").string() + " --gt " + (src / "datasets/office_laser.gt.tum").string() +
                " -o " + (dir / "office").string()),
            0);
  std::ifstream f(dir / "office" / "run.json");
  const auto m = nlohmann::json::parse(f)["metrics"];
  std::cout << "office defaults: ATE " << m["ate_rmse_m"] << " m, NEES " << m["nees_mean"] << "\n";
  EXPECT_LT(m["ate_rmse_m"].get<double>(), 0.007);
  EXPECT_EQ(m["recoveries_scan"].get<int>(), 0);
  EXPECT_GT(m["covariance_checks"].get<int>(), 500);  // every scan update's P checked, none indefinite
  EXPECT_EQ(m["covariance_repairs"].get<int>(), 0);
  // Every beam independent at the field's sigma (the earlier model) weighs the odometry too much against these
  // precise scans: 8.8 mm against 5.4 mm.
  ASSERT_EQ(run(loc() + " --rawlog " + (src / "datasets/office_laser.rawlog").string() + " --map " +
                (src / "maps/office.yaml").string() + " --gt " + (src / "datasets/office_laser.gt.tum").string() +
                " --scan-information field-std -o " + (dir / "office_field_std").string()),
            0);
  std::ifstream g(dir / "office_field_std" / "run.json");
  const auto jf = nlohmann::json::parse(g);
  EXPECT_EQ(jf["config"]["scan_information"], "field-std");
  EXPECT_GT(jf["metrics"]["ate_rmse_m"].get<double>(), 1.3 * m["ate_rmse_m"].get<double>());
}

// Issue 9, noise that fits the data: the motion noise scaled to the scan updates' corrections of the prior
// (adaptive_motion_noise.hpp, correctionNis) grows on odometry far noisier than the default model (0.15 m / 10 deg
// a step against its 0.05 m / 3 deg floor) and tracks it better than the fixed model (0.021 against 0.022 m; the
// basin check rescues most of the fixed model's bad fits, before it 0.032 against 0.038 m); on near-perfect
// odometry it shrinks to its lower bound and tracks as well as the fixed one.
TEST_F(AppFixture, MotionNoiseFitsTheOdometry) {
  const fs::path src = AMR_SOURCE_DIR;
  const std::string office = (src / "maps/office.yaml").string();
  const auto metrics = [&](const std::string& name, const std::string& flags) {
    const fs::path rawlog = dir / (name + ".rawlog");
    const std::string gt = (dir / (name + ".gt.tum")).string();
    const std::string out = (dir / (name + (flags.empty() ? "_fit" : "_fixed"))).string();
    EXPECT_EQ(run(loc() + " --rawlog " + rawlog.string() + " --map " + office + " --gt " + gt + " -o " + out + " " +
                  flags),
              0);
    std::ifstream f(fs::path(out) / "run.json");
    return nlohmann::json::parse(f)["metrics"];
  };
  for (const auto& [name, odo] : {std::pair<std::string, std::string>{"noisy", "--odo-std-xy 0.15 --odo-std-yaw-deg 10"},
                                  {"quiet", "--odo-std-xy 0.005 --odo-std-yaw-deg 0.2"}})
    ASSERT_EQ(run((bin / "amr-simulate").string() + " laser --map " + office + " --steps 400 --seed 5 " + odo + " -o " +
                  (dir / (name + ".rawlog")).string()),
              0);
  const auto noisyFit = metrics("noisy", ""), noisyFixed = metrics("noisy", "--no-adaptive-motion");
  const auto quietFit = metrics("quiet", ""), quietFixed = metrics("quiet", "--no-adaptive-motion");
  std::cout << "noisy odometry: ATE fitted " << noisyFit["ate_rmse_m"] << " m (scale " << noisyFit["motion_noise_scale"]
            << "), fixed " << noisyFixed["ate_rmse_m"] << " m; quiet: fitted " << quietFit["ate_rmse_m"] << " m (scale "
            << quietFit["motion_noise_scale"] << "), fixed " << quietFixed["ate_rmse_m"] << " m\n";
  EXPECT_GT(noisyFit["motion_noise_scale"].get<double>(), 1.3);
  EXPECT_EQ(noisyFixed["motion_noise_scale"].get<double>(), 1.0);
  EXPECT_LT(noisyFit["ate_rmse_m"].get<double>(), 0.025);
  EXPECT_LT(noisyFit["ate_rmse_m"].get<double>(), noisyFixed["ate_rmse_m"].get<double>());
  EXPECT_LT(quietFit["motion_noise_scale"].get<double>(), 0.2);
  EXPECT_LT(quietFit["ate_rmse_m"].get<double>(), 0.01);
  EXPECT_LT(quietFit["ate_rmse_m"].get<double>(), quietFixed["ate_rmse_m"].get<double>() + 0.002);
}

// The basin check (LocalizationRunOptions::basinCheckFactor): on u_trap, 0.28 m / 5 deg off with the default 0.1 m
// / 5 deg sigma, the first fits match the far faces of the trap's thick walls (a third of the beams behind a
// surface, the rest fitting well) and the filter stays there for 5 steps; the fit costs more than 8 times the usual
// per beam, the correlative search within 2.5 sigma finds the near faces (ATE 0.0052 against 0.0296 m without).
TEST_F(AppFixture, BasinCheckLeavesAWrongBasin) {
  const fs::path src = AMR_SOURCE_DIR;
  const std::string map = (src / "maps/u_trap.yaml").string(), rawlog = (dir / "u_trap.rawlog").string();
  ASSERT_EQ(run((bin / "amr-simulate").string() + " laser --map " + map + " --steps 400 --seed 3 -o " + rawlog), 0);
  const auto metrics = [&](const std::string& name, const std::string& flags) {
    EXPECT_EQ(run(loc() + " --rawlog " + rawlog + " --map " + map + " --gt " + (dir / "u_trap.gt.tum").string() +
                  " --init-offset 0.28,0,5 -o " + (dir / name).string() + " " + flags),
              0);
    std::ifstream f(dir / name / "run.json");
    return nlohmann::json::parse(f)["metrics"];
  };
  const auto with = metrics("with", ""), without = metrics("without", "--basin-check 0");
  std::cout << "u_trap from 0.28 m / 5 deg off: ATE " << with["ate_rmse_m"] << " m (" << with["basin_checks"]
            << " basin checks, " << with["basin_moves"] << " moved), without " << without["ate_rmse_m"] << " m\n";
  EXPECT_LT(with["ate_rmse_m"].get<double>(), 0.008);
  EXPECT_GT(without["ate_rmse_m"].get<double>(), 2 * with["ate_rmse_m"].get<double>());
  EXPECT_GE(with["basin_moves"].get<int>(), 1);
  EXPECT_LE(with["basin_checks"].get<int>(), 10);  // on demand: a few of the 400 steps
  EXPECT_EQ(without["basin_checks"].get<int>(), 0);
}

// Issue 9, a global initialisation that the EKF then tracks: in the office (rooms that one scan fits alike) the
// first scan's best-scoring match is not the start; tracking the 8 best separate matches over the first 100
// steps and keeping the best-fitting one is (`--init global` searches even though --gt is given).
TEST_F(AppFixture, GlobalInitialisationTracksItsHypotheses) {
  const fs::path src = AMR_SOURCE_DIR;
  const std::string office = (src / "maps/office.yaml").string(), rawlog = (dir / "office.rawlog").string();
  ASSERT_EQ(run((bin / "amr-simulate").string() + " laser --map " + office + " --steps 400 --seed 3 -o " + rawlog), 0);
  ASSERT_EQ(run(loc() + " --rawlog " + rawlog + " --map " + office + " --gt " + (dir / "office.gt.tum").string() +
                " --init global -o " + (dir / "global").string()),
            0);
  std::ifstream f(dir / "global" / "run.json");
  const auto m = nlohmann::json::parse(f)["metrics"];
  std::cout << "office --init global: ATE " << m["ate_rmse_m"] << " m, hypothesis " << m["global_init_rank"] << " of "
            << m["global_init_hypotheses"] << "\n";
  EXPECT_EQ(m["global_init_hypotheses"].get<int>(), 8);
  EXPECT_GT(m["global_init_rank"].get<int>(), 0);
  EXPECT_LT(m["ate_rmse_m"].get<double>(), 0.02);
  const maps::OccupancyGrid map = maps::loadMap(office);
  const auto steps = io::readRawlog(rawlog);
  const localization::LikelihoodField field(map, 1.0, 2.0);
  const localization::CorrelativeMatcher matcher(field, map);
  const auto candidates = matcher.globalCandidates(localization::scanFromRawlog(steps.front().scans.front()), 8);
  ASSERT_EQ(candidates.size(), 8u);
  const Pose2 truth = readTum(dir / "office.gt.tum").front().pose;
  // One scan alone is ambiguous here: the place it fits best is not the start.
  EXPECT_GT(std::hypot(candidates.front().pose.x - truth.x, candidates.front().pose.y - truth.y), 1.0);
}
