#pragma once
/// \file cohort_table.h
/// \brief The cohort's one table: a row a subject of the manifest, in its order, with the
/// subject's status, the manifest's carried columns and every one-row table its run wrote.
///
/// Columns: subject, status ("ok", "failed", "not run"), error, then the manifest's sex, weight
/// [kg], stature [m] and extra columns, BMI [kg/m^2] where weight and stature are given, then the
/// measurements. A measurement column takes the ISO 7250-1 name where ISO 7250-1 has the
/// measurement (waist_girth -> waist_circumference), else its table's column name; a name that
/// another column already holds is prefixed with its output ("body.frame.stature"). A failed
/// subject's measurements are missing, never an earlier run's.

#include "nodes/cohort/cohort_run.h"
#include "nodes/values/table_value.h"

#include <filesystem>
#include <string>
#include <vector>

namespace soma::nodes::cohort {

/// \brief The ISO 7250-1 name of one of our measurement ids, or the id itself.
/// \param id a measure.standard id or a trunk summary column ("hip_girth", "stature")
std::string iso7250Name(const std::string& id);

/// \brief Merges the subjects' results (subjects/ID/subject.json and the run's CSV files) into
/// the cohort table.
/// \param manifest the checked manifest (its rows, in order, are the table's rows)
/// \param out      the cohort's output folder
/// \param outputs  the outputs to merge, in this order ("trunk.summary"); those that are not a
///                 table, or not a one-row one, are passed over unless `strict`
/// \param strict   the outputs were asked for by name: each must be a one-row table
/// \return the table, one row a manifest row
/// \throw CohortError for a results file that cannot be read (naming it), or with `strict` an
///        output that is not a one-row table
Table mergeCohort(const Manifest& manifest, const std::filesystem::path& out, const std::vector<std::string>& outputs,
                  bool strict = false);

} // namespace soma::nodes::cohort
