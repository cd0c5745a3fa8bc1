#include "kinecal/text.h"

#include <gtest/gtest.h>

namespace kinecal {
namespace {

TEST(TextTest, TrimBlanksRemovesSpacesTabsAndCarriageReturnsAtBothEnds) {
  EXPECT_EQ(TrimBlanks(" \t a b \r"), "a b");
  EXPECT_EQ(TrimBlanks("   "), "");
  EXPECT_EQ(TrimBlanks(""), "");
  EXPECT_EQ(TrimBlanks("x\n"), "x\n");  // a newline is not a blank: lines come without one
}

TEST(TextTest, SplitCsvLineAtCommasTrimsFieldsAndKeepsEmptyOnes) {
  EXPECT_EQ(SplitCsvLine(" a , b,,c ,"), (std::vector<std::string>{"a", "b", "", "c", ""}));
  EXPECT_EQ(SplitCsvLine("1,2\r"), (std::vector<std::string>{"1", "2"}));
}

TEST(TextTest, SplitCsvLineWithoutCommasSplitsAtRunsOfBlanks) {
  EXPECT_EQ(SplitCsvLine("  1.5\t-2   3 "), (std::vector<std::string>{"1.5", "-2", "3"}));
  EXPECT_TRUE(SplitCsvLine("  \t").empty());
}

TEST(TextTest, ParseFiniteDoubleAcceptsWholeNumbersOnly) {
  double v = 0.0;
  EXPECT_TRUE(ParseFiniteDouble("-7.2e-05", &v));
  EXPECT_DOUBLE_EQ(v, -7.2e-05);
  EXPECT_TRUE(ParseFiniteDouble("+3", &v));
  EXPECT_DOUBLE_EQ(v, 3.0);
  for (const char* bad : {"", " 1", "1 ", "1x", "0x10", "nan", "inf", "-inf", "1e999", "+", "--1"}) {
    EXPECT_FALSE(ParseFiniteDouble(bad, &v)) << "'" << bad << "'";
  }
}

TEST(TextTest, QuotedCsvFieldsRoundTrip) {
  const std::vector<std::string> fields{"plain", "a,b", "say \"hi\"", "", "two\nlines", "1e-3"};
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + CsvQuote(fields[i]);
  EXPECT_EQ(line, "plain,\"a,b\",\"say \"\"hi\"\"\",,two lines,1e-3");
  std::vector<std::string> back = fields;
  back[4] = "two lines";
  EXPECT_EQ(SplitQuotedCsvLine(line + "\n"), back);
  EXPECT_EQ(SplitQuotedCsvLine(""), (std::vector<std::string>{""}));
}

TEST(TextTest, IntegersAreWholeDecimalFieldsInRange) {
  long long i = 0;
  EXPECT_TRUE(ParseInteger("-42", &i));
  EXPECT_EQ(i, -42);
  for (const char* bad : {"", " 1", "1 ", "+1", "1.0", "0x10", "99999999999999999999"}) {
    EXPECT_FALSE(ParseInteger(bad, &i)) << bad;
  }
  std::uint64_t u = 0;
  EXPECT_TRUE(ParseUnsigned("18446744073709551615", &u));
  EXPECT_EQ(u, 18446744073709551615ull);
  for (const char* bad : {"", "-1", "18446744073709551616", "7 "}) {
    EXPECT_FALSE(ParseUnsigned(bad, &u)) << bad;
  }
}

TEST(TextTest, IsPlainNameAcceptsOnlyNamesThatStayOneFileInTheFolder) {
  for (const char* good : {"front", "coupler_cam", "cam-2", "a.b", "A9", "x"}) {
    EXPECT_TRUE(IsPlainName(good)) << good;
  }
  for (const char* bad : {"", ".", "..", "../../escaped_cam", "a/b", "/abs", ".hidden", "a b",
                          "a\\b", "frame_%05d", "x\ny", "tab\there", "$(touch x)", "`id`",
                          "na\xc3\xafve"}) {
    EXPECT_FALSE(IsPlainName(bad)) << bad;
  }
  EXPECT_TRUE(IsPlainName(std::string(kMaxNameLength, 'a')));
  EXPECT_FALSE(IsPlainName(std::string(kMaxNameLength + 1, 'a')));
  EXPECT_NE(std::string(PlainNameRule()).find("64"), std::string::npos);
}

TEST(TextTest, PrintableWritesControlCharactersAsHex) {
  EXPECT_EQ(Printable(std::string("a\0b\tc\r\n\x7f\xc3\xa9", 10)), "a\\x00b\\x09c\\x0d\\x0a\\x7f\xc3\xa9");
  EXPECT_EQ(Printable("plain text, 1.5 [m]"), "plain text, 1.5 [m]");
}

}  // namespace
}  // namespace kinecal
