#pragma once
/// \file
/// \brief RFC 4180 records for every CSV reader in the project (survey tables, Table values,
/// landmark files), so that quoting rules and line numbers in errors are the same everywhere.

#include <cstddef>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace soma::io {

struct CsvField {
    std::string text;
    bool quoted = false; ///< the field was written in quotes ("007" is text, not a number)
};

struct CsvRecord {
    std::vector<CsvField> fields;
    std::size_t line = 0; ///< 1-based line the record starts on
};

/// A malformed record. Callers wrap it into their own error with the file name.
class CsvSyntaxError : public std::runtime_error {
public:
    /// \param line    1-based line of the error
    /// \param message what is wrong (without the line)
    CsvSyntaxError(std::size_t line, const std::string& message) : std::runtime_error(message), line_(line) {}
    /// \brief The 1-based line of the error.
    std::size_t line() const { return line_; }

private:
    std::size_t line_;
};

/// Reads records one at a time. RFC 4180 with the liberties labs need: spaces around unquoted
/// fields are dropped, CRLF line ends and a UTF-8 byte-order mark are accepted, and the
/// delimiter may be another character than ','. A quoted field may span lines.
class CsvRecordReader {
public:
    /// \param in        the text, read line by line; kept by reference
    /// \param delimiter the field separator (',' for RFC 4180; ';' or '\t' for some labs)
    explicit CsvRecordReader(std::istream& in, char delimiter = ',') : in_(in), delimiter_(delimiter) {}

    /// \brief Reads the next record (one line, or more where a quoted field spans lines).
    /// \param record receives the fields and the line the record starts on
    /// \return false at the end of the input (record then has no fields)
    /// \throw CsvSyntaxError for an unterminated quote or text after a closing quote
    bool next(CsvRecord& record);

private:
    std::istream& in_;
    char delimiter_;
    std::size_t lineNo_ = 0;
};

/// \brief True for a record whose fields are all empty and unquoted (a blank line, or one of
/// delimiters only).
/// \param record a record from CsvRecordReader::next
bool isBlank(const CsvRecord& record);

/// \brief `text` in quotes, inner quotes doubled (always quoted: "007" stays text).
/// \param text the cell's text
std::string quotedCsvCell(const std::string& text);
/// \brief `text` as a cell that reads back unchanged: quoted only when it is empty or holds a
/// comma, a quote, a line break, or white space at its ends. Only ',' counts as a delimiter here.
/// \param text the cell's text
std::string csvCell(const std::string& text);

} // namespace soma::io
