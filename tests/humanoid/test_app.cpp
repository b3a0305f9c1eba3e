// amr-gait end to end: gains JSON, a walk along a path planned by amr-plan on a bundled map (run-log
// outputs, ZMP inside the polygon, tracking, LIP in the log), and bad input -> exit 2 with a message.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "amr/io/rawlog_reader.hpp"
#include "amr_test_util.hpp"
#include "gait_test_util.hpp"

using amr::test::runApp;
namespace fs = std::filesystem;

TEST(GaitApp, GainsAsJson) {
  const auto r = runApp("amr-gait", "gains --dt 0.005 --com-height 0.814 --qe 1 --r 1e-6 --preview 1.6");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["Gi"].get<double>(), 618.70, 0.6187);
  EXPECT_NEAR(j["Gx"][0].get<double>(), 72719.44, 72.72);
  EXPECT_NEAR(j["Gx"][1].get<double>(), 21549.60, 21.55);
  EXPECT_NEAR(j["Gx"][2].get<double>(), 177.013, 0.177);
  EXPECT_NEAR(j["Gd"][4].get<double>(), 1155.28, 1.155);
}

TEST(GaitApp, WalksAlongAPlannedTurningPath) {
  const fs::path dir = amr::test::tempDir("gait_app_path");
  const std::string maps = std::string(AMR_SOURCE_DIR) + "/maps";
  // Around the corner of the office corridor (turns twice).
  auto plan = runApp("amr-plan", "--map " + maps + "/u_trap.yaml --start 5.5,5 --goal 10.5,5 --robot-radius 0.25 "
                                   "--method retraction -o " + (dir / "plan").string());
  ASSERT_EQ(plan.code, 0) << plan.output;
  const auto r = runApp("amr-gait", "--path " + (dir / "plan" / "plan.json").string() + " -o " + (dir / "gait").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"steps.csv", "footsteps.csv", "com.tum", "com.rawlog", "gait.png", "gait_time.png", "run.json"})
    EXPECT_TRUE(fs::exists(dir / "gait" / f)) << f;
  const auto run = nlohmann::json::parse(amr::test::slurp(dir / "gait" / "run.json"));
  EXPECT_TRUE(run["complete"].get<bool>());
  EXPECT_EQ(run["inputs"].size(), 2u);  // plan.json and the map named by the plan's run.json
  const auto& m = run["metrics"];
  EXPECT_GE(m["min_zmp_margin_m"].get<double>(), 0.0);
  EXPECT_LE(m["zmp_tracking_max_m"].get<double>(), 0.01);
  EXPECT_GT(m["steps"].get<int>(), 50);
  auto cols = amr::test::readCsvColumns((dir / "gait" / "steps.csv").string());
  const double w2 = 9.81 / 0.814;
  EXPECT_LT(amr::test::lipResidual(cols["t"], cols["com_x"], cols["zmp_x"], w2), 1e-8);
  EXPECT_LT(amr::test::lipResidual(cols["t"], cols["com_y"], cols["zmp_y"], w2), 1e-8);
  double minMargin = 1;
  for (double v : cols["zmp_margin"]) minMargin = std::min(minMargin, v);
  EXPECT_GE(minMargin, 0.0);
  // The CoM rawlog replays the CoM path: its accumulated odometry ends where the CoM ends.
  const auto steps = amr::io::readRawlog(dir / "gait" / "com.rawlog");
  ASSERT_GT(steps.size(), 100u);
  auto feet = amr::test::readCsvColumns((dir / "gait" / "footsteps.csv").string());
  amr::Pose2 acc{cols["com_x"][0], cols["com_y"][0], feet["yaw"][0]};  // initial heading: the initial stance's
  for (const auto& st : steps)
    if (st.odometry) acc = acc.compose(st.odometry->delta);
  EXPECT_NEAR(acc.x, cols["com_x"].back(), 0.02);
  EXPECT_NEAR(acc.y, cols["com_y"].back(), 0.02);
  // The footsteps it wrote read back as a footstep file.
  const auto again = runApp("amr-gait", "--footsteps " + (dir / "gait" / "footsteps.csv").string() +
                                            " --dt 0.01 -o " + (dir / "again").string());
  EXPECT_EQ(again.code, 0) << again.output;
}

namespace {
void expectBadInput(const std::string& args, const std::string& words) {
  const auto r = runApp("amr-gait", args);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(words), std::string::npos) << args << "\n" << r.output;
}
}  // namespace

TEST(GaitApp, BadInputExitsTwoWithAMessage) {
  const fs::path dir = amr::test::tempDir("gait_app_bad");
  const std::string out = " -o " + (dir / "out").string();
  expectBadInput("--goal 2,0,0 --com-height 0" + out, "--com-height must be > 0");
  expectBadInput("--goal 2,0,0 --com-height -1" + out, "--com-height must be > 0");
  expectBadInput("--goal 2,0" + out, "--goal");
  expectBadInput(out, "exactly one of");
  std::ofstream(dir / "one.json") << R"({"found": true, "waypoints": [[1, 2]]})";
  expectBadInput("--path " + (dir / "one.json").string() + out, "at least two distinct points");
  std::ofstream(dir / "overlap.csv") << "t_start,foot,x,y,yaw\n0,L,0,0.1,0\n0,R,0,-0.1,0\n2.2,L,0.05,-0.04,0\n";
  expectBadInput("--footsteps " + (dir / "overlap.csv").string() + out, "overlaps the stance foot");
  std::ofstream(dir / "long.csv") << "t_start,foot,x,y,yaw\n0,L,0,0.1,0\n0,R,0,-0.1,0\n2.2,L,0.5,0.1,0\n";
  expectBadInput("--footsteps " + (dir / "long.csv").string() + out, "exceeds --max-step-length");
  expectBadInput("--goal 2,0,0 --method foo" + out, "--method");
}

TEST(GaitApp, IniConfigAndDivergenceExitThree) {
  const fs::path dir = amr::test::tempDir("gait_app_ini");
  std::ofstream(dir / "c.ini") << "goal = \"1,0,0\"\nmethod = ismpc\ndt = 0.01\nhorizon = 1.0\ncom-height = 0.78\n";
  const auto r = runApp("amr-gait", "--config " + (dir / "c.ini").string() + " -o " + (dir / "ok").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto run = nlohmann::json::parse(amr::test::slurp(dir / "ok" / "run.json"));
  EXPECT_EQ(run["config"]["method"], "ismpc");
  EXPECT_DOUBLE_EQ(run["config"]["dt"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(run["config"]["com_height"].get<double>(), 0.78);
  EXPECT_GE(run["metrics"]["min_zmp_margin_m"].get<double>(), 0.0);
  // Plain MPC (no stability constraint): the CoM diverges -> exit 3, run.json incomplete, no other output.
  const auto d = runApp("amr-gait", "--config " + (dir / "c.ini").string() + " --no-stability -o " + (dir / "div").string());
  EXPECT_EQ(d.code, 3) << d.output;
  const auto drun = nlohmann::json::parse(amr::test::slurp(dir / "div" / "run.json"));
  EXPECT_FALSE(drun["complete"].get<bool>());
  EXPECT_TRUE(drun["metrics"]["diverged"].get<bool>());
  EXPECT_FALSE(fs::exists(dir / "div" / "steps.csv"));
}
