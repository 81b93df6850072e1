// soma cohort: parse, check the manifest, run the subjects (or Snakemake), merge, report.
#include "nodes/cohort/cohort_command.h"

#include "graph/atomic_file.h"
#include "graph/cli.h"
#include "graph/pipeline.h"
#include "nodes/cohort/cohort_report.h"
#include "nodes/cohort/cohort_run.h"
#include "nodes/cohort/cohort_table.h"
#include "nodes/register.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdlib>
#include <iostream>
#include <sstream>

namespace soma::nodes {
namespace cohort {
namespace {

namespace fs = std::filesystem;

struct CommandOptions {
    CohortOptions cohort;
    std::string engine = "local";
    bool mergeOnly = false, snakefileOnly = false;
    std::string profile; ///< a Snakemake profile (a cluster's), passed as --profile
};

void printSummary(const Table& t, const fs::path& out) {
    std::size_t ok = 0, failed = 0;
    for (const std::string& s : t.text("status")) ok += s == "ok", failed += s == "failed";
    std::cout << fmt::format("cohort: {} subjects, {} ok, {} failed, {} not run; {} and {}\n", t.rowCount(), ok, failed,
                             t.rowCount() - ok - failed, (out / "cohort.csv").string(), (out / "report.html").string());
}

/// cohort.csv, cohort.json and report.html from the subjects' results; prints the summary line.
void mergeAndReport(const Manifest& m, const CohortOptions& o, const graph::Registries& registries) {
    std::vector<std::string> outputs = o.tables;
    if (outputs.empty()) // the pipeline's outputs, in its order
        for (const graph::PortRef& p : graph::loadPipeline(pipelineFile(o), registries.nodes).outputs)
            outputs.push_back(p.str());
    Table t = mergeCohort(m, o.out, outputs, !o.tables.empty());
    std::ostringstream csv;
    writeTableCsv(csv, t);
    graph::writeFileAtomically(o.out / "cohort.csv", csv.str());
    graph::writeFileAtomically(o.out / "cohort.json", tableJson(t));
    std::vector<std::string> carried;
    for (const TableColumn& c : m.carried.columns()) carried.push_back(c.name);
    writeCohortReport(t, carried, m.file.filename().string(), o.out / "report.html");
    if (!o.quiet) printSummary(t, o.out);
}

int runSnakemake(const Manifest& m, const CommandOptions& c) {
    const fs::path snakefile = writeSnakefile(m, c.cohort);
    if (!c.cohort.quiet) std::cerr << "wrote " << snakefile.string() << "\n";
    if (c.snakefileOnly) return 0;
    const int cores = std::max(1, c.cohort.jobs) * threadsPerSubject(c.cohort);
    std::string command = fmt::format("snakemake --snakefile '{}' --directory '{}' --cores {} --keep-going --quiet",
                                      fs::absolute(snakefile).string(), fs::absolute(c.cohort.out).string(), cores);
    if (!c.profile.empty()) command += " --profile '" + c.profile + "'";
    if (std::system("command -v snakemake > /dev/null 2>&1") != 0)
        throw CohortError("snakemake is not on PATH (Debian: apt-get install snakemake); the Snakefile is " +
                          snakefile.string());
    int rc = std::system(command.c_str());
    if (rc != 0) throw CohortError(fmt::format("snakemake failed (status {}): {}", rc, command));
    if (!c.cohort.quiet) printSummary(readTableCsv(c.cohort.out / "cohort.csv"), c.cohort.out); // the merge rule's
    return 0;
}

int run(const CommandOptions& c, const graph::Registries& registries) {
    Manifest m;
    try {
        m = readManifest(c.cohort.manifest);
    } catch (const CohortError& e) { // a bad manifest is bad usage: nothing ran
        std::cerr << "error: " << e.what() << "\n";
        return graph::kExitUsage;
    }
    if (c.engine == "snakemake") return runSnakemake(m, c);
    if (!c.mergeOnly) runSubjects(m, c.cohort, registries);
    if (c.cohort.merge) mergeAndReport(m, c.cohort, registries);
    return 0;
}

} // namespace

int runCohortCommand(const std::vector<std::string>& args, const graph::Registries& registries) {
    CLI::App app{"run every scan of a manifest through a pipeline; one table, one report", "soma cohort"};
    CommandOptions c;
    CohortOptions& o = c.cohort;
    app.add_option("manifest", o.manifest,
                   "CSV: subject, file, [units, up, sex, weight [kg], stature [m], "
                   "landmarks, any other column]")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--pipeline", o.pipeline, "per-subject pipeline (default pipelines/anthropometry_file.yaml)")
        ->check(CLI::ExistingFile);
    app.add_option("--out", o.out, "output folder: subjects/, cohort.csv, report.html (default results/cohort)");
    app.add_option("--cache", o.cache, "cache folder shared by the subjects (default $SOMA_CACHE or .soma-cache)");
    app.add_option("--jobs", o.jobs, "subjects at once (default 1)")->check(CLI::Range(1, 256));
    app.add_option("--threads", o.threads, "worker threads per subject (default: the cores / jobs)")
        ->check(CLI::Range(0, 256));
    app.add_option("--set", o.sets, "KEY=VALUE override for every subject's pipeline (as soma run --set)");
    app.add_option("--subject", o.only, "run this subject only (repeatable)");
    app.add_option("--table", o.tables,
                   "output to merge, e.g. trunk.summary (repeatable; default: every one-row table)");
    app.add_flag(
        "--no-merge", [&](std::int64_t) { o.merge = false; }, "run the subjects, write no cohort table");
    app.add_flag("--merge-only", c.mergeOnly, "run nothing: merge the subjects' results as they are");
    app.add_option("--engine", c.engine, "local (default) or snakemake (writes OUT/Snakefile and runs it)")
        ->check(CLI::IsMember({"local", "snakemake"}));
    app.add_option("--profile", c.profile, "snakemake: a profile folder (a Slurm cluster's, see docs/cohort.md)");
    app.add_flag("--snakefile-only", c.snakefileOnly, "snakemake: write the Snakefile, run nothing");
    app.add_option("--soma", o.soma, "the soma program the subjects run (default: this one)");
    app.add_flag("--quiet", o.quiet, "no progress lines");
    if (std::optional<int> ended = graph::parseCommandArguments(app, args)) return *ended;
    // std::invalid_argument: a malformed --set; PipelineError: a pipeline that does not load
    return graph::exitCodeOf<std::invalid_argument, graph::PipelineError>([&] { return run(c, registries); });
}

} // namespace cohort

void registerCohortCommand(graph::Registries& registries) {
    const graph::Registries* r = &registries; // lives as long as the CLI that runs the command
    registries.commands["cohort"] = {"run a manifest of scan files through a pipeline: one table, one report (--help)",
                                     [r](const std::vector<std::string>& args) {
        return cohort::runCohortCommand(args, *r);
                                     }};
}

} // namespace soma::nodes
