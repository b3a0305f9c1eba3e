// MRPT .gridmap / .gridmap.gz: a serialized mrpt::maps::COccupancyGridMap2D (gzipped for .gz),
// the format MRPT's own apps (pf-localization, RawLogViewer, ...) read.
// MRPT cells hold log-odds of being *free*: raw 0 is p = 0.5 (unknown).
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <iostream>

#include "amr/core/allocation_limit.hpp"
#include "amr/core/atomic_file.hpp"
#include "amr/core/error.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/maps/mrpt_conversion.hpp"

namespace amr::maps {
namespace fs = std::filesystem;

OccupancyGrid fromMrpt(const mrpt::maps::COccupancyGridMap2D& m) {
  OccupancyGrid g(int(m.getSizeX()), int(m.getSizeY()), m.getResolution(), {m.getXMin(), m.getYMin(), 0.0});
  const auto& raw = m.getRawMap();
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c) {
      const auto l = raw[size_t(c) + size_t(r) * m.getSizeX()];
      if (l == 0) continue;  // unknown
      const double pFree = mrpt::maps::COccupancyGridMap2D::l2p(l);
      g.at(c, r) = static_cast<int8_t>(std::clamp(std::lround(100.0 * (1.0 - pFree)), 0L, 100L));
    }
  return g;
}

void toMrpt(const OccupancyGrid& g, mrpt::maps::COccupancyGridMap2D& m) {
  if (g.origin().yaw != 0.0) throw BadInput("MRPT gridmaps cannot hold a rotated origin (yaw != 0)");
  const double res = g.resolution();
  m.setSize(g.origin().x, g.origin().x + g.width() * res, g.origin().y, g.origin().y + g.height() * res, res, 0.5f);
  if (int(m.getSizeX()) != g.width() || int(m.getSizeY()) != g.height())
    throw std::runtime_error("MRPT resized the grid unexpectedly");
  if (std::abs(m.getXMin() - g.origin().x) > 1e-6 || std::abs(m.getYMin() - g.origin().y) > 1e-6)
    std::cerr << "amr: warning: MRPT grids put the origin on a multiple of the resolution: origin moved from ("
              << g.origin().x << ", " << g.origin().y << ") to (" << m.getXMin() << ", " << m.getYMin() << ")\n";
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c) {
      const int8_t v = g.at(c, r);
      if (v >= 0) m.setCell(c, r, float(1.0 - v / 100.0));
    }
}

OccupancyGrid loadMrptGridmap(const fs::path& file) {
  if (!fs::is_regular_file(file)) throwBadInput(file.string(), "no such file");
  mrpt::maps::COccupancyGridMap2D m;
  const size_t refusedBefore = AllocationLimit::refusals();
  const size_t cap = AllocationLimit::forInput(file);
  try {
    mrpt::io::CFileGZInputStream in(file.string());  // reads plain files too
    auto arch = mrpt::serialization::archiveFrom(in);
    AllocationLimit limit(cap);
    arch >> m;
  } catch (const std::exception& e) {
    if (AllocationLimit::refusals() != refusedBefore)
      throwBadInput(file.string(), "not an MRPT COccupancyGridMap2D: it declares a grid larger than the file can hold (over " +
                                       std::to_string(cap >> 20) + " MiB)");
    std::string what = e.what();
    if (auto nl = what.find('\n'); nl != std::string::npos) what = what.substr(0, nl);
    throwBadInput(file.string(), "not an MRPT COccupancyGridMap2D (" + what + ")");
  }
  if (m.getSizeX() == 0 || m.getSizeY() == 0) throwBadInput(file.string(), "empty MRPT gridmap");
  return fromMrpt(m);
}

void saveMrptGridmap(const OccupancyGrid& grid, const fs::path& file) {
  mrpt::maps::COccupancyGridMap2D m;
  toMrpt(grid, m);
  AtomicPath tmp(file);
  const std::string name = file.filename().string();
  const bool gz = name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0;
  if (gz) {
    mrpt::io::CFileGZOutputStream out;
    if (!out.open(tmp.temp().string(), 9)) throwBadInput(file.string(), "cannot open for writing");
    auto arch = mrpt::serialization::archiveFrom(out);
    arch << m;
  } else {
    mrpt::io::CFileOutputStream out;
    if (!out.open(tmp.temp().string())) throwBadInput(file.string(), "cannot open for writing");
    auto arch = mrpt::serialization::archiveFrom(out);
    arch << m;
  }
  tmp.commit();
}

}  // namespace amr::maps
