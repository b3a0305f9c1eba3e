#pragma once
// MATLAB Level 5 MAT-files (the format of "MAT-File Format", The MathWorks, R2012 and earlier; `save -v6` /
// `-v7`): the numeric real matrices of a file, converted to double, elements optionally zlib-compressed
// (miCOMPRESSED). Structs, cells, character, sparse, logical and complex arrays are listed but not read.
// Sizes are bounded (file, decompressed element, element count), so a hostile file is BadInput, never a crash.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace amr::io {

struct MatArray {
  std::string name;
  size_t rows = 0, cols = 0;   ///< dimensions beyond the second are folded into cols
  std::vector<double> values;  ///< column-major, rows x cols
  std::string mxClass;         ///< "double", "single", "int32", ... as MATLAB's class()
};

struct MatReadOptions {
  uint64_t maxFileBytes = uint64_t(1) << 30;     ///< larger files are BadInput
  uint64_t maxElementBytes = uint64_t(1) << 30;  ///< one decompressed element
};

class MatFile {
 public:
  std::string file;
  std::vector<MatArray> arrays;
  /// Variables present but not read (name and why: "struct", "complex double", ...).
  std::vector<std::pair<std::string, std::string>> skipped;

  /// The array `name`; BadInput "FILE: variable 'name' ..." when absent or not a numeric matrix.
  const MatArray& get(const std::string& name) const;
  /// `name` as a vector (rows x 1 or 1 x cols); BadInput naming file and variable otherwise.
  const std::vector<double>& vector(const std::string& name) const;
};

/// Reads every numeric matrix of a Level 5 MAT-file (either byte order). BadInput naming the file and the
/// variable or byte offset on anything malformed; MATLAB 7.3 (HDF5) files are BadInput with a hint.
MatFile readMatFile(const std::filesystem::path& path, const MatReadOptions& opt = {});

}  // namespace amr::io
