#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "amr/core/error.hpp"
#include "amr/maps3d/cloud_io.hpp"
#include "amr_test_util.hpp"

namespace fs = std::filesystem;
using amr::maps::OccupancyGrid;

namespace {
fs::path tempDir(const std::string& name) { return amr::test::tempDir("maps3d_" + name); }
OccupancyGrid sampleGrid() {
  OccupancyGrid g(40, 25, 0.1, {-2.0, 1.0, 0.0}, OccupancyGrid::kFree);
  std::mt19937 rng(3);
  std::bernoulli_distribution occ(0.15);
  for (auto& v : g.cells()) v = occ(rng) ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
  for (int c = 0; c < 40; ++c) g.at(c, 0) = g.at(c, 24) = OccupancyGrid::kOccupied;  // bounding rows
  for (int r = 0; r < 25; ++r) g.at(0, r) = g.at(39, r) = OccupancyGrid::kOccupied;
  return g;
}
std::set<std::pair<long, long>> occupiedCentres(const OccupancyGrid& g) {
  std::set<std::pair<long, long>> s;
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c)
      if (g.isOccupied(c, r)) {
        double x, y;
        g.cellCenter(c, r, x, y);
        s.insert({std::lround(x * 1000), std::lround(y * 1000)});
      }
  return s;
}
}  // namespace

// A .bt written from a map loads in OctoMap with its occupied cells where the map's are.
TEST(Octomap, OccupiedVoxelsWhereTheMapIsOccupied) {
  const auto d = tempDir("bt");
  const auto g = sampleGrid();
  amr::maps3d::saveOctomap(g, d / "m.bt", 0.5);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary((d / "m.bt").string()));
  EXPECT_NEAR(tree.getResolution(), 0.1, 1e-9);
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c) {
      double x, y;
      g.cellCenter(c, r, x, y);
      for (double z : {0.05, 0.25, 0.45}) {
        auto* n = tree.search(x, y, z);
        ASSERT_NE(n, nullptr) << c << "," << r << " z " << z;
        EXPECT_EQ(tree.isNodeOccupied(n), g.isOccupied(c, r)) << c << "," << r;
      }
      EXPECT_EQ(tree.search(x, y, 0.55), nullptr);  // nothing above the extrusion height
    }
  const auto back = amr::maps3d::loadOctomap(d / "m.bt");
  EXPECT_EQ(occupiedCentres(back), occupiedCentres(g));
  EXPECT_EQ(back.counts().free, g.counts().free);
}

TEST(Pcd, RoundTripKeepsOccupiedCells) {
  const auto d = tempDir("pcd");
  const auto g = sampleGrid();
  amr::maps3d::savePcd(g, d / "m.pcd");
  amr::maps3d::ProjectionOptions opt;
  opt.resolution = 0.1;
  const auto back = amr::maps3d::loadPcd(d / "m.pcd", opt);
  EXPECT_EQ(occupiedCentres(back), occupiedCentres(g));
  EXPECT_EQ(back.counts().occupied, g.counts().occupied);
}

// OctoMap's own readers neither stop at the end of the node data nor at the tree depth; the loader walks the
// nodes first. A .bt cut inside its node data, and one whose nodes nest deeper than 16 levels, are bad input,
// and so is the .ot form of the same damage (the fuzz finding that ran for minutes is in tests/fuzz).
TEST(Octomap, DamagedNodeDataIsBadInputNotEndless) {
  const auto d = tempDir("btbad");
  amr::maps3d::saveOctomap(sampleGrid(), d / "m.bt", 0.5);
  std::ifstream in(d / "m.bt", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const auto data = bytes.find("data\n") + 5;
  std::ofstream(d / "cut.bt", std::ios::binary) << bytes.substr(0, data + (bytes.size() - data) / 2);
  std::ofstream(d / "deep.bt", std::ios::binary) << bytes.substr(0, data) << std::string(40, '\xff');
  std::ofstream(d / "deep.ot", std::ios::binary) << "# Octomap OcTree file\nid OcTree\nsize 40\nres 0.1\ndata\n"
                                                 << std::string(200, '\x01');
  for (const char* f : {"cut.bt", "deep.bt", "deep.ot"}) {
    try {
      amr::maps3d::loadOctomap(d / f);
      ADD_FAILURE() << f << " loaded";
    } catch (const amr::BadInput& e) {
      EXPECT_NE(std::string(e.what()).find("damaged OctoMap"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(amr::maps3d::loadOctomap(d / "m.bt"));  // the intact file still loads
}
