#include "nodes/values/table_value.h"

#include "graph/hash.h"
#include "io/csv_records.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace soma::nodes {

namespace fs = std::filesystem;

namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool isMissingToken(const std::string& field) {
    const std::string f = lower(field);
    return f.empty() || f == "na" || f == "n/a" || f == "nan";
}

// Locale-independent, and the whole field must be the number ("8.2cm" is text).
bool parseNumber(const std::string& field, double& value) {
    const char* begin = field.data();
    const char* end = begin + field.size();
    if (begin != end && *begin == '+') ++begin;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    return ec == std::errc() && ptr == end && !std::isnan(value);
}

// A unitless name that itself ends in " [...]" is written "name []" so it reads back unitless.
std::string headerCell(const TableColumn& c) {
    bool looksUnited = c.name.size() > 2 && c.name.back() == ']' && c.name.find(" [") != std::string::npos;
    std::string cell = c.unit.empty() && !looksUnited ? c.name : c.name + " [" + c.unit + "]";
    return io::csvCell(cell);
}

using Field = io::CsvField;
using Record = io::CsvRecord;

graph::ValueLoadError loadError(const std::string& source, std::size_t line, const std::string& message) {
    return graph::ValueLoadError(source + ":" + std::to_string(line) + ": " + message);
}

std::string trimmed(const std::string& s) {
    std::size_t first = s.find_first_not_of(" \t\r");
    if (first == std::string::npos) return {};
    return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// Reads the next record; a syntax error becomes "file:line: message".
bool nextRecord(io::CsvRecordReader& reader, Record& record, const std::string& source) {
    try {
        return reader.next(record);
    } catch (const io::CsvSyntaxError& e) {
        throw loadError(source, e.line(), e.what());
    }
}

void splitHeaderCell(const std::string& cell, std::string& name, std::string& unit) {
    std::size_t open = cell.rfind(" [");
    if (cell.size() > 2 && cell.back() == ']' && open != std::string::npos) {
        name = trimmed(cell.substr(0, open));
        unit = cell.substr(open + 2, cell.size() - open - 3);
    } else {
        name = cell, unit.clear();
    }
}

std::vector<TableColumn> parseHeader(const Record& header, const std::string& source) {
    std::vector<TableColumn> columns;
    std::set<std::string> seen;
    for (const Field& f : header.fields) {
        TableColumn c;
        splitHeaderCell(f.text, c.name, c.unit);
        if (c.name.empty())
            throw loadError(source, header.line, fmt::format("empty column name at position {}", columns.size() + 1));
        if (!seen.insert(c.name).second)
            throw loadError(source, header.line, "column name '" + c.name + "' repeated in the header");
        columns.push_back(std::move(c));
    }
    return columns;
}

// A column is numeric when every cell is an unquoted number or missing token.
void fillColumn(TableColumn& column, const std::vector<Field>& cells) {
    std::vector<double> numbers;
    numbers.reserve(cells.size());
    for (const Field& f : cells) {
        double v = 0;
        if (f.quoted) break;
        if (isMissingToken(f.text))
            numbers.push_back(kMissing);
        else if (parseNumber(f.text, v))
            numbers.push_back(v);
        else
            break;
    }
    column.isText = numbers.size() != cells.size();
    if (!column.isText) {
        column.numbers = std::move(numbers);
        return;
    }
    for (const Field& f : cells) column.texts.push_back(f.text);
}

} // namespace

std::string formatExact(double value) {
    if (std::isnan(value)) return {};
    char buf[64];
    auto result = std::to_chars(buf, buf + sizeof buf, value);
    return std::string(buf, result.ptr);
}

std::size_t TableColumn::missingCount() const {
    if (isText) return static_cast<std::size_t>(std::count(texts.begin(), texts.end(), std::string()));
    return static_cast<std::size_t>(
        std::count_if(numbers.begin(), numbers.end(), [](double v) { return std::isnan(v); }));
}

std::string TableColumn::cellText(std::size_t row) const {
    return isText ? texts.at(row) : formatExact(numbers.at(row));
}

void Table::checkNewColumn(const std::string& name, const std::string& unit, std::size_t size) const {
    if (name.empty()) throw std::invalid_argument("table column needs a name");
    if (name.find_first_of("\r\n") != std::string::npos)
        throw std::invalid_argument("table column name holds a line break");
    if (has(name)) throw std::invalid_argument("table already has a column '" + name + "'");
    if (unit.find_first_of("[]\r\n") != std::string::npos)
        throw std::invalid_argument("unit '" + unit + "' of column '" + name +
                                    "' may not hold brackets or line breaks");
    if (!columns_.empty() && size != rowCount())
        throw std::invalid_argument(fmt::format("column '{}' has {} rows, the table has {}", name, size, rowCount()));
}

Table& Table::addNumbers(std::string name, std::string unit, std::vector<double> values) {
    checkNewColumn(name, unit, values.size());
    TableColumn c;
    c.name = std::move(name), c.unit = std::move(unit), c.numbers = std::move(values);
    columns_.push_back(std::move(c));
    return *this;
}

Table& Table::addText(std::string name, std::vector<std::string> values, std::string unit) {
    checkNewColumn(name, unit, values.size());
    TableColumn c;
    c.name = std::move(name), c.unit = std::move(unit), c.isText = true, c.texts = std::move(values);
    columns_.push_back(std::move(c));
    return *this;
}

const TableColumn* Table::find(const std::string& name) const {
    auto it = std::find_if(columns_.begin(), columns_.end(), [&](const TableColumn& c) { return c.name == name; });
    return it == columns_.end() ? nullptr : &*it;
}

const TableColumn& Table::column(const std::string& name) const {
    if (const TableColumn* c = find(name)) return *c;
    std::string known;
    for (const TableColumn& c : columns_) known += (known.empty() ? "" : ", ") + c.name;
    throw std::out_of_range("table has no column '" + name + "' (columns: " + (known.empty() ? "none" : known) + ")");
}

const std::vector<double>& Table::numbers(const std::string& name) const {
    const TableColumn& c = column(name);
    if (c.isText) throw std::invalid_argument("table column '" + name + "' holds text, not numbers");
    return c.numbers;
}

const std::vector<std::string>& Table::text(const std::string& name) const {
    const TableColumn& c = column(name);
    if (!c.isText) throw std::invalid_argument("table column '" + name + "' holds numbers, not text");
    return c.texts;
}

bool Table::operator==(const Table& other) const {
    auto sameNumber = [](double a, double b) {
        return (std::isnan(a) && std::isnan(b)) || (a == b && std::signbit(a) == std::signbit(b));
    };
    if (columns_.size() != other.columns_.size()) return false;
    for (std::size_t i = 0; i < columns_.size(); ++i) {
        const TableColumn &a = columns_[i], &b = other.columns_[i];
        if (a.name != b.name || a.unit != b.unit || a.isText != b.isText || a.texts != b.texts ||
            a.numbers.size() != b.numbers.size())
            return false;
        if (!std::equal(a.numbers.begin(), a.numbers.end(), b.numbers.begin(), sameNumber)) return false;
    }
    return true;
}

Table withSubject(const std::string& subject, const Table& table) {
    if (table.has("subject")) return table;
    Table out;
    out.addText("subject", std::vector<std::string>(table.rowCount(), subject));
    for (const TableColumn& c : table.columns()) {
        if (c.isText)
            out.addText(c.name, c.texts, c.unit);
        else
            out.addNumbers(c.name, c.unit, c.numbers);
    }
    return out;
}

std::string CsvSource::where(std::size_t row) const {
    return row < rowLines.size() ? file + ":" + std::to_string(rowLines[row])
                                 : file + ": row " + std::to_string(row + 1);
}

void writeTableCsv(std::ostream& out, const Table& table) {
    const auto& columns = table.columns();
    for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << headerCell(columns[c]);
    out << "\n";
    for (std::size_t r = 0; r < table.rowCount(); ++r) {
        for (std::size_t c = 0; c < columns.size(); ++c)
            out << (c ? "," : "")
                << (columns[c].isText ? io::quotedCsvCell(columns[c].texts[r]) : formatExact(columns[c].numbers[r]));
        out << "\n";
    }
}

void writeTableCsv(const fs::path& file, const Table& table) {
    std::ofstream out(file, std::ios::binary);
    writeTableCsv(out, table);
    out.flush();
    if (!out) throw std::runtime_error(file.string() + ": cannot write table");
}

std::string tableJson(const Table& table) {
    nlohmann::json columns = nlohmann::json::array();
    for (const TableColumn& c : table.columns()) {
        nlohmann::json values = nlohmann::json::array();
        for (std::size_t r = 0; r < c.size(); ++r) {
            if (c.isText)
                values.push_back(c.texts[r]);
            else if (std::isfinite(c.numbers[r]))
                values.push_back(c.numbers[r]);
            else
                values.push_back(nullptr); // JSON has no NaN or infinity
        }
        columns.push_back(
            {{"name", c.name}, {"unit", c.unit}, {"kind", c.isText ? "text" : "number"}, {"values", values}});
    }
    return nlohmann::json{{"rows", table.rowCount()}, {"columns", columns}}.dump(1) + "\n";
}

Table parseTableCsv(std::istream& in, const std::string& sourceName, CsvSource* source, bool strict) {
    io::CsvRecordReader reader(in);
    Record header;
    if (!nextRecord(reader, header, sourceName)) throw loadError(sourceName, 1, "empty file (no header)");
    std::vector<TableColumn> columns;
    if (!(header.fields.size() == 1 && io::isBlank(header))) columns = parseHeader(header, sourceName);
    std::vector<std::vector<Field>> cells(columns.size());
    std::vector<std::size_t> rowLines;
    Record r;
    while (nextRecord(reader, r, sourceName)) {
        // A blank line is a row only in a one-column table (a missing value); else a gap.
        bool blank = r.fields.size() == 1 && io::isBlank(r);
        if (blank && columns.size() != 1) {
            if (strict) throw loadError(sourceName, r.line, "blank line");
            continue;
        }
        if (r.fields.size() != columns.size())
            throw loadError(sourceName, r.line,
                            fmt::format("expected {} fields, got {}", columns.size(), r.fields.size()));
        for (std::size_t c = 0; c < columns.size(); ++c) cells[c].push_back(std::move(r.fields[c]));
        rowLines.push_back(r.line);
    }
    Table table;
    for (std::size_t c = 0; c < columns.size(); ++c) {
        fillColumn(columns[c], cells[c]);
        if (columns[c].isText)
            table.addText(columns[c].name, std::move(columns[c].texts), columns[c].unit);
        else
            table.addNumbers(columns[c].name, columns[c].unit, std::move(columns[c].numbers));
    }
    if (source) *source = CsvSource{sourceName, std::move(rowLines)};
    return table;
}

Table readTableCsv(const fs::path& file, CsvSource* source, bool strict) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw graph::ValueLoadError(file.string() + ": cannot open file");
    std::ostringstream bytes;
    bytes << in.rdbuf();
    std::string text = bytes.str();
    if (strict && (text.empty() || text.back() != '\n'))
        throw graph::ValueLoadError(file.string() + ": truncated (no final newline)");
    std::istringstream stream(text);
    return parseTableCsv(stream, file.string(), source, strict);
}

std::string describeTable(const Table& table) {
    std::string text = fmt::format("{} rows, {} columns\n", table.rowCount(), table.columnCount());
    for (const TableColumn& c : table.columns())
        text += fmt::format("  {:<24} {:<8} {:<6} {} missing\n", c.name, c.unit.empty() ? "-" : c.unit,
                            c.isText ? "text" : "number", c.missingCount());
    return text;
}

graph::Hash128 TableValue::contentHash() const {
    graph::Hasher h;
    h.field(static_cast<std::uint64_t>(table_.columnCount()));
    for (const TableColumn& c : table_.columns()) {
        h.field(c.name)
            .field(c.unit)
            .field(static_cast<std::uint64_t>(c.isText))
            .field(static_cast<std::uint64_t>(c.size()));
        for (const std::string& t : c.texts) h.field(t);
        for (double v : c.numbers) {
            double canonical = std::isnan(v) ? kMissing : v; // every NaN is the same "missing"
            h.bytes(&canonical, sizeof canonical);
        }
    }
    return h.digest();
}

std::size_t TableValue::byteSize() const {
    std::size_t bytes = sizeof(*this);
    for (const TableColumn& c : table_.columns()) {
        bytes += sizeof(c) + c.name.size() + c.unit.size() + c.numbers.size() * sizeof(double);
        for (const std::string& t : c.texts) bytes += sizeof(t) + t.size();
    }
    return bytes;
}

std::string TableValue::summary() const {
    std::size_t missing = 0;
    for (const TableColumn& c : table_.columns()) missing += c.missingCount();
    return fmt::format("{} rows, {} columns, {} missing", table_.rowCount(), table_.columnCount(), missing);
}

std::string TableValue::report(const std::vector<std::string>& fields) const {
    if (table_.rowCount() != 1) return {};
    std::string text;
    for (const std::string& field : fields) {
        auto it = std::find_if(table_.columns().begin(), table_.columns().end(),
                               [&](const TableColumn& c) { return c.name == field; });
        if (it == table_.columns().end()) continue;
        const TableColumn& c = *it;
        bool missing = !c.isText && std::isnan(c.numbers[0]);
        std::string cell = c.isText  ? (c.texts[0].empty() ? "(none)" : c.texts[0])
                           : missing ? "missing"
                                     : fmt::format("{:.4g}", c.numbers[0]);
        text +=
            fmt::format("  {:<26} {}{}{}\n", c.name, cell, c.unit.empty() || missing ? "" : " ", missing ? "" : c.unit);
    }
    return text;
}

graph::ValueType tableValueType() {
    return graph::filesValueType<TableValue>(
        "rows of named, unit-carrying columns (numbers or text); CSV with `name [unit]` headers, plus JSON",
        {{".csv", [](const TableValue& value, const fs::path& file) { writeTableCsv(file, value.table()); }},
         {".json",
          [](const TableValue& value, const fs::path& file) {
        std::ofstream json(file, std::ios::binary);
        json << tableJson(value.table());
        if (!json.flush()) throw std::runtime_error(file.string() + ": cannot write table");
          }}},
        ".csv", [](const fs::path& file) { return std::make_shared<TableValue>(readTableCsv(file, nullptr, true)); });
}

} // namespace soma::nodes
