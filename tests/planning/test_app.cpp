// amr-plan end to end: outputs and exit codes (0 found, 3 no path, 2 bad input) with clear messages.
#include <gtest/gtest.h>

#include "amr_test_util.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string out;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(AMR_BIN_DIR) + "/amr-plan " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

nlohmann::json readJson(const fs::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

class AppTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = amr::test::tempDir(std::string("plan_app_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    // A 40 x 20 map, 0.1 m cells, with a wall splitting it except for a door; a sealed pocket at the right.
    cv::Mat img(20, 40, CV_8U, cv::Scalar(254));
    for (int r = 0; r < 20; ++r) img.at<uint8_t>(r, 15) = 0;
    for (int r = 8; r < 12; ++r) img.at<uint8_t>(r, 15) = 254;
    for (int r = 2; r < 9; ++r)
      for (int c = 30; c < 38; ++c) img.at<uint8_t>(r, c) = (r == 2 || r == 8 || c == 30 || c == 37) ? 0 : 254;
    cv::imwrite((dir / "plan_room.png").string(), img);
    std::ofstream(dir / "plan_room.yaml") << "image: plan_room.png\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    map = (dir / "plan_room.yaml").string();
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
  std::string map;
};

}  // namespace

TEST_F(AppTest, FindsPathWritesOutputs) {
  for (const char* m : {"astar", "retraction", "retraction-exact", "trapezoid", "quadtree"}) {
    const fs::path out = dir / m;
    const Result r = run("--map " + map + " --start 0.5,0.5 --goal 2.5,1.5 --method " + m + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << m << ": " << r.out;
    const auto plan = readJson(out / "plan.json");
    EXPECT_TRUE(plan["found"].get<bool>());
    EXPECT_GT(plan["length"].get<double>(), 2.0);  // at least the straight distance 2.24 m... minus nothing
    EXPECT_GE(plan["length"].get<double>(), std::hypot(2.0, 1.0) - 1e-9);
    const auto& wp = plan["waypoints"];
    ASSERT_GE(wp.size(), 2u);
    EXPECT_NEAR(wp.front()[0].get<double>(), 0.5, 1e-9);
    EXPECT_NEAR(wp.back()[1].get<double>(), 1.5, 1e-9);
    EXPECT_TRUE(fs::exists(out / "plan.csv"));
    EXPECT_TRUE(fs::exists(out / "plan.png"));
    const auto runj = readJson(out / "run.json");
    EXPECT_TRUE(runj["complete"].get<bool>());
    EXPECT_TRUE(runj["metrics"]["found"].get<bool>());
  }
}

// --spline (every method): the raw, shortcut and spline lengths reported separately, each not longer than the
// previous; the app itself refuses to write a colliding path (exit 1), so exit 0 means collision-free.
TEST_F(AppTest, SplineSmoothingReportedSeparately) {
  for (const char* m : {"astar", "retraction", "trapezoid", "birrt", "apf-bestfirst"}) {
    const fs::path out = dir / m;
    const Result r = run("--map " + map + " --start 0.3,1.8 --goal 2.5,1.8 --method " + m + " --spline -o " +
                         out.string());  // through the door (y 0.8-1.2 m): it must bend
    ASSERT_EQ(r.code, 0) << m << ": " << r.out;
    const auto plan = readJson(out / "plan.json");
    const double raw = plan["raw_length"], shortcut = plan["shortcut_length"], spline = plan["length"];
    EXPECT_LE(shortcut, raw + 1e-9) << m;
    EXPECT_LE(spline, shortcut + 1e-9) << m;
    EXPECT_GE(spline, std::hypot(1.2, 0.6) + std::hypot(0.9, 0.6) - 1e-9) << m;  // below y 1.2 m in the wall
    EXPECT_TRUE(plan["stats"]["spline_fitted"].get<bool>()) << m;
    EXPECT_GT(plan["stats"]["spline_max_curvature"].get<double>(), 0) << m;  // it bends through the door
    EXPECT_GT(plan["waypoints"].size(), plan["raw_waypoints"].size() / 4) << m;
  }
}

TEST_F(AppTest, NoPathExitsThree) {
  // Goal inside the sealed pocket (pixels rows 3..7, cols 31..36 -> x 3.1..3.7, y 1.2..1.7).
  const fs::path out = dir / "nopath";
  const Result r = run("--map " + map + " --start 0.5,0.5 --goal 3.4,1.45 --method trapezoid -o " + out.string());
  EXPECT_EQ(r.code, 3) << r.out;
  const auto plan = readJson(out / "plan.json");
  EXPECT_FALSE(plan["found"].get<bool>());
  EXPECT_FALSE(plan["reason"].get<std::string>().empty());
  EXPECT_FALSE(readJson(out / "run.json")["complete"].get<bool>());
}

TEST_F(AppTest, BadInputsExitTwo) {
  const std::string o = " -o " + (dir / "bad").string();
  auto expect2 = [&](const std::string& args, const std::string& needle) {
    const Result r = run(args + o);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << args << "\n" << r.out;
  };
  expect2("--map " + map + " --start 9,9 --goal 1,1", "outside the map");
  expect2("--map " + map + " --start 1.55,0.5 --goal 0.5,0.5", "in collision");
  expect2("--map " + map + " --start 0.5,0.5 --goal 0.5,0.5", "same point");
  expect2("--map " + map + " --start 1.32,0.5 --goal 0.5,0.5 --robot-radius 0.3", "in collision");
  expect2("--map " + map + " --start a,b --goal 1,1", "--start");
  expect2("--map " + map + " --start 0.5,0.5 --goal 1,1 --method nosuch", "unknown planner");
  expect2("--map " + map + " --start 0.5,0.5 --goal 1,1 --method rrt --seed x12", "--seed");
  expect2("--map " + map + " --start 0.5,0.5 --goal 1,1 --method rrt --seed -3", "--seed");
  expect2("--map " + map + " --start 0.5,0.5 --goal 1,1 --method rrt --step -1", "--step");
  expect2("--map " + map + " --start 0.5,0.5 --goal 1,1 --method rrt-unicycle --turn-rate 0", "cannot turn");
  expect2("--map " + map + " --start 0.5,0.5 --goal 1,1 --method astar --roadmap r.json", "--roadmap");
  // An empty map file.
  std::ofstream(dir / "plan_empty.pgm").close();
  expect2("--map " + (dir / "plan_empty.pgm").string() + " --start 0.5,0.5 --goal 1,1", "plan_empty.pgm");
  // A map with no free cell.
  cv::imwrite((dir / "plan_black.png").string(), cv::Mat(10, 10, CV_8U, cv::Scalar(0)));
  expect2("--map " + (dir / "plan_black.png").string() + " --start 0.1,0.1 --goal 0.3,0.3", "no free cell");
  // A polygon file with a self-intersecting polygon.
  std::ofstream(dir / "plan_bowtie.poly") << "bounds 0 0 10 10\npolygon 1,1 5,5 5,1 1,5\n";
  expect2("--map " + (dir / "plan_bowtie.poly").string() + " --start 8,8 --goal 9,9", "self-intersecting");
  // A .scen naming a missing map.
  std::ofstream(dir / "plan_missing.scen") << "version 1\n0\tnowhere.map\t10\t10\t1\t1\t2\t2\t1.41421356\n";
  expect2("bench --scen " + (dir / "plan_missing.scen").string(), "nowhere.map");
}

TEST_F(AppTest, HugeMapIsRefusedClearly) {
  // 20000 x 20000 cells (a PNG of a few hundred kB): refused with a clear message, not an out-of-memory crash.
  cv::imwrite((dir / "plan_huge.png").string(), cv::Mat(20000, 20000, CV_8U, cv::Scalar(254)));
  const Result r = run("--map " + (dir / "plan_huge.png").string() + " --start 1,1 --goal 2,2 -o " + (dir / "h").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("more than --max-cells"), std::string::npos) << r.out;
}

TEST_F(AppTest, PolygonFileTrapezoidsExact) {
  std::ofstream(dir / "plan_world.poly") << "bounds 0 0 10 6\npolygon 2,1 4,1.5 3,4\npolygon 6,0.5 9,1 9,5 7.5,3 6,5\n";
  const fs::path out = dir / "poly";
  const Result r = run("--map " + (dir / "plan_world.poly").string() + " --start 1,1 --goal 9.5,5.5 --method trapezoid -o " +
                       out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto plan = readJson(out / "plan.json");
  EXPECT_TRUE(plan["stats"]["exact_polygons"].get<bool>());
  EXPECT_GE(plan["length"].get<double>(), std::hypot(8.5, 4.5) - 1e-9);
}

TEST_F(AppTest, BenchWritesResultsAndOmplLog) {
  const auto scen = amr::planning::test::dataset("movingai-grid-benchmarks/arena.map.scen");
  if (!fs::exists(scen)) GTEST_SKIP() << "dataset not found at " << scen;
  const fs::path out = dir / "bench";
  const Result r = run("bench --scen " + scen.string() + " --method astar -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = readJson(out / "summary.json");
  EXPECT_EQ(s["problems"].get<int>(), 130);
  EXPECT_EQ(s["solved"].get<int>(), 130);
  EXPECT_LT(s["max_abs_length_error"].get<double>(), 1e-4);
  std::ifstream csv(out / "results.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "id,method,seed,solved,length,optimal,ratio,time_ms,smoothed_length");
  int rows = 0;
  for (std::string l; std::getline(csv, l);) ++rows;
  EXPECT_EQ(rows, 130);
  std::ifstream log(out / "benchmark.log");
  std::stringstream ss;
  ss << log.rdbuf();
  EXPECT_NE(ss.str().find("130 runs per planner"), std::string::npos);
  EXPECT_NE(ss.str().find("1 planners\namr_astar\n"), std::string::npos);
  EXPECT_NE(ss.str().find("\n130 runs\n"), std::string::npos);
}

TEST_F(AppTest, RoadmapIsSavedReusedAndRefusedForAnotherMap) {
  const std::string office = std::string(AMR_SOURCE_DIR) + "/maps/office.yaml";
  const std::string maze = std::string(AMR_SOURCE_DIR) + "/maps/maze.yaml";
  const fs::path rm = dir / "office_roadmap.json";
  const Result a = run("--map " + office + " --start 1.5,3 --goal 18,10.5 --method prm --roadmap " + rm.string() +
                       " -o " + (dir / "prm1").string());
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_TRUE(fs::exists(rm));
  const Result b = run("--map " + office + " --start 2,9 --goal 17,2 --method prm --roadmap " + rm.string() + " -o " +
                       (dir / "prm2").string());
  ASSERT_EQ(b.code, 0) << b.out;
  const auto plan = readJson(dir / "prm2" / "plan.json");
  EXPECT_GT(plan["stats"]["roadmap_loaded_nodes"].get<int>(), 0);
  EXPECT_EQ(plan["stats"]["learned_nodes"].get<int>(), 0);
  const Result c = run("--map " + maze + " --start 0.5,0.5 --goal 9.5,9.5 --method prm --roadmap " + rm.string() +
                       " -o " + (dir / "prm3").string());
  EXPECT_EQ(c.code, 2) << c.out;
  EXPECT_NE(c.out.find("another map"), std::string::npos) << c.out;
}

TEST_F(AppTest, BenchQueriesSeveralMethodsAndSeedsInOneOmplLog) {
  const std::string office = std::string(AMR_SOURCE_DIR) + "/maps/office.yaml";
  std::ofstream(dir / "q.csv") << "sx,sy,gx,gy\n1.5,3,18,10.5\n2,9,17,2\n";
  const fs::path out = dir / "qbench";
  const Result r = run("bench --queries " + (dir / "q.csv").string() + " --map " + office +
                       " --method prm,rrt,birrt --seeds 3 --robot-radius 0.2 --smooth -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = readJson(out / "summary.json");
  for (const char* m : {"prm", "rrt", "birrt"}) {
    EXPECT_EQ(s["methods"][m]["runs"].get<int>(), 6) << m;
    EXPECT_EQ(s["methods"][m]["solved"].get<int>(), 6) << m;
    EXPECT_EQ(s["methods"][m]["collision_free"].get<int>(), 6) << m;
    EXPECT_LE(s["methods"][m]["median_smoothed_length"].get<double>(), s["methods"][m]["median_length"].get<double>());
  }
  // Planner Arena's converter reads the log into one database with three planners and 18 runs.
  if (std::system("command -v ompl_benchmark_statistics > /dev/null 2>&1") != 0 ||
      std::system("command -v sqlite3 > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "ompl_benchmark_statistics (ompl-demos) or sqlite3 not installed";
  const fs::path db = dir / "bench.db";
  const Result conv = [&] {
    const std::string cmd = "ompl_benchmark_statistics " + (out / "benchmark.log").string() + " -d " + db.string() +
                            " 2>&1 && sqlite3 " + db.string() +
                            " 'SELECT plannerConfigs.name, COUNT(*), SUM(solved), COUNT(DISTINCT seed) FROM runs JOIN "
                            "plannerConfigs ON runs.plannerid = plannerConfigs.id GROUP BY plannerConfigs.name ORDER BY "
                            "plannerConfigs.name;'";
    FILE* p = popen(cmd.c_str(), "r");
    std::string o;
    std::array<char, 4096> buf{};
    while (size_t n = fread(buf.data(), 1, buf.size(), p)) o.append(buf.data(), n);
    const int st = pclose(p);
    return Result{WIFEXITED(st) ? WEXITSTATUS(st) : -1, o};
  }();
  ASSERT_EQ(conv.code, 0) << conv.out;
  EXPECT_NE(conv.out.find("amr_birrt|6|6|3\namr_prm|6|6|3\namr_rrt|6|6|3"), std::string::npos) << conv.out;
}

TEST_F(AppTest, PlainApfStuckInTheUTrapExitsThreeWithTheMinimum) {
  const std::string u = std::string(AMR_SOURCE_DIR) + "/maps/u_trap.yaml";
  const Result r = run("--map " + u + " --start 5.5,5 --goal 10.5,5 --method apf -o " + (dir / "apf").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("local minimum of the potential at (6."), std::string::npos) << r.out;
  const auto plan = readJson(dir / "apf" / "plan.json");
  EXPECT_TRUE(plan["stats"]["local_minimum"].get<bool>());
  for (const char* m : {"apf-bestfirst", "navfn", "vortex"}) {
    const Result ok = run("--map " + u + " --start 5.5,5 --goal 10.5,5 --method " + m + " -o " + (dir / m).string());
    EXPECT_EQ(ok.code, 0) << m << ": " << ok.out;
    EXPECT_TRUE(fs::exists(dir / m / "plan.png"));
  }
}
