#include "nodes/stats/table.h"

#include "io/csv_records.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <limits>
#include <map>
#include <set>

namespace soma::stats {

TableError::TableError(std::string file, std::size_t line, std::string column, const std::string& message)
    : StatsError(file + ":" + std::to_string(line) + ": " +
                 (column.empty() ? std::string() : "column '" + column + "': ") + message),
      file_(std::move(file)), line_(line), column_(std::move(column)) {}

namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

struct CsvRecord {
    std::vector<std::string> fields;
    std::size_t line = 0; ///< line the record starts on, 1-based
};

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// One record as plain strings (quoting matters only to the Table value's type inference);
// a syntax error becomes a TableError naming the file and line.
bool readRecord(io::CsvRecordReader& reader, CsvRecord& record, const std::string& source) {
    io::CsvRecord raw;
    try {
        if (!reader.next(raw)) return false;
    } catch (const io::CsvSyntaxError& e) {
        throw TableError(source, e.line(), "", e.what());
    }
    record.line = raw.line;
    record.fields.clear();
    for (io::CsvField& f : raw.fields) record.fields.push_back(std::move(f.text));
    return true;
}

bool blank(const CsvRecord& r) {
    return std::all_of(r.fields.begin(), r.fields.end(), [](const auto& f) { return f.empty(); });
}

bool isMissingToken(const std::string& field) {
    const std::string f = lower(field);
    return f.empty() || f == "na" || f == "n/a" || f == "nan";
}

// Locale-independent: a lab PC set to a comma-decimal locale must not change the parse.
double parseNumber(const std::string& field, const std::string& source, std::size_t line, const std::string& column) {
    const char* begin = field.data();
    const char* end = field.data() + field.size();
    if (begin != end && *begin == '+') ++begin;
    double value = 0;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || ptr != end || !std::isfinite(value))
        throw TableError(source, line, column, "not a number: '" + field + "'");
    return value;
}

std::ifstream openOrThrow(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw StatsError(path + ": cannot open file");
    return in;
}

std::size_t findColumn(const std::vector<std::string>& header, const std::string& name, const std::string& source) {
    for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return i;
    throw TableError(source, 1, name, "no such column in the header");
}

CsvRecord readHeader(io::CsvRecordReader& reader, const std::string& source) {
    CsvRecord header;
    if (!readRecord(reader, header, source)) throw TableError(source, 1, "", "empty file (no header)");
    std::set<std::string> seen;
    for (const auto& name : header.fields)
        if (!name.empty() && !seen.insert(name).second)
            throw TableError(source, header.line, name, "column name repeated in the header");
    return header;
}

void checkFieldCount(const CsvRecord& r, std::size_t expected, const std::string& source) {
    if (r.fields.size() != expected)
        throw TableError(source, r.line, "",
                         "expected " + std::to_string(expected) + " fields, got " + std::to_string(r.fields.size()));
}

} // namespace

Eigen::Index WideTable::columnIndex(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw StatsError(source + ": no measurement column '" + name + "'");
    return static_cast<Eigen::Index>(it - columns.begin());
}

Sample WideTable::column(const std::string& name) const { return values.col(columnIndex(name)); }

WideTable parseWideCsv(std::istream& in, const std::string& source, const CsvOptions& options) {
    io::CsvRecordReader reader(in, options.delimiter);
    const CsvRecord header = readHeader(reader, source);
    const std::size_t subjectIndex =
        options.subjectColumn.empty() ? 0 : findColumn(header.fields, options.subjectColumn, source);
    std::vector<std::size_t> wanted;
    if (options.columns.empty()) {
        for (std::size_t i = 0; i < header.fields.size(); ++i)
            if (i != subjectIndex) wanted.push_back(i);
    } else {
        for (const auto& name : options.columns) wanted.push_back(findColumn(header.fields, name, source));
    }
    WideTable t;
    t.source = source;
    for (std::size_t i : wanted) {
        if (header.fields[i].empty())
            throw TableError(source, header.line, "", "empty column name at position " + std::to_string(i + 1));
        t.columns.push_back(header.fields[i]);
    }
    const std::string& subjectName = header.fields[subjectIndex];
    std::vector<std::vector<double>> rows;
    std::map<std::string, std::size_t> firstLine;
    CsvRecord r;
    while (readRecord(reader, r, source)) {
        if (blank(r)) continue;
        checkFieldCount(r, header.fields.size(), source);
        const std::string& subject = r.fields[subjectIndex];
        if (subject.empty()) throw TableError(source, r.line, subjectName, "missing subject id");
        const auto [it, inserted] = firstLine.emplace(subject, r.line);
        if (!inserted)
            throw TableError(source, r.line, subjectName,
                             "subject '" + subject + "' repeated (first on line " + std::to_string(it->second) + ")");
        std::vector<double> row;
        for (std::size_t c = 0; c < wanted.size(); ++c) {
            const std::string& field = r.fields[wanted[c]];
            if (isMissingToken(field)) {
                row.push_back(kMissing);
                t.missing.push_back({source, r.line, t.columns[c], subject});
            } else {
                row.push_back(parseNumber(field, source, r.line, t.columns[c]));
            }
        }
        t.subjects.push_back(subject);
        rows.push_back(std::move(row));
    }
    t.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(wanted.size()));
    for (std::size_t i = 0; i < rows.size(); ++i)
        for (std::size_t c = 0; c < wanted.size(); ++c)
            t.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = rows[i][c];
    return t;
}

WideTable readWideCsv(const std::string& path, const CsvOptions& options) {
    std::ifstream in = openOrThrow(path);
    return parseWideCsv(in, path, options);
}

namespace {

struct LongColumns {
    std::size_t subject, measurement, rater, value;
    std::ptrdiff_t trial = -1; ///< optional
};

LongColumns locateLongColumns(const CsvRecord& header, const std::string& source) {
    std::map<std::string, std::size_t> byName;
    for (std::size_t i = 0; i < header.fields.size(); ++i) byName[lower(header.fields[i])] = i;
    auto need = [&](std::initializer_list<const char*> names) {
        for (const char* n : names)
            if (auto it = byName.find(n); it != byName.end()) return it->second;
        throw TableError(source, header.line, *names.begin(),
                         "long-form header needs this column (subject, measurement, rater or "
                         "method, trial, value)");
    };
    LongColumns c{need({"subject"}), need({"measurement"}), need({"rater", "method"}), need({"value"})};
    if (auto it = byName.find("trial"); it != byName.end()) c.trial = static_cast<std::ptrdiff_t>(it->second);
    return c;
}

template <class Key>
std::vector<std::string> distinct(const std::vector<LongRecord>& records, Key key) {
    std::vector<std::string> out;
    std::set<std::string> seen;
    for (const auto& r : records)
        if (seen.insert(key(r)).second) out.push_back(key(r));
    return out;
}

} // namespace

LongTable parseLongCsv(std::istream& in, const std::string& source, char delimiter) {
    io::CsvRecordReader reader(in, delimiter);
    const CsvRecord header = readHeader(reader, source);
    const LongColumns col = locateLongColumns(header, source);
    LongTable t;
    t.source = source;
    std::map<std::string, std::size_t> firstLine;
    CsvRecord r;
    while (readRecord(reader, r, source)) {
        if (blank(r)) continue;
        checkFieldCount(r, header.fields.size(), source);
        LongRecord rec;
        rec.line = r.line;
        rec.subject = r.fields[col.subject];
        rec.measurement = r.fields[col.measurement];
        rec.rater = r.fields[col.rater];
        rec.trial = col.trial >= 0 ? r.fields[static_cast<std::size_t>(col.trial)] : "1";
        if (rec.subject.empty()) throw TableError(source, r.line, header.fields[col.subject], "missing subject id");
        if (rec.measurement.empty())
            throw TableError(source, r.line, header.fields[col.measurement], "missing measurement name");
        if (rec.rater.empty()) throw TableError(source, r.line, header.fields[col.rater], "missing rater or method");
        if (rec.trial.empty()) throw TableError(source, r.line, "trial", "missing trial");
        const std::string key = rec.subject + '\x1f' + rec.measurement + '\x1f' + rec.rater + '\x1f' + rec.trial;
        const auto [it, inserted] = firstLine.emplace(key, r.line);
        if (!inserted)
            throw TableError(source, r.line, "",
                             "repeated observation (subject '" + rec.subject + "', " + rec.measurement + ", rater '" +
                                 rec.rater + "', trial '" + rec.trial + "'; first on line " +
                                 std::to_string(it->second) + ")");
        const std::string& field = r.fields[col.value];
        if (isMissingToken(field)) {
            rec.value = kMissing;
            t.missing.push_back({source, r.line, header.fields[col.value], rec.subject});
        } else {
            rec.value = parseNumber(field, source, r.line, header.fields[col.value]);
        }
        t.records.push_back(std::move(rec));
    }
    return t;
}

LongTable readLongCsv(const std::string& path, char delimiter) {
    std::ifstream in = openOrThrow(path);
    return parseLongCsv(in, path, delimiter);
}

std::vector<std::string> LongTable::measurements() const {
    return distinct(records, [](const LongRecord& r) { return r.measurement; });
}
std::vector<std::string> LongTable::raters() const {
    return distinct(records, [](const LongRecord& r) { return r.rater; });
}
std::vector<std::string> LongTable::trials() const {
    return distinct(records, [](const LongRecord& r) { return r.trial; });
}

namespace {

// Pivot the records passing `keep` into subjects x columnOf(record); combinations with no
// row at all are missing too, and are reported with line 0.
template <class Keep, class ColumnOf>
WideTable pivot(const LongTable& t, const std::string& label, Keep keep, ColumnOf columnOf) {
    std::vector<LongRecord> chosen;
    for (const auto& r : t.records)
        if (keep(r)) chosen.push_back(r);
    if (chosen.empty()) throw StatsError(t.source + ": no rows for " + label);
    WideTable w;
    w.source = t.source;
    w.subjects = distinct(chosen, [](const LongRecord& r) { return r.subject; });
    w.columns = distinct(chosen, columnOf);
    w.values = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(w.subjects.size()),
                                         static_cast<Eigen::Index>(w.columns.size()), kMissing);
    Eigen::MatrixXi present = Eigen::MatrixXi::Zero(w.values.rows(), w.values.cols());
    auto indexOf = [](const std::vector<std::string>& v, const std::string& s) {
        return static_cast<Eigen::Index>(std::find(v.begin(), v.end(), s) - v.begin());
    };
    for (const auto& r : chosen) {
        const Eigen::Index i = indexOf(w.subjects, r.subject), j = indexOf(w.columns, columnOf(r));
        w.values(i, j) = r.value;
        present(i, j) = 1;
        if (std::isnan(r.value))
            w.missing.push_back({t.source, r.line, w.columns[static_cast<std::size_t>(j)], r.subject});
    }
    for (Eigen::Index i = 0; i < present.rows(); ++i)
        for (Eigen::Index j = 0; j < present.cols(); ++j)
            if (!present(i, j))
                w.missing.push_back(
                    {t.source, 0, w.columns[static_cast<std::size_t>(j)], w.subjects[static_cast<std::size_t>(i)]});
    return w;
}

} // namespace

WideTable LongTable::byRater(const std::string& measurement, const std::string& trial) const {
    return pivot(
        *this, measurement + ", trial " + trial,
        [&](const LongRecord& r) { return r.measurement == measurement && r.trial == trial; },
        [](const LongRecord& r) { return r.rater; });
}

WideTable LongTable::byTrial(const std::string& measurement, const std::string& rater) const {
    return pivot(
        *this, measurement + ", rater " + rater,
        [&](const LongRecord& r) { return r.measurement == measurement && r.rater == rater; },
        [](const LongRecord& r) { return r.trial; });
}

CompleteCases listwiseComplete(const WideTable& table, const std::vector<std::string>& columns) {
    CompleteCases c;
    c.columns = columns.empty() ? table.columns : columns;
    std::vector<Eigen::Index> idx;
    for (const auto& name : c.columns) idx.push_back(table.columnIndex(name));
    std::vector<Eigen::Index> keep;
    for (Eigen::Index i = 0; i < table.values.rows(); ++i) {
        const bool complete =
            std::none_of(idx.begin(), idx.end(), [&](Eigen::Index j) { return std::isnan(table.values(i, j)); });
        (complete ? c.subjects : c.excludedSubjects).push_back(table.subjects[static_cast<std::size_t>(i)]);
        if (complete) keep.push_back(i);
    }
    c.values.resize(static_cast<Eigen::Index>(keep.size()), static_cast<Eigen::Index>(idx.size()));
    for (std::size_t r = 0; r < keep.size(); ++r)
        for (std::size_t j = 0; j < idx.size(); ++j)
            c.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(j)) = table.values(keep[r], idx[j]);
    return c;
}

PairedSample pairwiseComplete(const WideTable& table, const std::string& xColumn, const std::string& yColumn) {
    const CompleteCases c = listwiseComplete(table, {xColumn, yColumn});
    PairedSample p;
    p.x = c.values.col(0);
    p.y = c.values.col(1);
    p.subjects = c.subjects;
    p.excludedSubjects = c.excludedSubjects;
    return p;
}

SubjectMismatch compareSubjects(const WideTable& first, const WideTable& second) {
    const std::set<std::string> a(first.subjects.begin(), first.subjects.end());
    const std::set<std::string> b(second.subjects.begin(), second.subjects.end());
    SubjectMismatch m;
    for (const auto& s : first.subjects)
        if (!b.count(s)) m.onlyInFirst.push_back(s);
    for (const auto& s : second.subjects)
        if (!a.count(s)) m.onlyInSecond.push_back(s);
    return m;
}

std::string SubjectMismatch::describe(const std::string& first, const std::string& second) const {
    auto list = [](const std::vector<std::string>& v) {
        std::string s;
        for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
        return s.empty() ? std::string("none") : s;
    };
    return "subjects differ between " + first + " and " + second + ": only in " + first + ": " + list(onlyInFirst) +
           "; only in " + second + ": " + list(onlyInSecond);
}

namespace {

WideTable restrictTo(const WideTable& t, const std::vector<std::string>& subjects) {
    WideTable out;
    out.source = t.source;
    out.columns = t.columns;
    out.subjects = subjects;
    out.values.resize(static_cast<Eigen::Index>(subjects.size()), t.values.cols());
    const std::set<std::string> keep(subjects.begin(), subjects.end());
    for (std::size_t i = 0; i < subjects.size(); ++i) {
        const auto row = std::find(t.subjects.begin(), t.subjects.end(), subjects[i]) - t.subjects.begin();
        out.values.row(static_cast<Eigen::Index>(i)) = t.values.row(row);
    }
    for (const auto& m : t.missing)
        if (keep.count(m.subject)) out.missing.push_back(m);
    return out;
}

} // namespace

std::pair<WideTable, WideTable> alignSubjects(const WideTable& first, const WideTable& second, SubjectMatching matching,
                                              SubjectMismatch* mismatch) {
    const SubjectMismatch m = compareSubjects(first, second);
    if (mismatch) *mismatch = m;
    if (!m.empty() && matching == SubjectMatching::Strict) throw StatsError(m.describe(first.source, second.source));
    std::vector<std::string> common;
    const std::set<std::string> b(second.subjects.begin(), second.subjects.end());
    for (const auto& s : first.subjects)
        if (b.count(s)) common.push_back(s);
    return {restrictTo(first, common), restrictTo(second, common)};
}

} // namespace soma::stats
