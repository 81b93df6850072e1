#pragma once
/// \file manifest.h
/// \brief A cohort's manifest: one CSV row per scan file, checked before anything runs.
///
/// Columns (header `name [unit]`, as every table of ours): `subject` and `file` are required;
/// `units` (auto, mm, cm, dm, m; default auto) and `up` (auto, x, y, z, -x, -y, -z; default
/// auto) say how to read the file; `sex` (m or f), `weight [kg]`, `stature [m|cm|mm]` and
/// `landmarks` (a landmark file) are optional; any other column is carried into the cohort table
/// as it is (tape measurements, body composition). A relative file is relative to the
/// manifest's folder. Every error names the manifest's file and line.

#include "nodes/values/table_value.h"

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace soma::nodes::cohort {

/// A manifest or cohort folder that cannot be used; the message starts with "file:line: ".
struct CohortError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// One scan of the cohort.
struct ManifestRow {
    std::string subject;             ///< the id: letters, digits, '.', '_', '-'; the folder's name
    std::filesystem::path file;      ///< the scan, absolute
    std::string units = "auto";      ///< as acquire.file's `units`
    std::string up = "auto";         ///< as acquire.file's `up`
    std::string sex;                 ///< "m", "f" or "" (not given)
    double weightKg = 0;             ///< 0: not given
    double statureM = 0;             ///< 0: not given
    std::filesystem::path landmarks; ///< absolute; empty: not given
    std::size_t line = 0;            ///< the row's line in the manifest (1-based)
};

struct Manifest {
    std::filesystem::path file;    ///< the manifest, as given
    std::vector<ManifestRow> rows; ///< in file order
    /// The columns carried into the cohort table, one row per scan: sex, weight and stature
    /// (normalised to kg and m) and every column the manifest has beyond the known ones.
    Table carried;
};

/// \brief Reads and checks a manifest.
/// \param file the manifest CSV
/// \return the rows, with every file made absolute
/// \throw CohortError "file:line: ..." for an unreadable or malformed CSV, a missing `subject` or
///        `file` column, an empty, repeated or unsafe subject id, a scan or landmark file that does
///        not exist, a unit or up axis not in the lists above, a sex other than m or f, a weight
///        outside 2-400 kg or a stature outside 0.4-2.6 m (after its unit), or no rows at all
Manifest readManifest(const std::filesystem::path& file);

/// \brief Whether `id` may name a subject: 1-100 characters of letters, digits, '.', '_' and
/// '-', not starting with '.'.
/// \param id the subject id
bool isSafeSubjectId(const std::string& id);

} // namespace soma::nodes::cohort
