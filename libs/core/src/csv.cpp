#include "amr/core/csv.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "amr/core/error.hpp"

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

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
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

namespace amr {

std::vector<std::string> splitCsvLine(const std::string& text, const CsvOptions& o, const std::string& file,
                                      long line) {
  std::vector<std::string> out;
  if (o.delimiter == ' ') {
    size_t i = 0;
    while (true) {
      i = text.find_first_not_of(" \t\r", i);
      if (i == std::string::npos) break;
      const size_t j = text.find_first_of(" \t\r", i);
      out.push_back(text.substr(i, j == std::string::npos ? std::string::npos : j - i));
      if (j == std::string::npos) break;
      i = j;
    }
    return out;
  }
  std::string field;
  bool quoted = false, wasQuoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && field.empty() && !wasQuoted) {
      quoted = wasQuoted = true;
    } else if (c == o.delimiter) {
      out.push_back(std::move(field));
      field.clear();
      wasQuoted = false;
    } else if (c != '\r' || i + 1 != text.size()) {
      field += c;
    }
  }
  if (quoted) throwBadInput(file, line, "unterminated quoted field");
  out.push_back(std::move(field));
  return out;
}

double parseCsvNumber(const std::string& field, const std::string& file, long line, const std::string& column) {
  const size_t b = field.find_first_not_of(" \t");
  const size_t e = field.find_last_not_of(" \t");
  const std::string s = b == std::string::npos ? "" : field.substr(b, e - b + 1);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
    throwBadInput(file, line, "column " + column + ": '" + field + "' is not a number");
  return v;
}

CsvTable CsvTable::read(const std::filesystem::path& file, const CsvOptions& options) {
  std::ifstream in(file);
  if (!in) throwBadInput(file.string(), "cannot open CSV file");
  return read(in, file.string(), options);
}

CsvTable CsvTable::read(std::istream& in, const std::string& name, const CsvOptions& o) {
  CsvTable t;
  t.name_ = name;
  std::string text;
  long n = 0;
  bool haveHeader = !o.header;
  while (std::getline(in, text)) {
    ++n;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (o.comment && text[first] == o.comment) continue;
    auto f = splitCsvLine(text, o, name, n);
    if (!haveHeader) {
      t.columns_ = std::move(f);
      haveHeader = true;
      continue;
    }
    if (t.columns_.empty() && !o.header)
      for (size_t i = 0; i < f.size(); ++i) t.columns_.push_back(std::to_string(i));
    if (f.size() != t.columns_.size())
      throwBadInput(name, n, "has " + std::to_string(f.size()) + " fields, the header " +
                                 std::to_string(t.columns_.size()));
    t.cells_.push_back(std::move(f));
    t.lines_.push_back(n);
  }
  if (!haveHeader) throwBadInput(name, 1, "empty file, expected a header");
  return t;
}

std::optional<size_t> CsvTable::column(const std::string& name) const {
  for (size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  return std::nullopt;
}

size_t CsvTable::requireColumn(const std::string& name) const {
  if (auto c = column(name)) return *c;
  throwBadInput(name_, 1, "no column '" + name + "' in the header");
}

double CsvTable::number(size_t row, size_t col) const {
  return parseCsvNumber(cells_[row][col], name_, lines_[row], columns_[col]);
}

std::vector<double> CsvTable::numbers(const std::string& name) const {
  const size_t c = requireColumn(name);
  std::vector<double> v;
  v.reserve(rows());
  for (size_t r = 0; r < rows(); ++r) v.push_back(number(r, c));
  return v;
}

}  // namespace amr
