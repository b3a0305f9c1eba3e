#pragma once
// Atomic output: write to a temporary name beside the target, then rename.
// A reader never sees a half-written file; a failed run leaves no output behind.
#include <filesystem>
#include <fstream>
#include <string>

namespace amr {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target, std::ios::openmode mode = std::ios::out);
  ~AtomicFile();  ///< removes the temporary file unless commit() was called
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  const std::filesystem::path& tempPath() const { return tmp_; }
  const std::filesystem::path& target() const { return target_; }
  /// Flushes, closes and renames onto the target. Throws std::runtime_error on I/O failure.
  void commit();

 private:
  std::filesystem::path target_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// A temporary path beside `target` (same directory, so rename() is atomic), for writers
/// that take a file name (OpenCV, MRPT, PCL, OctoMap). Removes it unless commit() is called.
class AtomicPath {
 public:
  explicit AtomicPath(std::filesystem::path target);
  ~AtomicPath();
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;
  /// The temporary name; keeps the target's extension(s) so format-sniffing writers work.
  const std::filesystem::path& temp() const { return tmp_; }
  void commit();

 private:
  std::filesystem::path target_, tmp_;
  bool committed_ = false;
};

/// Writes `content` to `target` atomically.
void writeFileAtomically(const std::filesystem::path& target, const std::string& content);

/// Creates `dir` (and parents) if needed; throws BadInput naming it when impossible.
void ensureDirectory(const std::filesystem::path& dir);

}  // namespace amr
