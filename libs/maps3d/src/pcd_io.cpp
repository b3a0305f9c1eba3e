// PCL point clouds <-> 2-D grid (R. B. Rusu, S. Cousins, "3D is here: Point Cloud Library", ICRA 2011).
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "amr/core/atomic_file.hpp"
#include "amr/core/error.hpp"
#include "amr/maps3d/cloud_io.hpp"

namespace amr::maps3d {
namespace fs = std::filesystem;
using maps::OccupancyGrid;

bool isPcdFile(const fs::path& file) { return file.extension() == ".pcd"; }

namespace {
/// PCL's reader trusts the header (an empty file, a field count that disagrees with SIZE/TYPE/COUNT, or
/// POINTS beyond the data crash it), so the header is checked first against the PCD v0.7 specification:
/// FIELDS, SIZE, TYPE, COUNT of one length, WIDTH * HEIGHT = POINTS, and for binary data enough bytes.
void checkPcdHeader(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const auto bad = [&](const std::string& what) { throwBadInput(file.string(), what); };
  std::map<std::string, std::vector<std::string>> h;
  std::string line;
  long headerLines = 0;
  while (std::getline(in, line)) {
    if (++headerLines > 64) bad("no DATA line in the PCD header");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key, word;
    ls >> key;
    auto& words = h[key];
    while (ls >> word) words.push_back(word);
    if (key == "DATA") break;
  }
  for (const char* k : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS", "DATA"})
    if (h[k].empty()) bad(std::string("PCD header has no ") + k + " line");
  const size_t nf = h["FIELDS"].size();
  if (h["COUNT"].empty()) h["COUNT"].assign(nf, "1");
  if (h["SIZE"].size() != nf || h["TYPE"].size() != nf || h["COUNT"].size() != nf)
    bad("PCD header: FIELDS, SIZE, TYPE and COUNT differ in length");
  const auto number = [&](const std::string& key, const std::string& text, long lo, long hi) {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (errno != 0 || end == text.c_str() || *end != '\0' || v < lo || v > hi)
      bad("PCD header: " + key + " '" + text + "' is not a number in " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
  };
  long pointBytes = 0;
  bool hasXyz[3] = {false, false, false};
  for (size_t i = 0; i < nf; ++i) {
    const long size = number("SIZE", h["SIZE"][i], 1, 8), count = number("COUNT", h["COUNT"][i], 1, 1 << 20);
    const std::string& type = h["TYPE"][i];
    if (type != "F" && type != "I" && type != "U") bad("PCD header: TYPE '" + type + "' is not F, I or U");
    if (type == "F" && size != 4 && size != 8) bad("PCD header: a float field of " + std::to_string(size) + " bytes");
    pointBytes += size * count;
    const std::string& f = h["FIELDS"][i];
    if (f == "x" || f == "y" || f == "z") hasXyz[f[0] - 'x'] = true;
  }
  if (!hasXyz[0] || !hasXyz[1] || !hasXyz[2]) bad("PCD header: FIELDS lacks x, y or z");
  const long maxPoints = 1L << 31;
  const long w = number("WIDTH", h["WIDTH"][0], 0, maxPoints), ht = number("HEIGHT", h["HEIGHT"][0], 0, maxPoints);
  const long points = number("POINTS", h["POINTS"][0], 0, maxPoints);
  if (w * ht != points) bad("PCD header: WIDTH x HEIGHT is not POINTS");
  const std::string& data = h["DATA"][0];
  const auto here = in.tellg();
  in.seekg(0, std::ios::end);
  const long remaining = here < 0 ? 0 : long(in.tellg() - here);
  if (data == "binary") {
    if (remaining < points * pointBytes) bad("PCD data is shorter than POINTS x the point size (truncated file)");
  } else if (data == "binary_compressed") {
    if (remaining < 8) bad("PCD compressed data has no size header");
    in.seekg(here);
    uint32_t sizes[2] = {0, 0};
    in.read(reinterpret_cast<char*>(sizes), sizeof sizes);
    if (long(sizes[0]) > remaining - 8) bad("PCD compressed data is shorter than its header says (truncated file)");
    if (long(sizes[1]) != points * pointBytes) bad("PCD compressed data does not decompress to POINTS points");
  } else if (data != "ascii") {
    bad("PCD header: DATA '" + data + "' is not ascii, binary or binary_compressed");
  }
}
}  // namespace

void savePcd(const OccupancyGrid& grid, const fs::path& file) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (int r = 0; r < grid.height(); ++r)
    for (int c = 0; c < grid.width(); ++c)
      if (grid.isOccupied(c, r)) {
        double x, y;
        grid.cellCenter(c, r, x, y);
        cloud.push_back(pcl::PointXYZ(float(x), float(y), 0.0f));
      }
  if (cloud.empty()) throw BadInput(file.string() + ": the map has no occupied cell to write as points");
  AtomicPath tmp(file);
  if (pcl::io::savePCDFileBinary(tmp.temp().string(), cloud) != 0)
    throw BadInput(file.string() + ": cannot write PCD");
  tmp.commit();
}

OccupancyGrid loadPcd(const fs::path& file, const ProjectionOptions& opt) {
  if (!fs::is_regular_file(file)) throwBadInput(file.string(), "no such file");
  checkPcdHeader(file);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::PCDReader reader;
  int rc = -1;
  try {
    rc = reader.read(file.string(), *cloud);
  } catch (...) {
  }
  if (rc != 0) throwBadInput(file.string(), "not a readable PCD point cloud");
  if (!(opt.zMax > opt.zMin)) throwBadInput(file.string(), "--z-max must be above --z-min");
  const double res = opt.resolution.value_or(0.05);
  if (!(res > 0)) throwBadInput(file.string(), "--resolution must be positive");
  pcl::PointCloud<pcl::PointXYZ> band;
  for (const auto& p : *cloud)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z >= opt.zMin - 1e-6 &&
        p.z <= opt.zMax + 1e-6)
      band.push_back(p);
  // A flat 2-D cloud (all z = 0) has nothing in the default band: then take all points.
  if (band.empty())
    for (const auto& p : *cloud)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) band.push_back(p);
  if (band.empty()) throwBadInput(file.string(), "no finite point in the cloud");
  pcl::PointCloud<pcl::PointXYZ> filtered;
  {
    pcl::VoxelGrid<pcl::PointXYZ> vg;
    vg.setInputCloud(band.makeShared());
    vg.setLeafSize(float(res), float(res), float(res));
    vg.filter(filtered);
  }
  // Grid extent: the filtered points' bounds, half a cell of margin, so the cell centres of a map
  // written by savePcd() come back on the same lattice.
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const auto& p : filtered) {
    x0 = std::min(x0, double(p.x));
    y0 = std::min(y0, double(p.y));
    x1 = std::max(x1, double(p.x));
    y1 = std::max(y1, double(p.y));
  }
  x0 -= res / 2;
  y0 -= res / 2;
  const int w = int(std::floor((x1 - x0) / res + 1e-6)) + 1, h = int(std::floor((y1 - y0) / res + 1e-6)) + 1;
  OccupancyGrid grid(w, h, res, {x0, y0, 0.0},
                     opt.cloudEmptyCellsFree ? OccupancyGrid::kFree : OccupancyGrid::kUnknown);
  for (const auto& p : filtered) {
    int c, r;
    grid.worldToCell(p.x, p.y, c, r);
    if (grid.inside(c, r)) grid.at(c, r) = OccupancyGrid::kOccupied;
  }
  return grid;
}

}  // namespace amr::maps3d
