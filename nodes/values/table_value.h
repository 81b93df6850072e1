#pragma once
/// \file table_value.h
/// \brief The Table port value: rows of named, unit-carrying columns of numbers or text
/// (measurement spreadsheets, validation statistics, node reports). On disk, CSV plus JSON.
///
/// CSV form: one header row of `name [unit]` cells (`name` when unitless); numbers are written
/// unquoted in their shortest exact form (they read back bit for bit), a missing number is an
/// empty field, and text cells are always quoted, so a column of ids such as "007" stays text.
/// Reading a lab's CSV, a column is numeric when every cell is an unquoted number or a
/// missing token (empty, NA, N/A, NaN); otherwise it is text.

#include "graph/value.h"

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace soma::nodes {

/// One column: numbers (NaN marks a missing value) or text (empty marks a missing value).
struct TableColumn {
    std::string name;
    std::string unit; ///< "" when unitless
    bool isText = false;
    std::vector<double> numbers;    ///< when !isText
    std::vector<std::string> texts; ///< when isText

    std::size_t size() const { return isText ? texts.size() : numbers.size(); }
    std::size_t missingCount() const;
    /// A cell as text: numbers in shortest exact form, "" when missing.
    std::string cellText(std::size_t row) const;
};

class Table {
public:
    /// Appends a numeric column. Throws std::invalid_argument for an empty or repeated name,
    /// a unit holding '[' or ']', or a length that differs from the existing columns.
    Table& addNumbers(std::string name, std::string unit, std::vector<double> values);
    Table& addText(std::string name, std::vector<std::string> values, std::string unit = {});

    std::size_t rowCount() const { return columns_.empty() ? 0 : columns_.front().size(); }
    std::size_t columnCount() const { return columns_.size(); }
    const std::vector<TableColumn>& columns() const { return columns_; }
    bool has(const std::string& name) const { return find(name) != nullptr; }
    const TableColumn* find(const std::string& name) const;
    /// Throws std::out_of_range naming the column and listing the existing ones.
    const TableColumn& column(const std::string& name) const;
    /// The column's numbers; throws std::invalid_argument when it holds text.
    const std::vector<double>& numbers(const std::string& name) const;
    const std::vector<std::string>& text(const std::string& name) const;

    /// Same columns, units, kinds and cells (NaN equals NaN: both are "missing").
    bool operator==(const Table& other) const;
    bool operator!=(const Table& other) const { return !(*this == other); }

private:
    void checkNewColumn(const std::string& name, const std::string& unit, std::size_t size) const;
    std::vector<TableColumn> columns_;
};

/// Where each row of a table read from CSV started, for file:line messages about its cells.
struct CsvSource {
    std::string file;
    std::vector<std::size_t> rowLines; ///< 1-based line of each data row
    std::string where(std::size_t row) const;
};

/// Shortest text that reads back as exactly `value` (locale-independent).
std::string formatExact(double value);

void writeTableCsv(std::ostream& out, const Table& table);
void writeTableCsv(const std::filesystem::path& file, const Table& table);
/// The table as JSON: {"rows": n, "columns": [{"name", "unit", "kind", "values"}]}, null = missing.
std::string tableJson(const Table& table);

/// Reads a CSV table. Throws graph::ValueLoadError "file:line: message" for an unreadable
/// file, an unterminated quote, a row with the wrong number of fields, an empty or repeated
/// column name. `strict` (the cache's own files) also rejects a file that does not end in a
/// newline, as a truncated write would leave it.
Table readTableCsv(const std::filesystem::path& file, CsvSource* source = nullptr, bool strict = false);
Table parseTableCsv(std::istream& in, const std::string& sourceName, CsvSource* source = nullptr, bool strict = false);

/// \brief The table with a first text column `subject` holding `subject` in every row, so a
/// table written for one subject says whose it is; a table that has a subject column is returned
/// as it is.
/// \param subject the subject id ("" when none was given)
/// \param table   a node's table
Table withSubject(const std::string& subject, const Table& table);

/// Rows, columns with units and kinds, missing counts: for `soma inspect` and logs.
std::string describeTable(const Table& table);

class TableValue : public graph::NamedValue<TableValue> {
public:
    static constexpr const char* kTypeName = "Table";
    explicit TableValue(Table table) : table_(std::move(table)) {}
    const Table& table() const { return table_; }

    graph::Hash128 contentHash() const override;
    std::size_t byteSize() const override;
    std::string summary() const override;
    std::string
    report(const std::vector<std::string>& fields) const override; ///< a one-row table's cells; "" for other tables

private:
    Table table_;
};

graph::ValueType tableValueType();

} // namespace soma::nodes
