// The bad-input suite: every app, fed malformed, truncated, empty, huge and inconsistent inputs, exits with
// the documented code and one "TOOL: error: ..." line naming the problem, never crashes, and never leaves an
// output directory that looks complete (run.json, when written, says "complete": false with that exit code).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>

#include "amr_test_util.hpp"

namespace fs = std::filesystem;
using amr::test::runApp;

namespace {

struct Case {
  std::string name;   ///< test label
  std::string app;    ///< binary in build/bin
  std::string args;   ///< {D} is the case's scratch folder, {S} the source tree
  int code;           ///< expected exit status
  std::string says;   ///< regex the error line must match (case-insensitive)
  std::string runDir; ///< run directory (relative to {D}) whose run.json must say incomplete, or ""
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string expand(std::string s, const fs::path& d) {
  s = std::regex_replace(s, std::regex("\\{D\\}"), d.string());
  s = std::regex_replace(s, std::regex("\\{S\\}"), std::string(AMR_SOURCE_DIR));
  return s;
}

void write(const fs::path& f, const std::string& bytes) {
  std::ofstream(f, std::ios::binary) << bytes;
}

std::string head(const fs::path& f, double fraction) {
  const std::string all = amr::test::slurp(f);
  return all.substr(0, size_t(double(all.size()) * fraction));
}

std::string noise(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (auto& c : s) c = char(rng() & 0xff);
  return s;
}

/// The inputs every case draws from, made once in a scratch folder.
void makeInputs(const fs::path& d) {
  const fs::path src = AMR_SOURCE_DIR;
  write(d / "empty.png", "");
  write(d / "noise.png", noise(4096, 1));
  write(d / "half.png", head(src / "maps/office.png", 0.5));
  write(d / "empty.yaml", "");
  write(d / "noimage.yaml", "resolution: 0.05\norigin: [0, 0, 0]\n");
  write(d / "missing_image.yaml", "image: nowhere.png\nresolution: 0.05\norigin: [0, 0, 0]\n"
                                  "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n");
  fs::copy_file(src / "maps/office.png", d / "office.png", fs::copy_options::overwrite_existing);
  write(d / "negres.yaml", "image: office.png\nresolution: -0.05\norigin: [0, 0, 0]\n"
                           "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n");
  write(d / "nanres.yaml", "image: office.png\nresolution: .nan\norigin: [0, 0, 0]\n"
                           "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n");
  write(d / "badorigin.yaml", "image: office.png\nresolution: 0.05\norigin: [0, zero]\n"
                              "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n");
  write(d / "garbage.yaml", ": : [ {\n\t- ]]\n");
  write(d / "huge.map", "type octile\nheight 2000000000\nwidth 2000000000\nmap\n....\n");
  write(d / "short.map", "type octile\nheight 4\nwidth 4\nmap\n....\n....\n");
  write(d / "badchar.map", "type octile\nheight 2\nwidth 2\nmap\n.?\n..\n");
  write(d / "noise.gridmap.gz", noise(2048, 2));
  write(d / "noise.pcd", noise(2048, 3));
  write(d / "header.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                          "WIDTH 1000000\nHEIGHT 1\nPOINTS 1000000\nDATA ascii\n1 2 3\n");
  write(d / "noise.bt", noise(2048, 4));
  write(d / "empty.rawlog", "");
  write(d / "noise.rawlog", noise(8192, 5));
  write(d / "half.rawlog", head(src / "datasets/office_laser.rawlog", 0.5));
  write(d / "empty.log", "");
  write(d / "noise.log.gz", noise(4096, 6));
  write(d / "text.log", "this is not a carmen log\nFLASER 3 1.0 2.0\n");
  fs::create_directories(d / "mrclam_empty");
  write(d / "vp.txt", "ODOMETRY 0 1 abc 0 0\n");
  write(d / "vp_ok.txt", "ODOMETRY 0 1 1 0 0 0.0001 0 0 4e-06 0 4e-06\n");
  write(d / "empty.tum", "");
  write(d / "text.tum", "# timestamp x y z qx qy qz qw\n0 a b c d e f g\n");
  write(d / "nan.tum", "0 nan 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n");
  write(d / "nan_landmarks.csv", "id,x,y\n1,nan,2\n");
  write(d / "short_landmarks.csv", "id,x\n1,2\n");
  write(d / "empty.scen", "");
  write(d / "noise.scen", "version 1\n0 arena.map 49 49 1 1 x y 3\n");
  write(d / "cfg_unknown_key.ini", "bogus-key = 3\n");
  write(d / "one_point_plan.json", R"({"found": true, "waypoints": [[1, 1]]})");
  write(d / "no_path_plan.json", R"({"found": false})");
  write(d / "overlap_footsteps.csv", "t_start,foot,x,y,yaw\n0,left,0,0.1,0\n0.8,right,0,0.1,0\n1.6,left,0.2,0.1,0\n");
  write(d / "far_footsteps.csv", "t_start,foot,x,y,yaw\n0,left,0,0.1,0\n0.8,right,5,-0.1,0\n1.6,left,10,0.1,0\n");
  write(d / "text_gt_landmarks.txt", "a b c\n");
}

// clang-format off
const std::vector<Case> kCases = {
  // amr-map: every map format, empty / noise / truncated / inconsistent / huge
  {"map_missing_file",      "amr-map", "info {D}/nowhere.yaml", 2, "nowhere\\.yaml", ""},
  {"map_empty_png",         "amr-map", "info {D}/empty.png", 2, "empty\\.png", ""},
  {"map_noise_png",         "amr-map", "info {D}/noise.png", 2, "noise\\.png", ""},
  {"map_truncated_png",     "amr-map", "info {D}/half.png", 2, "half\\.png", ""},
  {"map_empty_yaml",        "amr-map", "info {D}/empty.yaml", 2, "empty\\.yaml", ""},
  {"map_yaml_no_image",     "amr-map", "info {D}/noimage.yaml", 2, "noimage\\.yaml.*image", ""},
  {"map_yaml_missing_image","amr-map", "info {D}/missing_image.yaml", 2, "nowhere\\.png", ""},
  {"map_yaml_negative_res", "amr-map", "info {D}/negres.yaml", 2, "negres\\.yaml.*resolution", ""},
  {"map_yaml_nan_res",      "amr-map", "info {D}/nanres.yaml", 2, "nanres\\.yaml.*resolution", ""},
  {"map_yaml_bad_origin",   "amr-map", "info {D}/badorigin.yaml", 2, "badorigin\\.yaml.*origin", ""},
  {"map_yaml_garbage",      "amr-map", "info {D}/garbage.yaml", 2, "garbage\\.yaml", ""},
  {"map_movingai_huge",     "amr-map", "info {D}/huge.map", 2, "huge\\.map", ""},
  {"map_movingai_short",    "amr-map", "info {D}/short.map", 2, "short\\.map", ""},
  {"map_movingai_badchar",  "amr-map", "info {D}/badchar.map", 2, "badchar\\.map", ""},
  {"map_gridmap_noise",     "amr-map", "info {D}/noise.gridmap.gz", 2, "noise\\.gridmap\\.gz", ""},
  {"map_gridmap_huge_extent", "amr-map", "info {S}/tests/fuzz/regressions/gridmap/extent_declares_3e9_cells.gridmap", 2, "declares a grid larger than the file can hold", ""},
  {"map_pcd_noise",         "amr-map", "convert {D}/noise.pcd {D}/out_noise.png", 2, "noise\\.pcd", ""},
  {"map_pcd_truncated",     "amr-map", "convert {D}/header.pcd {D}/out_header.png", 2, "header\\.pcd", ""},
  {"map_octomap_noise",     "amr-map", "convert {D}/noise.bt {D}/out_bt.png", 2, "noise\\.bt", ""},
  {"map_unknown_extension", "amr-map", "convert {S}/maps/office.yaml {D}/office.xyz", 2, "office\\.xyz", ""},
  {"map_inflate_negative",  "amr-map", "inflate {S}/maps/office.yaml {D}/c.png --radius -1", 2, "radius", ""},
  {"map_config_unknown_key","amr-map", "--config {D}/cfg_unknown_key.ini info {S}/maps/office.yaml", 2, "bogus", ""},
  {"map_from_rawlog_noise", "amr-map", "from-rawlog {D}/noise.rawlog --poses {S}/datasets/office_laser.gt.tum -o {D}/fr/map.yaml --log-dir {D}/fr_run", 2, "noise\\.rawlog", "fr_run"},
  {"map_from_rawlog_poses", "amr-map", "from-rawlog {S}/datasets/office_laser.rawlog --poses {D}/text.tum -o {D}/fr2/map.yaml --log-dir {D}/fr2_run", 2, "text\\.tum", "fr2_run"},
  // amr-simulate
  {"sim_bad_map",           "amr-simulate", "laser --map {D}/garbage.yaml -o {D}/sim/a.rawlog --log-dir {D}/sim_run", 2, "garbage\\.yaml", "sim_run"},
  {"sim_negative_steps",    "amr-simulate", "laser --map {S}/maps/office.yaml -o {D}/sim2/a.rawlog --steps -5", 2, "steps", ""},
  {"sim_seed_not_number",   "amr-simulate", "laser --map {S}/maps/office.yaml -o {D}/sim3/a.rawlog --seed abc", 2, "seed", ""},
  {"sim_bad_area",          "amr-simulate", "landmarks --random 10 --area 5,0,0,5 -o {D}/sim4/a.rawlog --log-dir {D}/sim4_run", 2, "area", "sim4_run"},
  {"sim_bad_odo_scale",     "amr-simulate", "landmarks --random 10 --odo-scale 0,1 -o {D}/sim5/a.rawlog --log-dir {D}/sim5_run", 2, "odo-scale", "sim5_run"},
  // amr-import: CARMEN, MRCLAM, Victoria Park
  {"import_carmen_missing", "amr-import", "carmen {D}/nowhere.log -o {D}/imp/a.rawlog --log-dir {D}/imp_run", 2, "nowhere\\.log", "imp_run"},
  {"import_carmen_empty",   "amr-import", "carmen {D}/empty.log -o {D}/imp2/a.rawlog --log-dir {D}/imp2_run", 2, "empty\\.log", "imp2_run"},
  {"import_carmen_noise_gz","amr-import", "carmen {D}/noise.log.gz -o {D}/imp3/a.rawlog --log-dir {D}/imp3_run", 2, "noise\\.log\\.gz", "imp3_run"},
  {"import_carmen_text",    "amr-import", "carmen {D}/text.log -o {D}/imp4/a.rawlog --log-dir {D}/imp4_run", 2, "text\\.log", "imp4_run"},
  {"import_mrclam_empty",   "amr-import", "mrclam {D}/mrclam_empty -o {D}/imp5/a.rawlog --log-dir {D}/imp5_run", 2, "mrclam_empty", "imp5_run"},
  {"import_mrclam_robot",   "amr-import", "mrclam {D}/mrclam_empty --robot 9 -o {D}/imp6/a.rawlog --log-dir {D}/imp6_run", 2, "robot", "imp6_run"},
  {"import_vp_garbage",     "amr-import", "victoria-park {D}/vp.txt -o {D}/imp7/a.rawlog --log-dir {D}/imp7_run", 2, "vp\\.txt", "imp7_run"},
  {"import_vp_gps_no_var",  "amr-import", "victoria-park {D}/vp_ok.txt --gps {S}/tests/fuzz/regressions/mat_file/little.mat -o {D}/imp8/a.rawlog --log-dir {D}/imp8_run", 2, "little\\.mat: no variable 'timeGps'", "imp8_run"},
  {"import_vp_dr_not_mat",  "amr-import", "victoria-park {D}/vp_ok.txt --dr {D}/vp.txt -o {D}/imp9/a.rawlog --log-dir {D}/imp9_run", 2, "vp\\.txt: not a MATLAB 5 MAT-file|vp\\.txt: shorter than", "imp9_run"},
  // amr-localize
  {"loc_noise_rawlog",      "amr-localize", "--rawlog {D}/noise.rawlog --map {S}/maps/office.yaml --init 1,1,0 -o {D}/loc", 2, "noise\\.rawlog", "loc"},
  {"loc_huge_scan_rawlog",  "amr-localize", "--rawlog {S}/tests/fuzz/regressions/rawlog/scan_declares_4GiB.rawlog --map {S}/maps/office.yaml --init 1,1,0 -o {D}/loc8", 2, "declares a length larger than the file can hold", "loc8"},
  {"loc_empty_rawlog",      "amr-localize", "--rawlog {D}/empty.rawlog --map {S}/maps/office.yaml --init 1,1,0 -o {D}/loc2", 2, "empty\\.rawlog", "loc2"},
  {"loc_bad_map",           "amr-localize", "--rawlog {S}/datasets/office_laser.rawlog --map {D}/half.png --init 1,1,0 -o {D}/loc3", 2, "half\\.png", "loc3"},
  {"loc_nan_init",          "amr-localize", "--rawlog {S}/datasets/office_laser.rawlog --map {S}/maps/office.yaml --init nan,1,0 -o {D}/loc4", 2, "init", ""},
  {"loc_bad_gt",            "amr-localize", "--rawlog {S}/datasets/office_laser.rawlog --map {S}/maps/office.yaml --gt {D}/text.tum -o {D}/loc5", 2, "text\\.tum", "loc5"},
  {"loc_nan_landmarks",     "amr-localize", "--rawlog {S}/datasets/landmarks.rawlog --landmarks {D}/nan_landmarks.csv --init 1,1,0 -o {D}/loc6", 2, "nan_landmarks\\.csv", "loc6"},
  {"loc_negative_calibration_std", "amr-localize", "--rawlog {S}/datasets/landmarks.rawlog --landmarks {S}/datasets/landmarks.landmarks.csv --init 1,1,0 --odo-calibration-std -0.1,0.1 -o {D}/loc9", 2, "odo-calibration-std", "loc9"},
  {"loc_bad_integration",   "amr-localize", "--rawlog {S}/datasets/office_laser.rawlog --map {S}/maps/office.yaml --integration magic -o {D}/loc7", 2, "integration", ""},
  // amr-plan
  {"plan_bad_map",          "amr-plan", "--map {D}/noise.png --start 1,1 --goal 2,2 -o {D}/plan", 2, "noise\\.png", "plan"},
  {"plan_start_outside",    "amr-plan", "--map {S}/maps/office.yaml --start -100,-100 --goal 2,2 -o {D}/plan2", 2, "start", "plan2"},
  {"plan_start_on_blocked_border", "amr-plan", "--map {S}/maps/maze.yaml --start 0.5,0.5 --goal 9.5,9.5 --robot-radius 0.35 -o {D}/plan7", 2, "start.*collision", "plan7"},
  {"plan_bad_method",       "amr-plan", "--map {S}/maps/office.yaml --start 1,1 --goal 2,2 --method teleport -o {D}/plan3", 2, "teleport", ""},
  {"plan_start_not_numbers","amr-plan", "--map {S}/maps/office.yaml --start one,two --goal 2,2 -o {D}/plan4", 2, "start", ""},
  {"plan_scen_empty",       "amr-plan", "bench --scen {D}/empty.scen --method astar -o {D}/plan5", 2, "empty\\.scen", "plan5"},
  {"plan_scen_noise",       "amr-plan", "bench --scen {D}/noise.scen --method astar -o {D}/plan6", 2, "noise\\.scen", "plan6"},
  // amr-slam
  {"slam_noise_rawlog",     "amr-slam", "--rawlog {D}/noise.rawlog -o {D}/slam", 2, "noise\\.rawlog", "slam"},
  {"slam_no_observations",  "amr-slam", "--rawlog {S}/datasets/office_laser.rawlog -o {D}/slam2", 2, "office_laser\\.rawlog.*range-bearing", "slam2"},
  {"slam_bad_association",  "amr-slam", "--rawlog {S}/datasets/landmarks.rawlog --association magic -o {D}/slam3", 2, "association", ""},
  {"slam_bad_gt_landmarks", "amr-slam", "--rawlog {S}/datasets/landmarks.rawlog --gt-landmarks {D}/text_gt_landmarks.txt -o {D}/slam4", 2, "text_gt_landmarks\\.txt", "slam4"},
  {"slam_negative_range_rel", "amr-slam", "--rawlog {S}/datasets/landmarks.rawlog --range-std-rel -0.1 -o {D}/slam6", 2, "range-std-rel", "slam6"},
  {"slam_negative_std",     "amr-slam", "--rawlog {S}/datasets/landmarks.rawlog --range-std -1 -o {D}/slam5", 2, "range-std", ""},
  {"slam_point_calibration", "amr-slam", "--rawlog {S}/datasets/landmarks.rawlog --robot point --odo-calibration -o {D}/slam6", 2, "odo-calibration", ""},
  // amr-gait
  {"gait_no_source",        "amr-gait", "-o {D}/gait", 2, "--goal", ""},
  {"gait_com_height",       "amr-gait", "--goal 2,0,0 --com-height -0.5 -o {D}/gait2", 2, "com-height", ""},
  {"gait_one_point_path",   "amr-gait", "--path {D}/one_point_plan.json -o {D}/gait3", 2, "one_point_plan\\.json.*two distinct points", ""},
  {"gait_no_path",          "amr-gait", "--path {D}/no_path_plan.json -o {D}/gait4", 2, "no_path_plan\\.json", ""},
  {"gait_overlapping_steps","amr-gait", "--footsteps {D}/overlap_footsteps.csv -o {D}/gait5", 2, "overlap_footsteps\\.csv", ""},
  {"gait_steps_too_long",   "amr-gait", "--footsteps {D}/far_footsteps.csv -o {D}/gait6", 2, "far_footsteps\\.csv", ""},
  {"gait_noise_footsteps",  "amr-gait", "--footsteps {D}/noise.rawlog -o {D}/gait7", 2, "noise\\.rawlog", ""},
  // amr-eval
  {"eval_empty_tum",        "amr-eval", "traj --est {D}/empty.tum --gt {S}/datasets/office_laser.gt.tum -o {D}/ev", 2, "empty\\.tum", "ev"},
  {"eval_text_tum",         "amr-eval", "traj --est {D}/text.tum --gt {S}/datasets/office_laser.gt.tum -o {D}/ev2", 2, "text\\.tum", "ev2"},
  {"eval_nan_tum",          "amr-eval", "traj --est {D}/nan.tum --gt {S}/datasets/office_laser.gt.tum -o {D}/ev3", 2, "nan\\.tum", "ev3"},
  {"eval_short_landmarks",  "amr-eval", "landmarks --est {D}/short_landmarks.csv --gt {S}/datasets/landmarks.landmarks.csv -o {D}/ev4", 2, "short_landmarks\\.csv", "ev4"},
};
// clang-format on

class BadInput : public ::testing::TestWithParam<Case> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(amr::test::tempDir("bad_input"));
    makeInputs(*dir_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* BadInput::dir_ = nullptr;

TEST_P(BadInput, ExitsWithOneClearLineAndNoCompleteOutput) {
  const Case& c = GetParam();
  const fs::path d = *dir_;
  const auto r = runApp(c.app, expand(c.args, d));
  SCOPED_TRACE(c.app + " " + expand(c.args, d) + "\n" + r.output);
  EXPECT_EQ(r.code, c.code);
  // Exactly one error line, "TOOL: error: ...", that says what the case expects.
  std::smatch m;
  const std::regex errLine("(^|\\n)(amr-[a-z]+): error: ([^\\n]*)");
  ASSERT_TRUE(std::regex_search(r.output, m, errLine)) << "no 'TOOL: error:' line";
  EXPECT_EQ(m[2].str(), c.app);
  EXPECT_TRUE(std::regex_search(m[3].str(), std::regex(c.says, std::regex::icase)))
      << "message '" << m[3].str() << "' does not match /" << c.says << "/";
  const std::string rest = m.suffix();
  EXPECT_FALSE(std::regex_search(rest, errLine)) << "more than one error line";
  for (const char* crash : {"Sanitizer", "runtime error:", "Segmentation", "terminate called", "Aborted"})
    EXPECT_EQ(r.output.find(crash), std::string::npos) << crash;
  // Nothing that looks complete: a run.json, where one is written, records the failure as it happened.
  if (!c.runDir.empty()) {
    const fs::path rj = d / c.runDir / "run.json";
    if (fs::exists(rj)) {
      const auto j = nlohmann::json::parse(amr::test::slurp(rj));
      EXPECT_EQ(j.at("complete"), false);
      EXPECT_EQ(j.at("exit_status"), c.code);
      EXPECT_EQ(j.at("error").get<std::string>(), m[3].str());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryApp, BadInput, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return info.param.name; });

}  // namespace
