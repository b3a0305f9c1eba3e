// PCL point clouds <-> 2-D grid (R. B. Rusu, S. Cousins, "3D is here: Point Cloud Library", ICRA 2011).
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>

#include "amr/core/atomic_file.hpp"
#include "amr/core/error.hpp"
#include "amr/maps3d/cloud_io.hpp"

namespace amr::maps3d {
namespace fs = std::filesystem;
using maps::OccupancyGrid;

bool isPcdFile(const fs::path& file) { return file.extension() == ".pcd"; }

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
