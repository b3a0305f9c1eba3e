#include "amr/io/text_lines.hpp"

#include <zlib.h>

#include <cmath>
#include <sstream>

#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"

namespace amr::io {

TextLines::TextLines(const std::filesystem::path& file) : file_(file.string()) {
  if (!std::filesystem::is_regular_file(file)) throwBadInput(file_, "no such file");
  gz_ = gzopen(file_.c_str(), "rb");
  if (!gz_) throwBadInput(file_, "cannot open");
  gzbuffer(static_cast<gzFile>(gz_), 1 << 17);
}

TextLines::~TextLines() {
  if (gz_) gzclose(static_cast<gzFile>(gz_));
}

bool TextLines::next(std::string& line) {
  line.clear();
  char buf[8192];
  bool any = false;
  while (gzgets(static_cast<gzFile>(gz_), buf, sizeof buf)) {
    any = true;
    line += buf;
    if (!line.empty() && line.back() == '\n') break;
  }
  if (!any) {
    int err = 0;
    const char* msg = gzerror(static_cast<gzFile>(gz_), &err);
    if (err != Z_OK && err != Z_STREAM_END) throwBadInput(file_, line_ + 1, std::string("read error: ") + msg);
    return false;
  }
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  ++line_;
  return true;
}

void TextLines::fail(const std::string& what) const { throwBadInput(file_, line_, what); }

// The importers' fields go through the project's one CSV reader (amr/core/csv.hpp).
std::vector<std::string> splitFields(const std::string& line) {
  return splitCsvLine(line, CsvOptions{' ', false, '\0'});
}

double parseField(const TextLines& src, const std::string& s, const char* what) {
  return parseCsvNumber(s, src.file(), src.lineNumber(), what);
}

std::optional<std::filesystem::path> plainOrGz(const std::filesystem::path& base) {
  if (std::filesystem::exists(base)) return base;
  const std::filesystem::path gz = base.string() + ".gz";
  if (std::filesystem::exists(gz)) return gz;
  return std::nullopt;
}

std::filesystem::path existingPlainOrGz(const std::filesystem::path& base) {
  if (auto p = plainOrGz(base)) return *p;
  throwBadInput(base.string(), "missing (neither it nor " + base.filename().string() + ".gz exists)");
}

int parseIndexField(const TextLines& src, const std::string& s, const char* what) {
  const double v = parseField(src, s, what);
  if (!(std::abs(v) < 2147483647.0) || v != std::floor(v))
    src.fail(std::string(what) + ": '" + s + "' is not an integer index");
  return int(v);
}

}  // namespace amr::io
