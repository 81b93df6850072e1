#pragma once
/// \file cohort_run.h
/// \brief `soma cohort`: every scan of a manifest through one pipeline, one `soma run` each.
///
/// Each subject runs as its own `soma run` process (a crash or a runaway subject cannot take the
/// others with it, and the Snakemake route runs the very same command), with the shared disk
/// cache, so a rerun resumes where the last one stopped and repeats nothing already computed.
/// Folder layout under the output folder:
///   subjects/ID/subject.json   what ran, its status, error and seconds (written last)
///   subjects/ID/log.txt        the run's own output
///   subjects/ID/PIPELINE/      the run's results and run.json, as `soma run --results` writes them
///   cohort.csv, cohort.json    the merged table (cohort_table.h), report.html (cohort_report.h)
///   Snakefile                  with --engine snakemake

#include "graph/registry.h"
#include "nodes/cohort/manifest.h"

#include <filesystem>
#include <string>
#include <vector>

namespace soma::nodes::cohort {

struct CohortOptions {
    std::filesystem::path manifest;
    std::filesystem::path pipeline; ///< empty: pipelines/anthropometry_file.yaml
    std::filesystem::path out = "results/cohort";
    std::filesystem::path cache;     ///< empty: $SOMA_CACHE or .soma-cache
    std::filesystem::path soma;      ///< the soma program; empty: this process's own
    int jobs = 1;                    ///< subjects at once
    int threads = 0;                 ///< worker threads per subject; 0: the cores / jobs
    std::vector<std::string> sets;   ///< KEY=VALUE overrides for every subject
    std::vector<std::string> only;   ///< run these subjects only; empty: all
    std::vector<std::string> tables; ///< outputs to merge; empty: every one-row table
    bool merge = true;               ///< write the cohort table and report afterwards
    bool quiet = false;
};

/// What one subject's run left in subjects/ID/subject.json.
struct SubjectStatus {
    std::string subject;
    std::string status; ///< "ok", "failed", or "not run" (no subject.json yet)
    std::string error;  ///< the run's error line when failed
    double seconds = 0;
    std::filesystem::path results; ///< subjects/ID/PIPELINE, absolute
};

/// \brief The pipeline file options name, or the shipped file route (the working tree's copy
/// first, so an edited pipeline is used, else the installed one).
/// \param options the cohort's options
std::filesystem::path pipelineFile(const CohortOptions& options);

/// \brief Worker threads each subject's run gets: options.threads, or the cores shared by the jobs.
/// \param options the cohort's options
int threadsPerSubject(const CohortOptions& options);

/// \brief Runs the subjects (all, or options.only), options.jobs at once, each as its own
/// `soma run` process: the pipeline with scan, units and up set from the subject's row, and
/// subject, weight, stature, sex and landmarks where the pipeline declares them, then the
/// options' own overrides. A failed subject is reported and the others go on; each one's status
/// is in its subjects/ID/subject.json (readSubjectStatus). Prints one progress line a subject on
/// stderr (done, failed, estimate of the time left) unless quiet.
/// \param manifest   the checked manifest
/// \param options    as above
/// \param registries the node registry the pipeline is loaded with (for its parameters)
/// \throw CohortError for an unknown subject in options.only, a pipeline that declares no `scan`
///        parameter, or a process that cannot start
/// \throw graph::PipelineError for a pipeline that cannot be loaded
void runSubjects(const Manifest& manifest, const CohortOptions& options, const graph::Registries& registries);

/// \brief Reads subjects/ID/subject.json under `out` ("not run" when it is missing or unreadable).
/// \param out     the cohort's output folder
/// \param subject the id
SubjectStatus readSubjectStatus(const std::filesystem::path& out, const std::string& subject);

/// \brief Writes out/Snakefile: one job a subject (`soma cohort MANIFEST --subject ID
/// --no-merge`, the same command the local engine runs) and the merge as the last rule, to run
/// with `snakemake --snakefile OUT/Snakefile --directory OUT --cores N` or a cluster profile.
/// \param manifest the checked manifest
/// \param options  as above (its paths are written absolute)
/// \return the Snakefile's path
/// \throw std::runtime_error when it cannot be written
std::filesystem::path writeSnakefile(const Manifest& manifest, const CohortOptions& options);

} // namespace soma::nodes::cohort
