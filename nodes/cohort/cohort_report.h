#pragma once
/// \file cohort_report.h
/// \brief The cohort report: one self-contained HTML page over the cohort table.
///
/// What ran (subjects ok, failed with their errors, not run), the subjects whose results are
/// flagged (reliable = 0, or a value outside its plausible range, with the reasons), the
/// distribution of each numeric measurement over the subjects whose run succeeded (n, mean, SD,
/// quartiles, range), and Pearson's r of each measurement with each numeric column the manifest
/// carried (weight, stature, BMI and the lab's own), with scatter plots against BMI.

#include "nodes/values/table_value.h"

#include <filesystem>
#include <string>

namespace soma::nodes::cohort {

/// \brief Writes the report of a cohort table (cohort_table.h's layout).
/// \param cohort  the merged table
/// \param carried the names of the columns the manifest carried (they are the correlations' references)
/// \param title   the page's heading (the manifest's name)
/// \param file    the HTML file, replaced
/// \throw soma::stats::StatsError when the file cannot be written
void writeCohortReport(const Table& cohort, const std::vector<std::string>& carried, const std::string& title,
                       const std::filesystem::path& file);

} // namespace soma::nodes::cohort
