// The core CSV reader: RFC 4180 quoting, whitespace tables, comments, errors naming file and line.
#include <gtest/gtest.h>

#include <sstream>

#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr_test_util.hpp"

using namespace amr;

TEST(CsvReader, ReadsBackWhatTheWriterWrote) {
  const auto d = test::tempDir("core_csv");
  CsvWriter w(d / "a.csv", {"name", "x", "y"});
  w.rowText({csvField("plain"), formatNumber(0.1), formatNumber(-3e-300)});
  w.rowText({csvField("with, comma \"and quotes\""), formatNumber(1.0 / 3.0), formatNumber(42)});
  w.commit();
  const auto t = CsvTable::read(d / "a.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.columns(), (std::vector<std::string>{"name", "x", "y"}));
  EXPECT_EQ(t.cell(1, 0), "with, comma \"and quotes\"");
  EXPECT_EQ(t.number(0, 1), 0.1);  // round-trip exact
  EXPECT_EQ(t.number(0, 2), -3e-300);
  EXPECT_EQ(t.numbers("x")[1], 1.0 / 3.0);
  EXPECT_EQ(t.sourceLine(1), 3);
}

TEST(CsvReader, WhitespaceTablesCommentsAndCrlf) {
  std::istringstream in("# a comment\r\n1  2\t3\r\n\r\n  4 5 6  \r\n");
  const auto t = CsvTable::read(in, "t.dat", {' ', false, '#'});
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.columns().size(), 3u);
  EXPECT_EQ(t.number(1, 2), 6);
  EXPECT_EQ(t.sourceLine(1), 4);
  EXPECT_EQ(splitCsvLine("a,,\"b\"\"c\",", {}), (std::vector<std::string>{"a", "", "b\"c", ""}));
  EXPECT_EQ(splitCsvLine("  x\ty  ", {' '}), (std::vector<std::string>{"x", "y"}));
}

TEST(CsvReader, ErrorsNameFileLineAndColumn) {
  auto message = [](const std::string& text, const std::function<void(const CsvTable&)>& use = {}) {
    try {
      std::istringstream in(text);
      const auto t = CsvTable::read(in, "f.csv");
      if (use) use(t);
    } catch (const BadInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("a,b\n1,2\n3\n"), "f.csv:3: has 1 fields, the header 2");
  EXPECT_EQ(message("a,b\n1,x\n", [](const CsvTable& t) { t.number(0, 1); }), "f.csv:2: column b: 'x' is not a number");
  EXPECT_EQ(message("a,b\n1,inf\n", [](const CsvTable& t) { t.number(0, 1); }), "f.csv:2: column b: 'inf' is not a number");
  EXPECT_EQ(message("a,b\n", [](const CsvTable& t) { t.requireColumn("c"); }), "f.csv:1: no column 'c' in the header");
  EXPECT_EQ(message("a,\"b\n"), "f.csv:1: unterminated quoted field");
  EXPECT_EQ(message(""), "f.csv:1: empty file, expected a header");
}
