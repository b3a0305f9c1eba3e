// amr-eval batch / report on a small manifest over amr-localize, amr-plan, amr-simulate and a peer tool.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "amr/core/csv.hpp"
#include "amr/core/plot.hpp"
#include "amr/eval/report.hpp"
#include "amr_test_util.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {
const fs::path kManifest = fs::path(AMR_SOURCE_DIR) / "tests/eval/data/small_manifest.yaml";

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

bool onPath(const std::string& tool) { return std::system(("command -v " + tool + " > /dev/null 2>&1").c_str()) == 0; }

// A subset of the manifest's runs: a filter, a planner and the no-path planner.
const char* kSubset = "--only office.ekf.beams=20 --only office.plan.method=astar.robot-radius=0.1 --only narrow.too-wide";
}  // namespace

TEST(Batch, RunsResumesAndResultsEqualRunJson) {
  const auto d = test::tempDir("eval_batch");
  auto r = test::runApp("amr-eval", "batch " + kManifest.string() + " -o " + (d / "b").string() + " -j 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("13 runs: 12 ran, 0 already complete, 1 failed"), std::string::npos) << r.output;
  const auto batch = CsvTable::read(d / "b/batch.csv");
  ASSERT_EQ(batch.rows(), 13u);
  for (size_t i = 0; i < batch.rows(); ++i) {
    const std::string id = batch.cell(i, batch.requireColumn("id"));
    const auto rj = readJson(d / "b/runs" / id / "run.json");
    // The run that finds no path is recorded (exit 3, complete false), the others are complete.
    EXPECT_EQ(rj["complete"].get<bool>(), id != "narrow.too-wide") << id;
    EXPECT_EQ(batch.cell(i, batch.requireColumn("status")), id == "narrow.too-wide" ? "failed" : "ran");
    if (id == "narrow.too-wide") {
      EXPECT_EQ(rj["exit_status"], 3);
    }
  }
  // The peer tool (not an amr app) got its run.json from the batch, with the metrics it wrote.
  EXPECT_EQ(readJson(d / "b/runs/u_trap.peer.s2/run.json")["metrics"]["seed"], 2);
  EXPECT_EQ(readJson(d / "b/runs/u_trap.peer.s2/run.json")["metrics"]["answer"], 42);

  // Resume: nothing complete is redone (end times unchanged), the failed run is retried.
  const auto before = readJson(d / "b/runs/office.ekf.beams=20/run.json")["end_time"];
  r = test::runApp("amr-eval", "batch " + kManifest.string() + " -o " + (d / "b").string() + " -j 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("13 runs: 0 ran, 12 already complete, 1 failed"), std::string::npos) << r.output;
  EXPECT_EQ(readJson(d / "b/runs/office.ekf.beams=20/run.json")["end_time"], before);

  // results.csv: one row per run, every metric column equal to the run's run.json.
  r = test::runApp("amr-eval", "report " + (d / "b").string() + " -o " + (d / "r").string() + " --no-plots");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto res = CsvTable::read(d / "r/results.csv");
  ASSERT_EQ(res.rows(), 13u);
  size_t compared = 0;
  for (size_t i = 0; i < res.rows(); ++i) {
    const auto rj = readJson(fs::path(res.cell(i, res.requireColumn("dir"))) / "run.json");
    std::vector<std::pair<std::string, nlohmann::json>> flat;
    eval::flattenJson("", rj["metrics"], flat);
    EXPECT_EQ(res.cell(i, res.requireColumn("app")), rj["tool"].get<std::string>());
    for (const auto& [k, v] : flat) {
      const std::string& cell = res.cell(i, res.requireColumn(k));
      ASSERT_TRUE(v.is_number()) << k;
      EXPECT_EQ(res.number(i, res.requireColumn(k)), v.get<double>()) << k << " in " << res.cell(i, 0);
      ++compared;
      (void)cell;
    }
  }
  EXPECT_GT(compared, 130u);
  // summary.csv: the two simulator seeds give mean/std of their path lengths.
  const auto sum = CsvTable::read(d / "r/summary.csv");
  bool found = false;
  for (size_t i = 0; i < sum.rows(); ++i)
    if (sum.cell(i, sum.requireColumn("variant")) == "sim" && sum.cell(i, sum.requireColumn("metric")) == "path_length_m") {
      const double a = readJson(d / "b/runs/u_trap.sim.s1/run.json")["metrics"]["path_length_m"];
      const double b = readJson(d / "b/runs/u_trap.sim.s2/run.json")["metrics"]["path_length_m"];
      EXPECT_NEAR(sum.number(i, sum.requireColumn("mean")), (a + b) / 2, 1e-12);
      EXPECT_NEAR(sum.number(i, sum.requireColumn("std")), std::abs(a - b) / std::sqrt(2.0), 1e-12);
      found = true;
    }
  EXPECT_TRUE(found);
}

TEST(Batch, BadManifestsExit2BeforeAnyRun) {
  const auto d = test::tempDir("eval_batch_bad");
  const std::string base = std::string("name: bad\nroot: ") + AMR_SOURCE_DIR + "\n";
  const std::string okData = "datasets:\n  - name: u\n    files: {map: maps/u_trap.yaml}\n";
  auto method = [&](const std::string& app, const std::string& args, const std::string& extra = "") {
    return base + okData + "methods:\n  - name: m\n    app: " + app + "\n    args: \"" + args + "\"\n" + extra;
  };
  struct Case {
    std::string yaml, message;
  } cases[] = {
      {method("amr-nonexistent", "--map {map}"), "unknown app 'amr-nonexistent'"},
      {base + "datasets:\n  - name: gone\n    files: {map: maps/nope.yaml}\nmethods:\n  - {name: m, app: amr-plan}\n",
       "dataset 'gone': file map 'maps/nope.yaml' not found"},
      {method("amr-plan", "--map {map} --robot-radiuss 0.2"), "amr-plan does not accept --robot-radiuss"},
      {method("amr-plan", "--map {map}", "    params: {--metod: [astar]}\n"), "amr-plan does not accept --metod"},
      {method("amr-simulate", "laser --map {map} --beamz 3"), "amr-simulate laser does not accept --beamz"},
      {method("amr-map", "infoo {map}"), "amr-map needs a subcommand"},
      {method("amr-plan", "--map {mapp}"), "unknown placeholder {mapp}"},
      {method("amr-plan", "--map {map} --seed {seed}"), "no seeds"},
      {base + okData + "methods: [\n", "bad.yaml:"},
      // Values the app itself rejects, found by its --check before any run starts.
      {method("amr-plan", "--map {map} --start 5.5,5 --goal 10.5,5", "    params: {--robot-radius: [0.2, -1]}\n"),
       "(run u.m.robot-radius=-1): amr-plan rejects it: --robot-radius must be >= 0"},
      {method("amr-plan", "--map {map} --start 0.01,0.01 --goal 10.5,5"), "amr-plan rejects it: --start"},
      {method("amr-simulate", "laser --map {map} --steps 10 --fov-deg 400"),
       "amr-simulate rejects it: --fov-deg must be in (0, 360]"},
  };
  for (const auto& c : cases) {
    std::ofstream(d / "bad.yaml") << c.yaml;
    const auto r = test::runApp("amr-eval", "batch " + (d / "bad.yaml").string() + " -o " + (d / "out").string());
    EXPECT_EQ(r.code, 2) << c.yaml << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("bad.yaml"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d / "out/runs")) << "a run started for\n" << c.yaml;
  }
}

// --check: the options and inputs are validated as in a run, nothing is written, exit 0 or 2.
TEST(Batch, AppsCheckWithoutRunningOrWriting) {
  const auto d = test::tempDir("eval_check");
  const std::string S = AMR_SOURCE_DIR;
  struct Case {
    std::string app, args;
    int code;
    std::string says;
  } cases[] = {
      {"amr-plan", "--map " + S + "/maps/u_trap.yaml --start 5.5,5 --goal 10.5,5", 0, "options and inputs are valid"},
      {"amr-plan", "--map " + S + "/maps/u_trap.yaml --start 5.5,5 --goal 10.5,5 --method nosuch", 2, "nosuch"},
      {"amr-plan", "--map " + S + "/maps/u_trap.yaml --start 55,5 --goal 10.5,5", 2, "outside the map"},
      {"amr-plan", "bench --queries " + S + "/bench/manifests/queries/u_trap.csv --map " + S + "/maps/u_trap.yaml", 0,
       "valid"},
      {"amr-localize", "--rawlog " + S + "/datasets/office_laser.rawlog --map " + S + "/maps/office.yaml --gt " + S +
                           "/datasets/office_laser.gt.tum", 0, "valid"},
      {"amr-localize", "--rawlog " + S + "/datasets/office_laser.rawlog --map " + S + "/maps/office.yaml --gt " + S +
                           "/datasets/office_laser.gt.tum --init-std 0,1,1", 2, "--init-std"},
      {"amr-slam", "--rawlog " + S + "/datasets/landmarks_unknown_ids.rawlog --association jcbb", 0, "valid"},
      {"amr-slam", "--rawlog " + S + "/datasets/landmarks_unknown_ids.rawlog --gate 2", 2, "--gate"},
      {"amr-simulate", "laser --map " + S + "/maps/u_trap.yaml", 0, "valid"},  // -o: the rawlog (and o.run/)
      {"amr-gait", "--goal 1,0,0", 0, "valid"},
      {"amr-gait", "--goal 1,0,0 --com-height -1", 2, "--com-height"},
      {"amr-import", "mrclam " + (d / "nowhere").string() + " --robot 2", 2, "nowhere"},
  };
  for (const auto& c : cases) {
    const auto r = test::runApp(c.app, "--check " + c.args + " -o " + (d / "o").string());
    EXPECT_EQ(r.code, c.code) << c.app << " " << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d / "o") || fs::exists(d / "o.run")) << c.app << " " << c.args << " wrote its output";
  }
}

TEST(Batch, EmittedJobsRunThroughGnuParallel) {
  if (!onPath("parallel")) GTEST_SKIP() << "GNU parallel not installed (Debian package parallel)";
  const auto d = test::tempDir("eval_batch_parallel");
  const std::string common = "batch " + kManifest.string() + " -o " + (d / "b").string() + " " + kSubset;
  auto r = test::runApp("amr-eval", common + " --emit-jobs " + (d / "jobs.txt").string() + " --emit-slurm " +
                                        (d / "array.sh").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string jobs = test::slurp(d / "jobs.txt");
  EXPECT_EQ(std::count(jobs.begin(), jobs.end(), '\n'), 3);
  const std::string slurm = test::slurp(d / "array.sh");
  EXPECT_NE(slurm.find("#SBATCH --array=1-3"), std::string::npos) << slurm;
  EXPECT_EQ(std::system(("bash -n " + (d / "array.sh").string()).c_str()), 0);
  // GNU parallel runs them (one fails by design: no path), then the batch finds the others complete.
  std::system(("parallel -j 2 --will-cite < " + (d / "jobs.txt").string() + " > /dev/null 2>&1").c_str());
  r = test::runApp("amr-eval", common);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("3 runs: 0 ran, 2 already complete, 1 failed"), std::string::npos) << r.output;
  EXPECT_EQ(readJson(d / "b/runs/narrow.too-wide/run.json")["exit_status"], 3);
}

TEST(Report, HtmlShowsItsPlotsInHeadlessChromium) {
  if (!onPath("chromium")) GTEST_SKIP() << "chromium not installed (Debian package chromium): report.html not rendered";
  const auto d = test::tempDir("eval_report_html");
  auto r = test::runApp("amr-eval", "batch " + kManifest.string() + " -o " + (d / "b").string() + " -j 2 " + kSubset);
  ASSERT_EQ(r.code, 0) << r.output;
  r = test::runApp("amr-eval", "report " + (d / "b").string() + " -o " + (d / "r").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto figures = readJson(d / "r/plots/figures.json");
  ASSERT_GE(figures.size(), 4u);  // ATE, error over time, planner success, planning time, step time
  const std::string html = test::slurp(d / "r/report.html");
  EXPECT_EQ(html.find("src=\"plots/"), std::string::npos) << "report.html must be self-contained";
  const fs::path shot = d / "shot.png";
  const std::string cmd = "cd " + d.string() + " && HOME=" + d.string() +
                          " chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,5000 "
                          "--screenshot=" + shot.string() + " file://" + (d / "r/report.html").string() +
                          " > chromium.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::slurp(d / "chromium.log");
  const cv::Mat img = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  // The page itself is grey on white; coloured pixels come only from the plots (matplotlib's tab10 fills and
  // lines). Count them per row and find the bands of rows that have some: one band per plot.
  std::vector<int> perRow(size_t(img.rows), 0);
  long total = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const auto p = img.at<cv::Vec3b>(y, x);
      const int mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
      if (mx - mn > 80) ++perRow[size_t(y)], ++total;
    }
  int bands = 0, blank = 1000;  // a new band starts after >= 60 rows without colour (the heading between plots)
  for (int y = 0; y < img.rows; ++y) {
    if (perRow[size_t(y)] == 0) {
      ++blank;
      continue;
    }
    if (blank >= 60) ++bands;
    blank = 0;
  }
  EXPECT_GT(total, 20000) << "plots not drawn in " << shot;
  EXPECT_GE(bands, int(figures.size())) << "expected one coloured band per plot in " << shot;
}

TEST(Report, SummaryStatistics) {
  const auto s = eval::summarize({4, 1, 3, 2});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(5.0 / 3.0), 1e-12);
  // t(0.975, 3) = 3.182446305 (tables); half width = t s / sqrt(n).
  EXPECT_NEAR(s.ciHi - s.mean, 3.182446305284263 * std::sqrt(5.0 / 3.0) / 2, 1e-9);
  EXPECT_NEAR(s.mean - s.ciLo, s.ciHi - s.mean, 1e-12);
  const auto one = eval::summarize({7});
  EXPECT_EQ(one.median, 7);
  EXPECT_TRUE(std::isnan(one.ciLo));
}

// The plotting layer: a figure of two panels is one PNG of the asked size, each panel drawn in its colour.
TEST(PlotLayer, PanelsRenderAtTheirSizeInTheirColours) {
  const auto d = test::tempDir("plot_layer");
  Figure f;
  f.file = "two.png";
  f.title = "two panels";
  f.columns = 2;
  f.width = 8;
  f.height = 3;
  for (const char* colour : {"red", "blue"}) {
    Figure p;
    p.kind = Figure::Kind::Line;
    Figure::Series s;
    s.color = colour;
    s.width = 4;
    for (int i = 0; i <= 20; ++i) s.x.push_back(i), s.y.push_back(std::sin(0.3 * i));
    p.series = {s};
    f.panels.push_back(p);
  }
  const auto files = renderFigures({f}, d);
  ASSERT_EQ(files.size(), 1u);
  const cv::Mat img = cv::imread((d / "two.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(img.cols, 800);
  ASSERT_EQ(img.rows, 300);
  int red[2] = {0, 0}, blue[2] = {0, 0};  // per half
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const auto p = img.at<cv::Vec3b>(y, x);  // BGR
      red[x >= 400] += p[2] > 200 && p[1] < 60 && p[0] < 60;
      blue[x >= 400] += p[0] > 200 && p[1] < 60 && p[2] < 60;
    }
  EXPECT_GT(red[0], 200);
  EXPECT_EQ(red[1], 0);
  EXPECT_GT(blue[1], 200);
  EXPECT_EQ(blue[0], 0);
  EXPECT_FALSE(fs::exists(d / "figures.json"));  // the description is kept only when asked (reports)
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().extension(), ".png") << e.path();
}
