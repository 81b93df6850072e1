#pragma once
/// \file table.h
/// \brief Measurement tables from CSV, in wide form (subject, then one column per
/// measurement) and long form (subject, measurement, rater or method, trial, value), with
/// missing values reported and excluded listwise or pairwise.
///
/// Missing values are the empty field and NA, N/A, NaN (any case); they are stored as NaN and
/// listed with their file:line so a report can say exactly what was left out.

#include "nodes/stats/descriptive.h"
#include "nodes/stats/stats_error.h"

#include <Eigen/Core>

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace soma::stats {

/// A malformed input file. what() reads "file:line: column 'name': message".
class TableError : public StatsError {
public:
    TableError(std::string file, std::size_t line, std::string column, const std::string& message);
    const std::string& file() const { return file_; }
    std::size_t line() const { return line_; }
    const std::string& column() const { return column_; }

private:
    std::string file_;
    std::size_t line_;
    std::string column_;
};

struct MissingValue {
    std::string file;
    std::size_t line = 0;  ///< 0 when no row exists at all (long form, absent combination)
    std::string column;
    std::string subject;
};

/// Subjects x measurements; NaN marks a missing value.
struct WideTable {
    std::string source;
    std::vector<std::string> subjects;
    std::vector<std::string> columns;
    Eigen::MatrixXd values;
    std::vector<MissingValue> missing;

    Eigen::Index columnIndex(const std::string& name) const;  ///< throws StatsError
    Sample column(const std::string& name) const;            ///< NaN where missing
};

struct CsvOptions {
    char delimiter = ',';
    /// Wide form: the subject column; empty means the first column.
    std::string subjectColumn;
    /// Wide form: the measurement columns to read (others are skipped unparsed, so text
    /// columns may sit beside them); empty means every column but the subject.
    std::vector<std::string> columns;
};

WideTable readWideCsv(const std::string& path, const CsvOptions& options = {});
WideTable parseWideCsv(std::istream& in, const std::string& source, const CsvOptions& options = {});

struct LongRecord {
    std::string subject, measurement, rater, trial;
    double value = 0;  ///< NaN when missing
    std::size_t line = 0;
};

/// Long form. Header names are matched case-insensitively: subject, measurement,
/// rater (or method), trial (optional; "1" when absent), value.
struct LongTable {
    std::string source;
    std::vector<LongRecord> records;
    std::vector<MissingValue> missing;

    std::vector<std::string> measurements() const;  ///< in order of first appearance
    std::vector<std::string> raters() const;
    std::vector<std::string> trials() const;
    /// Subjects x raters for one measurement and trial (inter-rater reliability).
    WideTable byRater(const std::string& measurement, const std::string& trial) const;
    /// Subjects x trials for one measurement and rater (test-retest reliability).
    WideTable byTrial(const std::string& measurement, const std::string& rater) const;
};

LongTable readLongCsv(const std::string& path, char delimiter = ',');
LongTable parseLongCsv(std::istream& in, const std::string& source, char delimiter = ',');

/// Listwise deletion: keep subjects with every listed column present (all columns if empty).
struct CompleteCases {
    std::vector<std::string> columns;
    std::vector<std::string> subjects;
    std::vector<std::string> excludedSubjects;
    Eigen::MatrixXd values;
};
CompleteCases listwiseComplete(const WideTable& table, const std::vector<std::string>& columns = {});

/// Pairwise deletion for two columns.
struct PairedSample {
    Sample x, y;
    std::vector<std::string> subjects;
    std::vector<std::string> excludedSubjects;
};
PairedSample pairwiseComplete(const WideTable& table, const std::string& xColumn,
                              const std::string& yColumn);

enum class MissingPolicy { Listwise, Pairwise };

/// Subjects present in one file but not the other (e.g. scan and tape files).
struct SubjectMismatch {
    std::vector<std::string> onlyInFirst, onlyInSecond;
    bool empty() const { return onlyInFirst.empty() && onlyInSecond.empty(); }
    std::string describe(const std::string& first, const std::string& second) const;
};
SubjectMismatch compareSubjects(const WideTable& first, const WideTable& second);

enum class SubjectMatching {
    Strict,     ///< any mismatch throws StatsError listing the subjects
    Intersect,  ///< keep common subjects (in the first file's order); report the rest
};
/// Both tables restricted to common subjects, rows in the same order.
std::pair<WideTable, WideTable> alignSubjects(const WideTable& first, const WideTable& second,
                                              SubjectMatching matching,
                                              SubjectMismatch* mismatch = nullptr);

}  // namespace soma::stats
