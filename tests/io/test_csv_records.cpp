// RFC 4180 records: the one reader behind the survey tables, Table values and landmark files.
#include "io/csv_records.h"

#include <gtest/gtest.h>

#include <sstream>

namespace {

using soma::io::CsvRecord;
using soma::io::CsvRecordReader;
using soma::io::CsvSyntaxError;

std::vector<CsvRecord> readAll(const std::string& text, char delimiter = ',') {
    std::istringstream in(text);
    CsvRecordReader reader(in, delimiter);
    std::vector<CsvRecord> out;
    for (CsvRecord r; reader.next(r);) out.push_back(r);
    return out;
}

std::size_t syntaxErrorLine(const std::string& text) {
    try {
        readAll(text);
    } catch (const CsvSyntaxError& e) {
        return e.line();
    }
    return 0;
}

TEST(CsvRecords, QuotedFieldsKeepDelimitersQuotesAndSpaces) {
    std::vector<CsvRecord> r = readAll("\xEF\xBB\xBF"
                                       "name , \"a, \"\"b\"\"\" ,\" x \"\r\n");
    ASSERT_EQ(r.size(), 1u);
    ASSERT_EQ(r[0].fields.size(), 3u);
    EXPECT_EQ(r[0].fields[0].text, "name"); // BOM and spaces around an unquoted field dropped
    EXPECT_FALSE(r[0].fields[0].quoted);
    EXPECT_EQ(r[0].fields[1].text, "a, \"b\"");
    EXPECT_TRUE(r[0].fields[1].quoted);
    EXPECT_EQ(r[0].fields[2].text, " x "); // quoted spaces are data
}

TEST(CsvRecords, RecordSpanningLinesKeepsItsFirstLine) {
    std::vector<CsvRecord> r = readAll("a;b\n1;\"two\nlines\"\n3;4\n", ';');
    ASSERT_EQ(r.size(), 3u);
    EXPECT_EQ(r[1].fields[1].text, "two\nlines");
    EXPECT_EQ(r[1].line, 2u);
    EXPECT_EQ(r[2].line, 4u);
    EXPECT_EQ(r[2].fields[0].text, "3");
}

TEST(CsvRecords, BlankLineIsOneEmptyUnquotedField) {
    std::vector<CsvRecord> r = readAll("a\n\n\"\"\n");
    ASSERT_EQ(r.size(), 3u);
    EXPECT_TRUE(soma::io::isBlank(r[1]));
    EXPECT_FALSE(soma::io::isBlank(r[2])); // an explicit empty string is a value
}

TEST(CsvRecords, MalformedQuotesNameTheLine) {
    EXPECT_EQ(syntaxErrorLine("a,b\n1,\"2\n"), 2u);      // unterminated, reported where it opened
    EXPECT_EQ(syntaxErrorLine("a,b\n\n1,\"2\"x\n"), 3u); // text after the closing quote
}

} // namespace

namespace {

TEST(CsvRecords, WrittenCellsReadBackUnchanged) {
    const std::vector<std::string> cells = {"plain", "", "a,b", "say \"hi\"", " padded ", "two\nlines"};
    std::string line;
    for (const std::string& c : cells) line += (line.empty() ? "" : ",") + soma::io::csvCell(c);
    std::vector<CsvRecord> r = readAll(line + "\n");
    ASSERT_EQ(r.size(), 1u);
    ASSERT_EQ(r[0].fields.size(), cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(r[0].fields[i].text, cells[i]) << i;
    EXPECT_EQ(soma::io::csvCell("plain"), "plain"); // quotes only where needed
}

} // namespace
