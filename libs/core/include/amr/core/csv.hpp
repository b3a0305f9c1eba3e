#pragma once
// Streaming CSV writer with a header of named columns, written atomically on commit().
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "amr/core/atomic_file.hpp"

namespace amr {

class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& file, std::vector<std::string> columns);
  const std::vector<std::string>& columns() const { return columns_; }
  /// One row of numbers; must have as many values as columns (throws std::logic_error otherwise).
  void row(const std::vector<double>& values);
  /// One row of pre-formatted cells (for text columns).
  void rowText(const std::vector<std::string>& cells);
  size_t rows() const { return rows_; }
  void commit();

 private:
  std::vector<std::string> columns_;
  std::unique_ptr<AtomicFile> file_;
  size_t rows_ = 0;
};

/// Shortest round-tripping text for a double ("nan" for NaN).
std::string formatNumber(double v);

}  // namespace amr
