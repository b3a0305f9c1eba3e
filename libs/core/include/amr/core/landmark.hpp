#pragma once
// The project's point landmark (id and planar position) and its CSV format "id,x,y" (docs/formats.md).
// Lives in core so that io, localization, slam and eval share one type.
#include <filesystem>
#include <vector>

namespace amr {

struct Landmark {
  int id = 0;
  double x = 0, y = 0;
};

/// Landmark CSV "id,x,y" (header line optional on reading, '#' comments; columns after y, such as amr-slam's
/// var_xx,var_xy,var_yy, are ignored). Errors name file and line.
std::vector<Landmark> readLandmarksCsv(const std::filesystem::path& file);
void writeLandmarksCsv(const std::filesystem::path& file, const std::vector<Landmark>& lms);

}  // namespace amr
