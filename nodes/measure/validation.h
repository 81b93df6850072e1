#pragma once
/// \file validation.h
/// \brief `soma validate` without the graph: the virtual cohort, per-measurement agreement of
/// scan against truth with the ISO 20685-1 verdict, and the Markdown / CSV / SVG report.
///
/// ISO 20685-1:2018 accepts a scan-derived dimension when the 95% confidence interval of the
/// mean difference (scan - truth) lies inside +-(maximum allowable error). Differences are in
/// millimetres throughout this file, as the standard and the report state them.

#include "nodes/measure/standard_measures.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace soma::measure {

/// One virtual subject of the cohort: a body (preset or ANSUR II draw), a posture, a seed
/// (scanner noise, registration, outliers, and the ANSUR draw).
struct CohortSubject {
    std::string id;     ///< "s01" ...
    std::string preset; ///< hw body preset, or "ansur-female" / "ansur-male"
    std::string pose;
    std::uint64_t seed = 0;
};

/// \brief `count` subjects: the six presets first (female/male, thin to obese), then ANSUR II draws of
/// alternating sex; postures cycle through `poses` (empty: standard, arms-relaxed, legs-apart,
/// ISO 20685-1's scanning posture and two common deviations); seeds follow from `seed` so that
/// two cohorts with different seeds share no scan.
/// \param count the cohort size; 0: none
/// \param seed  the cohort seed (subject i gets seed * 1000 + i + 1)
/// \param poses pose names (hw::poseNames), cycled; empty: the default three
std::vector<CohortSubject> validationCohort(std::size_t count, std::uint64_t seed,
                                            const std::vector<std::string>& poses = {});

/// One measurement of one subject. Values in mm, NaN when missing; the reason says which
/// side (truth or scan) could not take it and why.
struct PairedMeasurement {
    std::string subject, id;
    double truthMm = 0, scanMm = 0;
    std::string missingReason; ///< "" when both were measured
    /// measure.standard's qc of each side ("ok", "bridged", "implausible: ..."; "" when absent)
    std::string truthQc, scanQc;
    /// \brief True when both sides were measured.
    bool measured() const { return missingReason.empty(); }
};

/// \brief The ISO 20685-1 check: [ciLower, ciUpper] inside [-allowable, +allowable] (bounds included).
/// \param ciLowerMm   the interval's lower end, mm
/// \param ciUpperMm   its upper end, mm
/// \param allowableMm the maximum allowable error, mm
bool withinAllowableError(double ciLowerMm, double ciUpperMm, double allowableMm);

/// Agreement of one measurement over the cohort.
struct MeasurementAgreement {
    std::string id, table1;
    double allowableMm = 0;
    std::size_t n = 0;                                ///< subjects with both values
    std::map<std::string, std::size_t> missing;       ///< reason -> subjects
    double meanDifferenceMm = 0, sdMm = 0, maeMm = 0; ///< SD with n - 1
    double ciLowerMm = 0, ciUpperMm = 0;              ///< mean -+ t_{n-1} SD / sqrt(n)
    std::string verdict;                              ///< "pass", "fail", or "n/a (...)" when n < 2
    std::vector<double> truthMm, scanMm;              ///< the measured pairs, for the plot
    /// \brief Subjects missing this measurement, over every reason.
    std::size_t missingCount() const;
};

/// \brief The agreement of one measurement over the pairs that carry its id: mean difference,
/// SD, MAE, the Student t interval and the verdict (NaN statistics and "n/a (...)" for n < 2).
/// \param definition the measurement (its id, Table 1 name and allowable error, m)
/// \param pairs      every pair of the cohort; other ids are ignored
/// \param confidence the interval's level, in (0, 1)
MeasurementAgreement agreementOf(const Definition& definition, const std::vector<PairedMeasurement>& pairs,
                                 double confidence = 0.95);

struct CohortAgreement {
    std::vector<MeasurementAgreement> measurements; ///< Table 1 order
    double overallMaeMm = 0; ///< mean |scan - truth| over every measured pair of every measurement
    std::size_t pairs = 0, missing = 0, passing = 0, failing = 0, undecided = 0;
};

/// \brief agreementOf for every definition, with the cohort's totals.
/// \param definitions the measurements, in report order
/// \param pairs       every pair of the cohort
/// \param confidence  the intervals' level, in (0, 1)
CohortAgreement cohortAgreement(const std::vector<Definition>& definitions, const std::vector<PairedMeasurement>& pairs,
                                double confidence = 0.95);

/// \brief Per subject and measurement: subject, measurement, truth, scan, difference (mm), status
/// (and each side's qc).
/// \param file  the CSV file, replaced; its folder is created
/// \param pairs the rows
/// \throw std::runtime_error when the file cannot be opened or written (filesystem_error when its
///        folder cannot be made)
void writePairsCsv(const std::filesystem::path& file, const std::vector<PairedMeasurement>& pairs);
/// \brief Per measurement: the agreement table (what the Markdown shows, with full precision).
/// \param file      the CSV file, replaced; its folder is created
/// \param agreement the rows
/// \throw std::runtime_error as writePairsCsv
void writeAgreementCsv(const std::filesystem::path& file, const CohortAgreement& agreement);

/// What the report says about how it was made.
struct RunDescription {
    std::vector<CohortSubject> subjects;
    std::map<std::string, double> subjectSeconds;       ///< wall time per subject (cached nodes are fast)
    std::map<std::string, std::size_t> subjectComputed; ///< nodes computed per subject (0: all from the cache)
    std::string note;     ///< free text under the introduction (e.g. the cost of a cold run)
    std::string settings; ///< one line: scanner resolution, voxels ...
    std::string command;  ///< how to rerun
    double totalSeconds = 0;
};

/// \brief The Markdown report; `plots` maps a measurement id to its SVG path relative to the report.
/// \param agreement the cohort's agreement
/// \param pairs     every pair (for the worst cases and the implausible values)
/// \param run       how the run was made
/// \param plots     id -> SVG path; ids without a plot get none
std::string markdownReport(const CohortAgreement& agreement, const std::vector<PairedMeasurement>& pairs,
                           const RunDescription& run, const std::map<std::string, std::string>& plots);

/// \brief A Bland-Altman plot (difference scan - truth against the mean), or "" when the
/// differences have no spread to draw limits from (fewer than 3 pairs, or all equal).
/// \param m one measurement's agreement, with its pairs
std::string blandAltmanPlot(const MeasurementAgreement& m);

} // namespace soma::measure
