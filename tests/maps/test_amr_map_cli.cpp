// amr-map as a user runs it: exit codes, one-line errors, no output left behind on bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "amr_test_util.hpp"

namespace fs = std::filesystem;

namespace {
using amr::test::AppResult;
AppResult run(const std::string& args) { return amr::test::runApp("amr-map", args); }
fs::path tempDir(const std::string& name) { return amr::test::tempDir("cli_" + name); }
size_t countLines(const std::string& s) { return size_t(std::count(s.begin(), s.end(), '\n')); }
}  // namespace

TEST(AmrMapCli, HelpVersionInfoJson) {
  EXPECT_EQ(run("--help").code, 0);
  const auto v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.output.find("0."), std::string::npos);
  const auto d = tempDir("info");
  { std::ofstream(d / "m.map") << "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n"; }
  const auto r = run("info " + (d / "m.map").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["width"], 3);
  EXPECT_EQ(j["cells"]["occupied"], 1);
  EXPECT_EQ(j["cells"]["free"], 5);
}

TEST(AmrMapCli, BadInputExitTwoOneLineNoOutput) {
  const auto d = tempDir("bad");
  std::ofstream(d / "garbage.png") << "not an image at all";
  std::ofstream(d / "nores.yaml") << "image: x.pgm\norigin: [0,0,0]\n";
  std::ofstream(d / "negres.yaml") << "image: x.pgm\nresolution: -1\norigin: [0,0,0]\n";
  std::ofstream(d / "noimg.yaml") << "image: missing.pgm\nresolution: 0.05\norigin: [0,0,0]\n";
  std::ofstream(d / "short.map") << "type octile\nheight 2\nwidth 3\nmap\n...\n..\n";
  std::ofstream(d / "huge.map") << "type octile\nheight 99999999\nwidth 99999999\nmap\n";
  for (const char* in : {"missing.png", "garbage.png", "nores.yaml", "negres.yaml", "noimg.yaml", "short.map", "huge.map"}) {
    const fs::path out = d / "out.gridmap.gz";
    const auto r = run("convert " + (d / in).string() + " " + out.string());
    EXPECT_EQ(r.code, 2) << in << ": " << r.output;
    EXPECT_EQ(countLines(r.output), 1u) << in << ": " << r.output;
    EXPECT_NE(r.output.find(in), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << in;
  }
  // Nothing but the inputs is left in the folder (no temporary files either).
  EXPECT_EQ(size_t(std::distance(fs::directory_iterator(d), {})), 6u);
  EXPECT_EQ(run("convert").code, 2);             // missing arguments
  EXPECT_EQ(run("inflate a b").code, 2);         // --radius required
}

TEST(AmrMapCli, InflateAndRender) {
  const auto d = tempDir("inflate");
  { std::ofstream(d / "m.map") << "type octile\nheight 5\nwidth 5\nmap\n.....\n.....\n..@..\n.....\n.....\n"; }
  ASSERT_EQ(run("inflate " + (d / "m.map").string() + " " + (d / "c.map").string() + " --radius 1.0").code, 0);
  std::ifstream in(d / "c.map");
  std::string all((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(all.find(".....\n..@..\n.@@@.\n..@..\n....."), std::string::npos) << all;
  ASSERT_EQ(run("render " + (d / "m.map").string() + " " + (d / "m.png").string()).code, 0);
  EXPECT_GT(fs::file_size(d / "m.png"), 100u);
}
