#include "amr/core/csv.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace amr {

std::string formatNumber(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

CsvWriter::CsvWriter(const std::filesystem::path& file, std::vector<std::string> columns)
    : columns_(std::move(columns)), file_(std::make_unique<AtomicFile>(file)) {
  rowText(columns_);
  rows_ = 0;
}

void CsvWriter::row(const std::vector<double>& values) {
  std::vector<std::string> cells;
  cells.reserve(values.size());
  for (double v : values) cells.push_back(formatNumber(v));
  rowText(cells);
}

void CsvWriter::rowText(const std::vector<std::string>& cells) {
  if (cells.size() != columns_.size())
    throw std::logic_error("CSV row has " + std::to_string(cells.size()) + " cells, header has " +
                           std::to_string(columns_.size()));
  auto& out = file_->stream();
  for (size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
  out << '\n';
  ++rows_;
}

void CsvWriter::commit() { file_->commit(); }

}  // namespace amr
