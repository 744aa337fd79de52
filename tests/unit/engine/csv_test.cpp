#include "engine/results/csv.hpp"

#include <gtest/gtest.h>

using fsidoe::results::csv_field;
using fsidoe::results::CsvError;
using fsidoe::results::parse_csv;

namespace {

std::vector<std::vector<std::string>> fields(const std::string& text) {
  std::vector<std::vector<std::string>> out;
  for (const auto& record : parse_csv(text)) out.push_back(record.fields);
  return out;
}

}  // namespace

TEST(Csv, FieldsThatNeedQuotesAreQuotedAndReadBackAsWritten) {
  const std::vector<std::string> texts = {"plain",       "",   "a,b", "say \"hi\"", "two\nlines", "cr\rhere",
                                          "crlf\r\nend", "\"", ",",   " spaced "};
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("cr\rhere"), "\"cr\rhere\"");
  std::string row;
  for (const auto& t : texts) row += (row.empty() ? "" : ",") + csv_field(t);
  const auto records = parse_csv("head\r\n" + row + "\r\nlast");
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[1].fields, texts);
  EXPECT_EQ(records[1].line, 2);
  EXPECT_EQ(records[2].line, 5);  // the quoted line breaks of record 2 count
  EXPECT_EQ(records[2].fields, std::vector<std::string>{"last"});
}

TEST(Csv, RecordsEndAtCrlfOrLfEmptyLinesAndAByteOrderMarkAreSkipped) {
  EXPECT_EQ(fields("\xEF\xBB\xBF"
                   "a,b\r\n1,2\n\n3,\n,4"),
            (std::vector<std::vector<std::string>>{{"a", "b"}, {"1", "2"}, {"3", ""}, {"", "4"}}));
  // A record of one empty field is an empty line, quoted or not.
  EXPECT_TRUE(parse_csv("\"\"\n").empty());
  EXPECT_EQ(fields("x,\"\"\n"), (std::vector<std::vector<std::string>>{{"x", ""}}));
  EXPECT_TRUE(parse_csv("").empty());
}

TEST(Csv, AMalformedFieldIsAnErrorAtItsLineAndColumn) {
  const std::vector<std::tuple<std::string, int, int, std::string>> cases = {
      {"a,b\n1,x\"y\n", 2, 4,
       "a quote inside an unquoted field (quote the whole field and double its quotes)"},
      {"a,\"b\" ,c\n", 1, 6,
       "' ' after the closing quote of a field (a quoted field ends at its quote: a quote inside it is "
       "doubled)"},
      {"a\n\"open,\nstill\n", 2, 1, "a quoted field that is never closed (no closing '\"')"},
      {"a,b\r1,2\r\n", 1, 4, "a carriage return without its line feed"},
  };
  for (const auto& [text, line, column, problem] : cases) {
    try {
      parse_csv(text);
      ADD_FAILURE() << "no error for " << text;
    } catch (const CsvError& e) {
      EXPECT_EQ(e.line(), line) << text;
      EXPECT_EQ(e.column(), column) << text;
      EXPECT_EQ(std::string(e.what()), std::to_string(line) + ":" + std::to_string(column) + ": " + problem);
    }
  }
}
