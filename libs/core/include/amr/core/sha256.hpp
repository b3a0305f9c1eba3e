#pragma once
// SHA-256 (FIPS 180-4), for recording input files in run.json.
#include <cstdint>
#include <filesystem>
#include <string>

namespace amr {
/// Hex digest of a byte string.
std::string sha256Hex(const std::string& bytes);
/// Hex digest of a file's contents; throws BadInput if unreadable.
std::string sha256File(const std::filesystem::path& file);
}  // namespace amr
