#include "pneumarm/config/csv_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pneumarm/input_error.hpp"

namespace pneumarm::config {
namespace {

using Cells = std::vector<std::string>;

std::string ErrorOf(const std::string& text, const CsvOptions& options = {}) {
  try {
    ParseCsv(text, "t.csv", options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "'" << text << "' was parsed";
  return "";
}

TEST(CsvFile, SplitsRecordsAndKnowsTheLineEachStartsOn) {
  const auto r = ParseCsv("t,u,y\n0,0.5,-1e-3\n\n1,,2\n", "t.csv");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].cells, (Cells{"t", "u", "y"}));
  EXPECT_EQ(r[1].cells, (Cells{"0", "0.5", "-1e-3"}));
  EXPECT_EQ(r[2].cells, (Cells{"1", "", "2"}));  // an empty field between two commas
  EXPECT_EQ(r[0].line, 1);
  EXPECT_EQ(r[1].line, 2);
  EXPECT_EQ(r[2].line, 4);  // the empty line 3 is no record
  EXPECT_EQ(r[2].text, "1,,2");
}

TEST(CsvFile, ATrailingCommaIsAnEmptyLastField) {
  const auto r = ParseCsv("a,b,\n", "t.csv");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].cells, (Cells{"a", "b", ""}));
}

TEST(CsvFile, ReadsCrlfAndALastLineWithoutItsBreak) {
  const auto r = ParseCsv("a, b \r\n1,2", "t.csv");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].cells, (Cells{"a", "b"}));  // spaces around an unquoted field dropped
  EXPECT_EQ(r[0].text, "a, b ");
  EXPECT_EQ(r[1].cells, (Cells{"1", "2"}));
  EXPECT_EQ(r[1].line, 2);
}

TEST(CsvFile, AQuotedFieldKeepsCommasQuotesAndLineBreaks) {
  const std::string text = "index,error\n0,\"a, \"\"b\"\"\nsecond line\"\n1,\n";
  const auto r = ParseCsv(text, "t.csv");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[1].cells, (Cells{"0", "a, \"b\"\nsecond line"}));
  EXPECT_EQ(r[1].line, 2);
  EXPECT_EQ(r[1].text, "0,\"a, \"\"b\"\"\nsecond line\"");  // as written, both lines
  EXPECT_EQ(r[2].line, 4);  // the line count goes on past the break inside quotes
}

TEST(CsvFile, CommentsAreSkippedOnlyWhenAskedAndOnlyOutsideQuotes) {
  const std::string text = "# a comment\na,b\n\"x\n# not a comment\",y\n";
  const auto plain = ParseCsv(text, "t.csv");
  ASSERT_EQ(plain.size(), 3u);
  EXPECT_EQ(plain[0].cells, (Cells{"# a comment"}));
  const auto r = ParseCsv(text, "t.csv", {true});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].line, 2);
  EXPECT_EQ(r[1].cells, (Cells{"x\n# not a comment", "y"}));
}

TEST(CsvFile, MalformedQuotingIsRefusedNamingTheLine) {
  EXPECT_NE(ErrorOf("a,b\n1,2\"3\n").find("t.csv: line 2: not valid CSV"), std::string::npos);
  EXPECT_NE(ErrorOf("a,b\n\"1\"x,2\n").find("t.csv: line 2: not valid CSV"), std::string::npos);
  const std::string open = ErrorOf("a,b\n1,\"2\n3\n");
  EXPECT_NE(open.find("t.csv: line 2: "), std::string::npos) << open;
  EXPECT_NE(open.find("not closed"), std::string::npos) << open;
}

TEST(CsvFile, NothingButBlankLinesIsNoRecord) {
  EXPECT_TRUE(ParseCsv("", "t.csv").empty());
  EXPECT_TRUE(ParseCsv("\n  \n\t\r\n", "t.csv").empty());
}

TEST(CsvFile, ParseNumberTakesAWholeCellOnly) {
  EXPECT_EQ(ParseNumber("0.5"), 0.5);
  EXPECT_EQ(ParseNumber("-1e-3"), -1e-3);
  EXPECT_EQ(ParseNumber("+2.5"), 2.5);
  EXPECT_EQ(ParseNumber("0.1"), 0.1);  // the nearest double, as strtod gives it
  EXPECT_EQ(ParseNumber("1.0000000000000002"), 1.0000000000000002);
  EXPECT_TRUE(std::isinf(*ParseNumber("inf")));
  EXPECT_TRUE(std::isnan(*ParseNumber("nan")));
  for (const char* bad : {"", " 1", "1 ", "1,5", "0x10", "abc", "1e", "++1", "+-1", "1e999"}) {
    EXPECT_FALSE(ParseNumber(bad).has_value()) << "'" << bad << "'";
  }
}

}  // namespace
}  // namespace pneumarm::config
