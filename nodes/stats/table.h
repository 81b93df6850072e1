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
    /// \brief An error at a place in a file.
    /// \param file    the file (or source label)
    /// \param line    1-based; 0: no line (the file as a whole)
    /// \param column  the column's name; empty: none
    /// \param message what is wrong
    TableError(std::string file, std::size_t line, std::string column, const std::string& message);
    /// \brief The file named in the message.
    const std::string& file() const { return file_; }
    /// \brief The line, 0 for none.
    std::size_t line() const { return line_; }
    /// \brief The column, "" for none.
    const std::string& column() const { return column_; }

private:
    std::string file_;
    std::size_t line_;
    std::string column_;
};

struct MissingValue {
    std::string file;
    std::size_t line = 0; ///< 0 when no row exists at all (long form, absent combination)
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

    /// \brief The index of the column named `name`.
    /// \param name a measurement column
    /// \throw StatsError naming the source when there is no such column
    Eigen::Index columnIndex(const std::string& name) const; ///< throws StatsError
    /// \brief The values of one column, one per subject.
    /// \param name a measurement column
    /// \throw StatsError when there is no such column
    Sample column(const std::string& name) const; ///< NaN where missing
};

struct CsvOptions {
    char delimiter = ',';
    /// Wide form: the subject column; empty means the first column.
    std::string subjectColumn;
    /// Wide form: the measurement columns to read (others are skipped unparsed, so text
    /// columns may sit beside them); empty means every column but the subject.
    std::vector<std::string> columns;
};

/// \brief Reads a wide CSV file: a subject column and one column per measurement; empty cells
/// and missing-value tokens are NaN and listed in `missing`.
/// \param path    the file
/// \param options delimiter, subject column, measurement columns
/// \throw StatsError when the file cannot be opened
/// \throw TableError for malformed CSV, an empty file, a repeated or empty column name, a column
///        not in the header, a row with the wrong field count, a missing or repeated subject, or a
///        cell that is not a number
WideTable readWideCsv(const std::string& path, const CsvOptions& options = {});
/// \brief readWideCsv on a stream.
/// \param in      the CSV text
/// \param source  names the data in messages
/// \param options delimiter, subject column, measurement columns
/// \throw TableError as readWideCsv
WideTable parseWideCsv(std::istream& in, const std::string& source, const CsvOptions& options = {});

struct LongRecord {
    std::string subject, measurement, rater, trial;
    double value = 0; ///< NaN when missing
    std::size_t line = 0;
};

/// Long form. Header names are matched case-insensitively: subject, measurement,
/// rater (or method), trial (optional; "1" when absent), value.
struct LongTable {
    std::string source;
    std::vector<LongRecord> records;
    std::vector<MissingValue> missing;

    /// \brief The distinct measurement names.
    std::vector<std::string> measurements() const; ///< in order of first appearance
    /// \brief The distinct raters, in order of first appearance.
    std::vector<std::string> raters() const;
    /// \brief The distinct trials, in order of first appearance.
    std::vector<std::string> trials() const;
    /// \brief Subjects x raters for one measurement and trial (inter-rater reliability); absent
    /// combinations are missing (line 0).
    /// \param measurement a measurement name
    /// \param trial       a trial
    /// \throw StatsError when no record has that measurement and trial
    WideTable byRater(const std::string& measurement, const std::string& trial) const;
    /// \brief Subjects x trials for one measurement and rater (test-retest reliability); absent
    /// combinations are missing (line 0).
    /// \param measurement a measurement name
    /// \param rater       a rater
    /// \throw StatsError when no record has that measurement and rater
    WideTable byTrial(const std::string& measurement, const std::string& rater) const;
};

/// \brief Reads a long CSV file (see LongTable).
/// \param path      the file
/// \param delimiter the field separator
/// \throw StatsError when the file cannot be opened
/// \throw TableError for malformed CSV, an empty file, a missing or repeated header column, a row
///        with the wrong field count, an empty subject, measurement, rater or trial, a repeated
///        observation, or a value that is not a number
LongTable readLongCsv(const std::string& path, char delimiter = ',');
/// \brief readLongCsv on a stream.
/// \param in        the CSV text
/// \param source    names the data in messages
/// \param delimiter the field separator
/// \throw TableError as readLongCsv
LongTable parseLongCsv(std::istream& in, const std::string& source, char delimiter = ',');

/// Listwise deletion: keep subjects with every listed column present (all columns if empty).
struct CompleteCases {
    std::vector<std::string> columns;
    std::vector<std::string> subjects;
    std::vector<std::string> excludedSubjects;
    Eigen::MatrixXd values;
};
/// \brief The subjects with every listed column present, and their values.
/// \param table   the wide table
/// \param columns the columns to require; empty: all
/// \throw StatsError for a column the table lacks
CompleteCases listwiseComplete(const WideTable& table, const std::vector<std::string>& columns = {});

/// Pairwise deletion for two columns.
struct PairedSample {
    Sample x, y;
    std::vector<std::string> subjects;
    std::vector<std::string> excludedSubjects;
};
/// \brief The subjects with both columns present, and their two values.
/// \param table   the wide table
/// \param xColumn the first column
/// \param yColumn the second column
/// \throw StatsError for a column the table lacks
PairedSample pairwiseComplete(const WideTable& table, const std::string& xColumn, const std::string& yColumn);

enum class MissingPolicy { Listwise, Pairwise };

/// Subjects present in one file but not the other (e.g. scan and tape files).
struct SubjectMismatch {
    std::vector<std::string> onlyInFirst, onlyInSecond;
    /// \brief True when both files hold the same subjects.
    bool empty() const { return onlyInFirst.empty() && onlyInSecond.empty(); }
    /// \brief "subjects differ between A and B: only in A: ...; only in B: ..." ("none" for an empty
    /// list).
    /// \param first  the first file's name
    /// \param second the second file's name
    std::string describe(const std::string& first, const std::string& second) const;
};
/// \brief The subjects each table has and the other lacks, in each table's order.
/// \param first  the first table
/// \param second the second table
SubjectMismatch compareSubjects(const WideTable& first, const WideTable& second);

enum class SubjectMatching {
    Strict,    ///< any mismatch throws StatsError listing the subjects
    Intersect, ///< keep common subjects (in the first file's order); report the rest
};
/// \brief Both tables restricted to common subjects, rows in the same order (the first's).
/// \param first    the first table
/// \param second   the second table
/// \param matching Strict (any mismatch throws) or Intersect
/// \param mismatch receives the mismatch when not null (also when Strict throws)
/// \throw StatsError listing the subjects when matching is Strict and the subjects differ
std::pair<WideTable, WideTable> alignSubjects(const WideTable& first, const WideTable& second, SubjectMatching matching,
                                              SubjectMismatch* mismatch = nullptr);

} // namespace soma::stats
