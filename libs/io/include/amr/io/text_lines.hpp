#pragma once
// Line-by-line reading of text files, plain or gzipped (zlib detects which), with line numbers
// for error messages.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace amr::io {

class TextLines {
 public:
  /// Throws BadInput naming the file when it cannot be opened.
  explicit TextLines(const std::filesystem::path& file);
  ~TextLines();
  /// Next line (without the newline); false at the end.
  bool next(std::string& line);
  long lineNumber() const { return line_; }
  const std::string& file() const { return file_; }
  /// Throws BadInput "FILE:LINE: what".
  [[noreturn]] void fail(const std::string& what) const;

 private:
  void* gz_ = nullptr;
  std::string file_;
  long line_ = 0;
};

/// Splits on whitespace.
std::vector<std::string> splitFields(const std::string& line);
/// Parses a double; on failure throws BadInput naming the file, line and field.
double parseField(const TextLines& src, const std::string& s, const char* what);
/// An integer field (a pose or landmark index) within +-2^31; src.fail() otherwise.
int parseIndexField(const TextLines& src, const std::string& s, const char* what);

/// `base` if it exists, else `base`.gz, else nothing.
std::optional<std::filesystem::path> plainOrGz(const std::filesystem::path& base);
/// plainOrGz(base); throws BadInput naming both when neither exists.
std::filesystem::path existingPlainOrGz(const std::filesystem::path& base);

}  // namespace amr::io
