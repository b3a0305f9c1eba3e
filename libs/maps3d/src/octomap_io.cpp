// OctoMap (K. M. Wurm, A. Hornung et al., "OctoMap: An Efficient Probabilistic 3D Mapping Framework
// Based on Octrees", Autonomous Robots 2013) <-> 2-D grid.
#include <octomap/OcTree.h>
#include <octomap/AbstractOcTree.h>

#include <cmath>
#include <string>
#include <vector>
#include <fstream>
#include <memory>

#include "amr/core/atomic_file.hpp"
#include "amr/core/error.hpp"
#include "amr/maps3d/cloud_io.hpp"

namespace amr::maps3d {
namespace fs = std::filesystem;
using maps::OccupancyGrid;

namespace {
bool hasExt(const fs::path& f, const char* e) { return f.extension() == e; }

// OctoMap's readers (OccupancyOcTreeBase::readBinaryNode for .bt, OcTreeBaseImpl::readNodesRecurs for .ot)
// check neither the end of the data nor the tree's depth: on a damaged file they keep creating children from
// a failed stream (fuzzing: 68 bytes ran for minutes). The node stream is walked here first, through OctoMap's
// own header readers, with both checks; only a stream that ends where its last node does is handed to OctoMap.
struct HeaderAccess : octomap::AbstractOcTree {  // never made: it only reaches the protected header readers
  using octomap::AbstractOcTree::readHeader;
};
struct LegacyHeaderAccess : octomap::OcTree {
  using octomap::OcTree::OcTree;
  using octomap::OcTree::readBinaryLegacyHeader;
};
constexpr int kTreeDepth = 16;  // OctoMap's fixed tree depth

/// Walks one node and its subtree; false when the data ends inside it or it is deeper than the tree.
/// .bt: two bytes of 2-bit child codes (11 = inner child); .ot: the node's float value, then a byte of
/// child-exists bits.
bool walkNode(std::istream& s, int depth, bool binary) {
  unsigned char b[4];
  std::vector<int> inner;
  if (binary) {
    if (!s.read(reinterpret_cast<char*>(b), 2)) return false;
    const unsigned bits = unsigned(b[0]) | unsigned(b[1]) << 8;
    for (int i = 0; i < 8; ++i)
      if (((bits >> (2 * i)) & 3u) == 3u) inner.push_back(i);
  } else {
    if (!s.read(reinterpret_cast<char*>(b), 4) || !s.read(reinterpret_cast<char*>(b), 1)) return false;
    for (int i = 0; i < 8; ++i)
      if (b[0] >> i & 1u) inner.push_back(i);
  }
  if (!inner.empty() && depth + 1 > kTreeDepth) return false;
  for (size_t i = 0; i < inner.size(); ++i)
    if (!walkNode(s, depth + 1, binary)) return false;
  return true;
}

void checkOctomapNodes(const fs::path& file, bool binary) {
  std::ifstream s(file, std::ios::binary);
  std::string line, id;
  std::getline(s, line);
  unsigned size = 0;
  double res = 0;
  const bool header = line.rfind("# Octomap OcTree", 0) == 0;
  if (header) {
    if (!HeaderAccess::readHeader(s, id, size, res)) throwBadInput(file.string(), "not an OctoMap (bad header)");
    if (id != "OcTree") throwBadInput(file.string(), "not an OcTree OctoMap (id '" + id + "')");
  } else {
    if (!binary) throwBadInput(file.string(), "not an OctoMap (no '# Octomap OcTree file' header)");
    s.clear();
    s.seekg(0);
    LegacyHeaderAccess legacy(0.1);
    if (!legacy.readBinaryLegacyHeader(s, size, res)) throwBadInput(file.string(), "not a binary OctoMap (.bt)");
  }
  if (!(std::isfinite(res) && res > 0)) throwBadInput(file.string(), "the OctoMap's resolution is not a positive number");
  if (size > 0 && !walkNode(s, 0, binary))
    throwBadInput(file.string(), "damaged OctoMap: the node data ends early or goes deeper than " +
                                     std::to_string(kTreeDepth) + " levels");
}
}  // namespace

bool isOctomapFile(const fs::path& file) { return hasExt(file, ".bt") || hasExt(file, ".ot"); }

void saveOctomap(const OccupancyGrid& grid, const fs::path& file, double height) {
  if (grid.origin().yaw != 0.0) throw BadInput(file.string() + ": OctoMap export needs an unrotated map origin");
  if (!(height > 0)) throw BadInput(file.string() + ": --height must be positive");
  const double res = grid.resolution();
  octomap::OcTree tree(res);
  const int levels = std::max(1, int(std::ceil(height / res - 1e-9)));
  const float occ = tree.getClampingThresMaxLog(), fre = tree.getClampingThresMinLog();
  for (int r = 0; r < grid.height(); ++r)
    for (int c = 0; c < grid.width(); ++c) {
      const int8_t v = grid.at(c, r);
      if (v < 0) continue;
      double x, y;
      grid.cellCenter(c, r, x, y);
      const bool o = OccupancyGrid::isOccupiedValue(v);
      for (int k = 0; k < levels; ++k)
        tree.setNodeValue(octomap::point3d(float(x), float(y), float((k + 0.5) * res)), o ? occ : fre, true);
    }
  tree.updateInnerOccupancy();
  tree.prune();
  AtomicPath tmp(file);
  const bool ok = hasExt(file, ".ot") ? tree.write(tmp.temp().string()) : tree.writeBinary(tmp.temp().string());
  if (!ok) throw BadInput(file.string() + ": cannot write OctoMap");
  tmp.commit();
}

OccupancyGrid loadOctomap(const fs::path& file, const ProjectionOptions& opt) {
  if (!fs::is_regular_file(file)) throwBadInput(file.string(), "no such file");
  std::unique_ptr<octomap::OcTree> tree;
  checkOctomapNodes(file, hasExt(file, ".bt"));
  if (hasExt(file, ".bt")) {
    tree = std::make_unique<octomap::OcTree>(0.1);
    if (!tree->readBinary(file.string())) throwBadInput(file.string(), "not a binary OctoMap (.bt)");
  } else {
    std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read(file.string()));
    auto* oc = dynamic_cast<octomap::OcTree*>(t.get());
    if (!oc) throwBadInput(file.string(), "not an OcTree OctoMap (.ot)");
    t.release();
    tree.reset(oc);
  }
  if (tree->size() == 0) throwBadInput(file.string(), "empty OctoMap");
  if (!(opt.zMax > opt.zMin)) throwBadInput(file.string(), "--z-max must be above --z-min");
  const double res = opt.resolution.value_or(tree->getResolution());
  double x0, y0, z0, x1, y1, z1;
  tree->getMetricMin(x0, y0, z0);
  tree->getMetricMax(x1, y1, z1);
  const double wd = std::ceil((x1 - x0) / res - 1e-6), hd = std::ceil((y1 - y0) / res - 1e-6);
  if (!(std::isfinite(x0) && std::isfinite(y0) && wd < 1e6 && hd < 1e6))  // NaN fails too
    throwBadInput(file.string(), "the OctoMap's extent is not a finite grid of at most 10^6 x 10^6 cells");
  if (wd * hd > 1e8)
    throwBadInput(file.string(), "the 2-D projection would have " + std::to_string(long(wd)) + " x " +
                                     std::to_string(long(hd)) + " cells (over 10^8): give a coarser --resolution");
  const int w = int(wd), h = int(hd);
  OccupancyGrid grid(std::max(1, w), std::max(1, h), res, {x0, y0, 0.0}, OccupancyGrid::kUnknown);
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    const double z = it.getZ(), half = it.getSize() / 2;
    if (z + half < opt.zMin || z - half > opt.zMax) continue;
    const bool occupied = tree->isNodeOccupied(*it);
    // A leaf may cover several cells (pruned nodes).
    const double lx = it.getX() - half, ly = it.getY() - half, size = it.getSize();
    int c0, r0, c1, r1;
    grid.worldToCell(lx + 1e-9, ly + 1e-9, c0, r0);
    grid.worldToCell(lx + size - 1e-9, ly + size - 1e-9, c1, r1);
    for (int r = std::max(0, r0); r <= std::min(grid.height() - 1, r1); ++r)
      for (int c = std::max(0, c0); c <= std::min(grid.width() - 1, c1); ++c) {
        int8_t& cell = grid.at(c, r);
        if (occupied)
          cell = OccupancyGrid::kOccupied;
        else if (cell < 0)
          cell = OccupancyGrid::kFree;
      }
  }
  return grid;
}

}  // namespace amr::maps3d
