#pragma once
/// \file stats_analyses.h
/// \brief The three validation analyses shared by the `stats.*` nodes and `soma stats`:
/// reliability of repeated or rater measurements, agreement of two methods, and correlation
/// of scan descriptors with reference variables. Each takes measurement tables (Table
/// values, as read from CSV), returns result Tables, and can add itself to an HTML report.
///
/// Errors: bad input (a text column where numbers are needed, repeated or missing subject
/// ids, mismatched subjects, fewer than 3 subjects, zero variance) throws stats::StatsError
/// with a message naming the source file (and line, when known) and the measurement.

#include "nodes/stats/report.h"
#include "nodes/stats/table.h"
#include "nodes/values/table_value.h"

#include <string>
#include <vector>

namespace soma::nodes::statsnodes {

/// A Table with where it came from (for messages) and how to read it.
struct TableInput {
    const Table* table = nullptr;
    CsvSource source;                 ///< file and row lines when read from CSV; else a label
    std::string subject;              ///< subject column; empty: the first column
    std::vector<std::string> columns; ///< measurement columns; empty: every numeric column but the subject
};

/// Long form: one row per observation.
struct LongSpec {
    std::string subject = "subject", measurement = "measurement", rater = "rater", trial = "trial", value = "value";
};

/// \brief Wide form of a table: subjects x the chosen numeric columns (NaN where missing).
/// \param in the table, its source, subject column and measurement columns
/// \throw StatsError for a table without columns, a missing or repeated subject id, a chosen
///        column that is absent or holds text, or no numeric measurement column
stats::WideTable wideTable(const TableInput& in);
/// \brief Long form of a table; the rater column may also be called "method"; the trial column is
/// optional ("1" when absent).
/// \param in   the table and its source
/// \param spec the column names
/// \throw StatsError for a missing subject, measurement, rater or value column, a value column of
///        text, an empty cell in those columns, a repeated observation, or no rows
stats::LongTable longTable(const TableInput& in, const LongSpec& spec);
/// \brief Units by column name, from the table's header.
/// \param table  the table
/// \param column a column name
/// \return the unit; "" for a column without one or not in the table
std::string unitOf(const Table& table, const std::string& column);

/// One measurement rated by several raters (or taken in several trials): subjects x raters.
struct RatedMeasurement {
    std::string name, unit;
    stats::WideTable ratings;
};

enum class Across { Auto, Raters, Trials };

/// \brief One wide table: its columns are the raters or trials of one measurement.
/// \param in              the table
/// \param measurementName the measurement's name; empty: the source's file stem
/// \throw StatsError as wideTable, or for fewer than 2 rater or trial columns
RatedMeasurement ratedFromWide(const TableInput& in, const std::string& measurementName);
/// \brief Several wide tables, one per rater or trial (named after its source): one measurement per
/// common column.
/// \param raters the tables, at least one; their subjects must match
/// \throw StatsError as wideTable, for subjects that differ between tables, a common column whose
///        unit differs, or no common column
std::vector<RatedMeasurement> ratedFromFiles(const std::vector<TableInput>& raters);
/// \brief Long form: per measurement (and trial or rater), subjects x raters or x trials.
/// \param in     the long table
/// \param spec   the column names
/// \param across Raters, Trials, or Auto (raters when there are several, else trials)
/// \throw StatsError as longTable, or for a measurement with only one rater (trial)
std::vector<RatedMeasurement> ratedFromLong(const TableInput& in, const LongSpec& spec, Across across);

struct Options {
    stats::MissingPolicy missing = stats::MissingPolicy::Pairwise;
    double confidence = 0.95;
    double allowableError = 0; ///< agreement: ISO 20685-1 check; 0 = not checked
    stats::CorrelationMethod method = stats::CorrelationMethod::Pearson;
};

struct ReliabilityResult {
    Table summary;                  ///< per measurement: n, k, the six ICCs, alpha, and r / paired t when k = 2
    Table icc;                      ///< per measurement and form: ICC, F test, confidence interval
    Table pairs;                    ///< per measurement and pair of raters: Pearson r, paired t
    std::vector<std::string> notes; ///< excluded subjects and missing values
    std::vector<RatedMeasurement> measurements;
};
/// \brief ICCs, Cronbach's alpha and, for two raters, r and the paired t test per measurement.
/// \param measurements the rated measurements
/// \param options      missing-value policy and confidence level
/// \throw StatsError naming the measurement when a statistic cannot be computed (too few subjects,
///        zero variance, ...)
ReliabilityResult reliability(const std::vector<RatedMeasurement>& measurements, const Options& options);

/// Two methods on the same subjects: method A and method B, each subjects x measurements.
struct MethodPair {
    stats::WideTable a, b;
    std::string aName, bName;
    std::vector<std::string> units; ///< per measurement column
};
/// \brief Two tables with the same measurement columns (subjects must match).
/// \param a method A's table
/// \param b method B's table
/// \throw StatsError as wideTable, for subjects that differ, a common column whose unit differs,
///        or no common column
MethodPair methodsFromTables(const TableInput& a, const TableInput& b);
/// \brief One table with a column per method: one measurement, A - B.
/// \param in      the table
/// \param aColumn method A's column
/// \param bColumn method B's column
/// \throw StatsError as wideTable, or when the two columns' units differ
MethodPair methodsFromColumns(const TableInput& in, const std::string& aColumn, const std::string& bColumn);

/// \brief Long form with exactly two raters (the methods): one measurement per measurement (and
/// trial).
/// \param in   the long table
/// \param spec the column names
/// \throw StatsError as ratedFromLong, for a measurement without exactly two methods, or methods
///        that differ between measurements
MethodPair methodsFromLong(const TableInput& in, const LongSpec& spec);

struct AgreementResult {
    Table agreement; ///< per measurement: Bland-Altman, ICC, paired t, r, ISO 20685-1 verdict
    std::vector<std::string> notes;
    std::vector<stats::BlandAltman> blandAltman;
    MethodPair methods;
};
/// \brief Bland-Altman, ICC, paired t, r and (when options.allowableError > 0) the ISO 20685-1
/// verdict per measurement.
/// \param methods the two methods' values
/// \param options missing-value policy, confidence level, allowable error (the data's unit)
/// \throw StatsError naming the measurement when a statistic cannot be computed
AgreementResult agreement(const MethodPair& methods, const Options& options);

struct CorrelationResult {
    Table correlations; ///< long: descriptor, reference, n, r, p, CI
    Table matrix;       ///< descriptors x references, r (the thesis's Table 2)
    Table regressions;  ///< reference = a + b descriptor, per pair
    std::vector<std::string> notes;
    stats::WideTable descriptors, references;
};
/// \brief Correlations (and simple regressions) of descriptors with reference variables.
/// `references` empty (no reference table): every descriptor against every other.
/// \param descriptors the scan descriptors, subjects x columns
/// \param references  the reference variables (subjects must match); null: none
/// \param options     missing-value policy, confidence level, Pearson or Spearman
/// \throw StatsError for fewer than 2 columns without references, subjects that differ, or naming
///        the pair when a statistic cannot be computed
CorrelationResult correlate(const stats::WideTable& descriptors, const stats::WideTable* references,
                            const Options& options);

/// \brief Adds the reliability tables and notes to `report`, and for each measurement (up to a
/// limit) a scatter and a Bland-Altman plot of its first two raters.
/// \param report the report
/// \param result reliability's result
/// \throw StatsError when a measurement's first two raters cannot give a Bland-Altman analysis
///        (stats::blandAltman: fewer than 3 complete pairs, differences all equal)
void addToReport(stats::Report& report, const ReliabilityResult& result);
/// \brief Adds the agreement table, notes and a scatter and a Bland-Altman plot per measurement
/// (up to a limit).
/// \param report  the report
/// \param result  agreement's result
/// \param options the options it ran with (for the allowable error's note)
void addToReport(stats::Report& report, const AgreementResult& result, const Options& options);
/// \brief Adds the correlation tables, notes and scatter plots.
/// \param report the report
/// \param result correlate's result
void addToReport(stats::Report& report, const CorrelationResult& result);
/// \brief A Table as a report table (numbers to 10 significant digits; units in the header).
/// \param id    the table's CSV stem and anchor
/// \param title its heading
/// \param table the Table
/// \param note  shown under it; empty: none
stats::ReportTable reportTable(const std::string& id, const std::string& title, const Table& table,
                               const std::string& note = {});

} // namespace soma::nodes::statsnodes
