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
    CsvSource source;         ///< file and row lines when read from CSV; else a label
    std::string subject;      ///< subject column; empty: the first column
    std::vector<std::string> columns; ///< measurement columns; empty: every numeric column but the subject
};

/// Long form: one row per observation.
struct LongSpec {
    std::string subject = "subject", measurement = "measurement", rater = "rater", trial = "trial", value = "value";
};

/// Wide form of a table: subjects x the chosen numeric columns (NaN where missing).
stats::WideTable wideTable(const TableInput& in);
/// Long form of a table; the rater column may also be called "method"; the trial column is optional.
stats::LongTable longTable(const TableInput& in, const LongSpec& spec);
/// Units by column name, from the table's header.
std::string unitOf(const Table& table, const std::string& column);

/// One measurement rated by several raters (or taken in several trials): subjects x raters.
struct RatedMeasurement {
    std::string name, unit;
    stats::WideTable ratings;
};

enum class Across { Auto, Raters, Trials };

/// One wide table: its columns are the raters or trials of one measurement.
RatedMeasurement ratedFromWide(const TableInput& in, const std::string& measurementName);
/// Several wide tables, one per rater or trial (named after its source): one measurement per common column.
std::vector<RatedMeasurement> ratedFromFiles(const std::vector<TableInput>& raters);
/// Long form: per measurement (and trial or rater), subjects x raters or x trials.
std::vector<RatedMeasurement> ratedFromLong(const TableInput& in, const LongSpec& spec, Across across);

struct Options {
    stats::MissingPolicy missing = stats::MissingPolicy::Pairwise;
    double confidence = 0.95;
    double allowableError = 0; ///< agreement: ISO 20685-1 check; 0 = not checked
    stats::CorrelationMethod method = stats::CorrelationMethod::Pearson;
};

struct ReliabilityResult {
    Table summary; ///< per measurement: n, k, the six ICCs, alpha, and r / paired t when k = 2
    Table icc;     ///< per measurement and form: ICC, F test, confidence interval
    Table pairs;   ///< per measurement and pair of raters: Pearson r, paired t
    std::vector<std::string> notes; ///< excluded subjects and missing values
    std::vector<RatedMeasurement> measurements;
};
ReliabilityResult reliability(const std::vector<RatedMeasurement>& measurements, const Options& options);

/// Two methods on the same subjects: method A and method B, each subjects x measurements.
struct MethodPair {
    stats::WideTable a, b;
    std::string aName, bName;
    std::vector<std::string> units; ///< per measurement column
};
/// Two tables with the same measurement columns (subjects must match).
MethodPair methodsFromTables(const TableInput& a, const TableInput& b);
/// One table with a column per method: one measurement, A - B.
MethodPair methodsFromColumns(const TableInput& in, const std::string& aColumn, const std::string& bColumn);

/// Long form with exactly two raters (the methods): one measurement per measurement (and trial).
MethodPair methodsFromLong(const TableInput& in, const LongSpec& spec);

struct AgreementResult {
    Table agreement; ///< per measurement: Bland-Altman, ICC, paired t, r, ISO 20685-1 verdict
    std::vector<std::string> notes;
    std::vector<stats::BlandAltman> blandAltman;
    MethodPair methods;
};
AgreementResult agreement(const MethodPair& methods, const Options& options);

struct CorrelationResult {
    Table correlations; ///< long: descriptor, reference, n, r, p, CI
    Table matrix;       ///< descriptors x references, r (the thesis's Table 2)
    Table regressions;  ///< reference = a + b descriptor, per pair
    std::vector<std::string> notes;
    stats::WideTable descriptors, references;
};
/// `references` empty (no reference table): every descriptor against every other.
CorrelationResult correlate(const stats::WideTable& descriptors, const stats::WideTable* references, const Options& options);

void addToReport(stats::Report& report, const ReliabilityResult& result);
void addToReport(stats::Report& report, const AgreementResult& result, const Options& options);
void addToReport(stats::Report& report, const CorrelationResult& result);
/// A Table as a report table (numbers to 10 significant digits; units in the header).
stats::ReportTable reportTable(const std::string& id, const std::string& title, const Table& table,
                               const std::string& note = {});

} // namespace soma::nodes::statsnodes
