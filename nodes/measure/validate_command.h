#pragma once
/// \file validate_command.h
/// \brief `soma validate`: a virtual cohort through scan -> clean -> remesh -> segment ->
/// markers -> naming -> measure.standard (pipelines/validate_subject.yaml, through the cache),
/// the truth by the same definitions on each source mesh with its true landmarks, and the ISO
/// 20685-1 report (Markdown, CSV, Bland-Altman SVGs).

#include "graph/registry.h"
#include "nodes/measure/validation.h"

#include <filesystem>
#include <string>
#include <vector>

namespace soma::nodes {

struct ValidateOptions {
    std::size_t subjects = 30;
    std::uint64_t seed = 1;
    std::vector<std::string> poses;                 ///< postures cycled over the subjects; empty: the default three
    std::filesystem::path out = "results/validate"; ///< measurements.csv, agreement.csv, report.md, ba/*.svg
    std::filesystem::path report;                   ///< the Markdown report; empty: out/report.md
    std::filesystem::path pipeline;                 ///< per-subject pipeline; empty: the shipped one of `landmarks`
    /// Where the scan's landmarks come from: "markers-truth" (markers named by the true landmarks,
    /// validate_subject.yaml), "markers-fit" (named by a fitted body template,
    /// validate_subject_markers_fit.yaml) or "fit" (the fitted template's own landmarks, no truth
    /// at all, validate_subject_fit.yaml).
    std::string landmarks = "markers-truth";
    std::filesystem::path cache; ///< empty: $SOMA_CACHE or .soma-cache
    bool quick = false;          ///< coarse scanner and voxels, for CI
    int resolution = 0;          ///< scanner rows per head; 0: 520 (quick: 200)
    double remeshVoxel = 0;      ///< m; 0: 0.006 (quick: 0.012)
    int threads = 0;             ///< evaluator workers; 0: all cores
    int parallel = 1;            ///< subjects evaluated side by side (each with one worker)
    bool quiet = false;
    std::string note;              ///< added to the report under its introduction
    std::vector<std::string> sets; ///< extra KEY=VALUE overrides for every subject's pipeline
};

/// One landmark of one subject: how far the scan's landmark lies from the true one.
struct LandmarkError {
    std::string subject, landmark;
    std::string source; ///< the scan landmark's source (marker, automatic, fitted, ...); "" when missing
    double errorMm = 0; ///< NaN when the scan has no landmark of that name
};

struct ValidateRun {
    std::vector<LandmarkError> landmarkErrors; ///< per subject, every true landmark, in the truth's order
    std::vector<measure::PairedMeasurement> pairs;
    measure::CohortAgreement agreement;
    measure::RunDescription description;
};

/// \brief Runs the cohort and writes the report files (landmark_errors.csv among them). A subject whose pipeline fails
/// has all its measurements missing with the node's error as the reason; the others go on. Throws std::runtime_error
/// for an unreadable pipeline or unwritable output. \param options    the cohort, pipeline, cache, output and speed
/// settings \param registries the node, value and command registries the pipeline is loaded with \throw
/// graph::PipelineError (a std::runtime_error) for a pipeline that cannot be loaded \throw std::invalid_argument for a
/// malformed override in options.sets \throw std::runtime_error (std::filesystem::filesystem_error among them) for an
/// output file
///        or folder that cannot be written
ValidateRun runValidation(const ValidateOptions& options, const graph::Registries& registries);

/// \brief `soma validate ARGS`: parses the options, runs runValidation and prints the summary line.
/// Exit codes: 0 success, 1 the run or its report failed, 2 bad usage.
/// \param args       the arguments after "validate", in order
/// \param registries as for runValidation
/// \return 0, 1 or 2 as said (0 also for --help); errors are printed, never thrown
int runValidateCommand(const std::vector<std::string>& args, const graph::Registries& registries);
/// \brief Adds "validate" to registries.commands.
/// \param registries kept by address: it must outlive the command
void registerValidateCommand(graph::Registries& registries);

} // namespace soma::nodes
