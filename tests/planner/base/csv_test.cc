// The CSV reader of rcap's plain input files.
#include "planner/base/csv.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace rcap {
namespace {

TEST(CsvTest, CommentsBlanksAndTrimming) {
  const CsvTable t = ParseCsv("# comment\n\n a , b \n  # indented comment\n", "f.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(t.rows.empty());
  EXPECT_THROW(ParseCsv("a,b\n1,2,\n", "f.csv"), std::runtime_error);  // trailing comma = 3 fields
  const CsvTable u = ParseCsv("a,b\n1, x y \n\n2,z\n", "f.csv");
  ASSERT_EQ(u.rows.size(), 2u);
  EXPECT_EQ(u.rows[0][1], "x y");
  EXPECT_EQ(u.lines, (std::vector<int>{2, 4}));
  EXPECT_EQ(u.Column("b"), 1);
  EXPECT_TRUE(u.HasColumn("a"));
  EXPECT_FALSE(u.HasColumn("c"));
  EXPECT_EQ(u.Number(1, 0), 2.0);
  EXPECT_EQ(u.Where(1, 1), "f.csv:4: column 'b': ");
}

// Spreadsheet exports start with a UTF-8 byte-order mark: it is not part of the first column's name.
TEST(CsvTest, AUtf8ByteOrderMarkIsSkippedAndUtf16IsNamed) {
  const CsvTable t = ParseCsv("\xEF\xBB\xBF" "condition,friction\nplastic,0.3\n", "bom.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"condition", "friction"}));
  EXPECT_TRUE(t.HasColumn("condition"));
  EXPECT_EQ(t.Number(0, 1), 0.3);
  try {
    ParseCsv(std::string("\xFF\xFE" "c\0", 5), "utf16.csv");
    ADD_FAILURE() << "UTF-16 accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("utf16.csv:1: the file is UTF-16"), std::string::npos) << e.what();
  }
}

TEST(CsvTest, ErrorsNameFileAndLine) {
  auto message = [](const std::string& text) {
    try {
      ParseCsv(text, "f.csv");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(""), "f.csv: empty CSV file (no header line)");
  EXPECT_EQ(message("a,a\n"), "f.csv:1: duplicate column 'a'");
  EXPECT_EQ(message("a,,b\n"), "f.csv:1: empty column name in the header");
  EXPECT_EQ(message("a,b\n1\n"), "f.csv:2: 1 fields, the header has 2");
  EXPECT_EQ(message("a\n\"x\"\n"), "f.csv:2: quoted fields are not supported");
  const CsvTable t = ParseCsv("v\n1e3\nnan\n2x\n\n", "f.csv");
  EXPECT_EQ(t.Number(0, 0), 1000.0);
  EXPECT_THROW(t.Number(1, 0), std::runtime_error);
  EXPECT_THROW(t.Number(2, 0), std::runtime_error);
  try {
    t.Column("w");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "f.csv: missing column 'w'");
  }
  EXPECT_THROW(ReadCsvFile("/nonexistent/f.csv"), std::runtime_error);
}

}  // namespace
}  // namespace rcap
