#pragma once
// TUM trajectory files: "t x y z qx qy qz qw" per line, '#' comments (readable by evo).
// 2-D poses: z = 0 and the yaw as a quaternion about z.
#include <filesystem>
#include <vector>

#include "amr/core/pose2.hpp"

namespace amr {

/// Reads a TUM file; throws BadInput naming the file and line on a malformed row.
std::vector<StampedPose2> readTum(const std::filesystem::path& file);
/// Writes a TUM file atomically.
void writeTum(const std::filesystem::path& file, const std::vector<StampedPose2>& poses);

}  // namespace amr
