#include <gtest/gtest.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/serialization/CArchive.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <random>

#include "amr/core/error.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/maps/mrpt_conversion.hpp"
#include "amr_test_util.hpp"

namespace fs = std::filesystem;
using namespace amr;
using maps::OccupancyGrid;

namespace {
const fs::path kRosMaps = amr::test::sharedDatasets() / "ros-occupancy-maps";

fs::path tempDir(const std::string& name) { return amr::test::tempDir("maps_" + name); }

// MRPT cell value p is the probability of being free: 0 occupied, 0.5 unknown, 1 free.
int mrptState(float pFree) { return pFree < 0.25f ? 1 : (pFree > 0.75f ? 0 : -1); }
int ourState(int8_t v) { return v < 0 ? -1 : (OccupancyGrid::isOccupiedValue(v) ? 1 : 0); }

void expectSameAsMrpt(const OccupancyGrid& ours, const mrpt::maps::COccupancyGridMap2D& m, const std::string& what,
                      double originTol = 1e-4) {
  ASSERT_EQ(ours.width(), int(m.getSizeX())) << what;
  ASSERT_EQ(ours.height(), int(m.getSizeY())) << what;
  EXPECT_NEAR(ours.resolution(), m.getResolution(), 1e-6) << what;
  EXPECT_NEAR(ours.origin().x, m.getXMin(), originTol) << what;
  EXPECT_NEAR(ours.origin().y, m.getYMin(), originTol) << what;
  size_t mismatches = 0;
  for (int r = 0; r < ours.height(); ++r)
    for (int c = 0; c < ours.width(); ++c)
      if (ourState(ours.at(c, r)) != mrptState(m.getCell(c, r))) ++mismatches;
  EXPECT_EQ(mismatches, 0u) << what;
}

// A seeded random trinary grid with some structure.
OccupancyGrid randomGrid(int w, int h, unsigned seed, double res = 0.05, Pose2 origin = {}) {
  OccupancyGrid g(w, h, res, origin, OccupancyGrid::kFree);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, 9);
  for (auto& v : g.cells()) {
    const int k = d(rng);
    v = k < 2 ? OccupancyGrid::kOccupied : (k < 3 ? OccupancyGrid::kUnknown : OccupancyGrid::kFree);
  }
  return g;
}

void expectSameCells(const OccupancyGrid& a, const OccupancyGrid& b) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  size_t diff = 0;
  for (int r = 0; r < a.height(); ++r)
    for (int c = 0; c < a.width(); ++c) diff += ourState(a.at(c, r)) != ourState(b.at(c, r));
  EXPECT_EQ(diff, 0u);
}
}  // namespace

// Acceptance: converting each ROS YAML map to .gridmap.gz gives what MRPT's own loader gives.
TEST(RosYaml, AgreesWithMrptLoaderAndGridmapExport) {
  if (!fs::exists(kRosMaps)) GTEST_SKIP() << "dataset ros-occupancy-maps not found at " << kRosMaps;
  const auto dir = tempDir("ros");
  int checked = 0;
  for (const char* name : {"depot", "warehouse", "tb3_sandbox"}) {
    const fs::path yaml = kRosMaps / (std::string(name) + ".yaml");
    if (!fs::exists(yaml)) continue;
    mrpt::maps::COccupancyGridMap2D ref;
    ASSERT_TRUE(ref.loadFromROSMapServerYAML(yaml.string())) << yaml;
    // In memory we keep the YAML origin exactly; MRPT's setSize() snaps it to a multiple of the
    // resolution (warehouse: -15.1 -> -15.09), so there the origins agree to half a cell only.
    const OccupancyGrid ours = maps::loadMap(yaml);
    expectSameAsMrpt(ours, ref, std::string(name) + " (in memory)", ours.resolution() / 2);
    // The exported .gridmap.gz, read back by MRPT itself, is MRPT's own grid: origin included.
    const fs::path out = dir / (std::string(name) + ".gridmap.gz");
    maps::saveMap(ours, out);
    mrpt::maps::COccupancyGridMap2D back;
    mrpt::io::CFileGZInputStream in(out.string());
    auto arch = mrpt::serialization::archiveFrom(in);
    arch >> back;
    EXPECT_NEAR(back.getXMin(), ref.getXMin(), 1e-6) << name;
    EXPECT_NEAR(back.getYMin(), ref.getYMin(), 1e-6) << name;
    expectSameAsMrpt(maps::loadMap(out), ref, std::string(name) + " (.gridmap.gz vs MRPT's YAML loader)", 1e-6);
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

TEST(RosYaml, Nav2Semantics) {
  const auto d = tempDir("nav2");
  // One row of grey levels: 0 (black), 100, 205, 254, 255 — trinary thresholds 0.65 / 0.196.
  {
    std::ofstream pgm(d / "m.pgm", std::ios::binary);
    pgm << "P5\n5 1\n255\n";
    for (unsigned char v : {0, 100, 205, 254, 255}) pgm.put(char(v));
  }
  std::ofstream(d / "tri.yaml") << "image: m.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const auto g = maps::loadMap(d / "tri.yaml");
  EXPECT_EQ(g.at(0, 0), OccupancyGrid::kOccupied);
  EXPECT_EQ(g.at(1, 0), OccupancyGrid::kUnknown);  // occ = 0.608
  EXPECT_EQ(g.at(2, 0), OccupancyGrid::kUnknown);  // occ = 0.196078 > 0.196
  EXPECT_EQ(g.at(3, 0), OccupancyGrid::kFree);
  EXPECT_EQ(g.at(4, 0), OccupancyGrid::kFree);
  std::ofstream(d / "scale.yaml") << "image: m.pgm\nmode: scale\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const auto s = maps::loadMap(d / "scale.yaml");
  EXPECT_EQ(s.at(1, 0), int8_t(std::rint(99.0 * ((155.0 / 255) - 0.196) / (0.65 - 0.196))));
  std::ofstream(d / "neg.yaml") << "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const auto n = maps::loadMap(d / "neg.yaml");
  EXPECT_EQ(n.at(0, 0), OccupancyGrid::kFree);
  EXPECT_EQ(n.at(4, 0), OccupancyGrid::kOccupied);
  double x, y;
  g.cellCenter(0, 0, x, y);
  EXPECT_NEAR(x, 1.05, 1e-12);
  EXPECT_NEAR(y, 2.05, 1e-12);
}

TEST(RoundTrip, ImageYamlGridmapMovingAiKeepEveryCell) {
  const auto d = tempDir("roundtrip");
  const OccupancyGrid g = randomGrid(73, 41, 7, 0.05, {-1.5, 2.25, 0.0});
  maps::saveMap(g, d / "a.png");
  ASSERT_TRUE(fs::exists(d / "a.yaml"));
  const auto fromYaml = maps::loadMap(d / "a.yaml");
  expectSameCells(g, fromYaml);
  EXPECT_DOUBLE_EQ(fromYaml.origin().x, -1.5);
  EXPECT_DOUBLE_EQ(fromYaml.resolution(), 0.05);
  maps::saveMap(fromYaml, d / "b.gridmap.gz");
  const auto fromGridmap = maps::loadMap(d / "b.gridmap.gz");
  expectSameCells(g, fromGridmap);
  maps::saveMap(fromGridmap, d / "c.gridmap");
  expectSameCells(g, maps::loadMap(d / "c.gridmap"));
  maps::saveMap(fromGridmap, d / "c.map");
  const auto fromMai = maps::loadMap(d / "c.map");
  expectSameCells(g, fromMai);
  maps::saveMap(fromMai, d / "d.pgm");
  maps::MapLoadOptions opt;
  opt.resolution = 0.05;
  expectSameCells(g, maps::loadMap(d / "d.pgm", opt));  // plain image: default thresholds
}

TEST(RoundTrip, RawModeKeepsIntermediateValues) {
  const auto d = tempDir("raw");
  OccupancyGrid g(10, 3, 0.1);
  for (size_t i = 0; i < g.size(); ++i) g.cells()[i] = int8_t(i * 3 % 101);
  g.cells()[5] = OccupancyGrid::kUnknown;
  maps::saveMap(g, d / "r.png");
  const auto back = maps::loadMap(d / "r.yaml");
  EXPECT_EQ(back.cells(), g.cells());
}

TEST(MovingAi, ArenaGeometry) {
  const fs::path arena = amr::test::sharedDatasets() / "movingai-grid-benchmarks" / "arena.map";
  if (!fs::exists(arena)) GTEST_SKIP() << "arena.map not found at " << arena;
  const auto g = maps::loadMap(arena);
  EXPECT_EQ(g.width(), 49);
  EXPECT_EQ(g.height(), 49);
  EXPECT_DOUBLE_EQ(g.resolution(), 1.0);
  EXPECT_TRUE(g.isOccupied(0, 48));  // first map row is all trees
  EXPECT_EQ(g.counts().unknown, 0u);
}

TEST(BadInput, MessagesNameFileAndProblem) {
  const auto d = tempDir("bad");
  auto expectBad = [](const fs::path& f, const std::string& needle) {
    try {
      maps::loadMap(f);
      ADD_FAILURE() << "no error for " << f;
    } catch (const BadInput& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(f.filename().string()), std::string::npos) << m;
      EXPECT_NE(m.find(needle), std::string::npos) << m;
    }
  };
  expectBad(d / "missing.png", "no such file");
  // file name, content, what the message must say
  const std::vector<std::array<std::string, 3>> cases = {
      {"text.png", "this is not an image", "not a map image"},
      {"cut.png", "\x89PNG\r\n\x1a\n cut short", "not a readable image"},
      {"dicom.pgm", std::string(128, '\0') + "DICM", "not a map image"},  // OpenCV would hand it to GDCM
      {"nores.yaml", "image: x.pgm\norigin: [0,0,0]\n", "resolution"},
      {"negres.yaml", "image: x.pgm\nresolution: -0.05\norigin: [0,0,0]\n", "resolution"},
      {"noimg.yaml", "image: nowhere.pgm\nresolution: 0.05\norigin: [0,0,0]\n", "does not exist"},
      {"short.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "short.map:6"},
      {"huge.map", "type octile\nheight 900000\nwidth 900000\nmap\n...\n", "absurd size"},
      {"x.txt", "x", "unknown map format"}};
  for (const auto& [name, content, needle] : cases) {
    std::ofstream(d / name) << content;
    expectBad(d / name, needle);
  }
  EXPECT_THROW(OccupancyGrid(100000, 100000, 0.05), BadInput);
}

// A damaged extent must not make MRPT allocate the grid it implies: x_max 1234.5 m -> 1e8 m at 0.1 m cells
// (3e9 cells) is refused as bad input before any memory is taken (amr/core/allocation_limit.hpp).
TEST(BadInput, GridmapDeclaringAHugeGrid) {
  const auto d = tempDir("hugegrid");
  maps::saveMap(OccupancyGrid(12345, 3, 0.1), d / "a.gridmap");
  std::ifstream in(d / "a.gridmap", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const std::string xMax("\x00\x50\x9a\x44", 4);  // 1234.5f, little endian
  const auto at = bytes.find(xMax);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 4, std::string("\x20\xbc\xbe\x4c", 4));  // 1e8f
  std::ofstream(d / "huge.gridmap", std::ios::binary) << bytes;
  try {
    maps::loadMap(d / "huge.gridmap");
    FAIL() << "expected BadInput";
  } catch (const BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("declares a grid larger than the file can hold"), std::string::npos)
        << e.what();
  }
}
