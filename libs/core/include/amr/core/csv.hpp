#pragma once
// CSV: a streaming writer with a header of named columns, written atomically on commit(), and the one
// reader every module uses (RFC 4180 quoting; also whitespace-separated tables with '#' comments).
#include <filesystem>
#include <istream>
#include <memory>
#include <optional>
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

/// A text cell for CsvWriter::rowText: quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string csvField(const std::string& text);

/// How a CSV (or whitespace table) is read.
struct CsvOptions {
  char delimiter = ',';   ///< ' ' = runs of spaces/tabs separate fields (no quoting then)
  bool header = true;     ///< the first data line names the columns
  char comment = '#';     ///< lines starting with it are skipped ('\0': none)
};

/// Fields of one line: RFC 4180 quoting for a delimiter other than ' ' ("a,""b""" -> a, "b"),
/// whitespace splitting for ' '. Throws BadInput naming `file`:`line` on an unterminated quote.
std::vector<std::string> splitCsvLine(const std::string& text, const CsvOptions& options = {},
                                      const std::string& file = "", long line = 0);

/// A finite double from a whole field; throws BadInput "FILE:LINE: column NAME: 'x' is not a number".
double parseCsvNumber(const std::string& field, const std::string& file, long line, const std::string& column);

/// A whole CSV file read into memory: header, rows of text cells with their source line numbers.
/// Every row must have as many fields as the header (BadInput naming file and line otherwise).
class CsvTable {
 public:
  static CsvTable read(const std::filesystem::path& file, const CsvOptions& options = {});
  /// From a stream; `name` is used in messages.
  static CsvTable read(std::istream& in, const std::string& name, const CsvOptions& options = {});

  const std::string& name() const { return name_; }
  const std::vector<std::string>& columns() const { return columns_; }
  size_t rows() const { return cells_.size(); }
  std::optional<size_t> column(const std::string& name) const;
  /// Index of a column that must exist (BadInput "FILE:1: no column 'x' in the header").
  size_t requireColumn(const std::string& name) const;
  const std::string& cell(size_t row, size_t col) const { return cells_[row][col]; }
  const std::vector<std::string>& row(size_t r) const { return cells_[r]; }
  long sourceLine(size_t row) const { return lines_[row]; }
  double number(size_t row, size_t col) const;
  /// All values of a named column as numbers.
  std::vector<double> numbers(const std::string& column) const;

 private:
  std::string name_;
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<long> lines_;
};

}  // namespace amr
