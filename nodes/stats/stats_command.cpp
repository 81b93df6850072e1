#include "nodes/stats/stats_command.h"

#include "graph/cli.h"
#include "nodes/stats/stats_analyses.h"
#include "nodes/values/table_value.h"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>

namespace soma::nodes {

namespace fs = std::filesystem;
namespace sn = statsnodes;

namespace {

/// Bad usage found after parsing (wrong number of files for the analysis).
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Request {
    std::string analysis;
    std::vector<std::string> files;
    bool longForm = false;
    std::string missing = "pairwise", method = "pearson", subject, out = "results/stats";
    std::vector<std::string> columns;
    double allowableError = 0, confidence = 0.95;
};

// The tables stay alive beside the inputs that point at them.
struct Inputs {
    std::vector<std::unique_ptr<Table>> tables;
    std::vector<sn::TableInput> list;
};

Inputs readInputs(const Request& req) {
    Inputs in;
    for (const std::string& file : req.files) {
        sn::TableInput input;
        in.tables.push_back(std::make_unique<Table>(readTableCsv(file, &input.source)));
        input.table = in.tables.back().get();
        input.subject = req.subject;
        input.columns = req.columns;
        in.list.push_back(std::move(input));
    }
    return in;
}

sn::Options options(const Request& req) {
    sn::Options o;
    o.missing = req.missing == "listwise" ? stats::MissingPolicy::Listwise : stats::MissingPolicy::Pairwise;
    o.confidence = req.confidence;
    o.allowableError = req.allowableError;
    o.method = req.method == "spearman" ? stats::CorrelationMethod::Spearman : stats::CorrelationMethod::Pearson;
    return o;
}

sn::LongSpec longSpec(const Request& req) {
    sn::LongSpec spec;
    if (!req.subject.empty()) spec.subject = req.subject;
    return spec;
}

void requireFiles(const Request& req, std::size_t most, const std::string& what) {
    if (req.files.size() > most) throw UsageError("stats " + req.analysis + " takes " + what);
}

std::vector<std::pair<std::string, Table>> runReliability(const Request& req, const Inputs& in, stats::Report& report) {
    std::vector<sn::RatedMeasurement> rated;
    if (req.longForm) {
        requireFiles(req, 1, "one long-form file");
        rated = sn::ratedFromLong(in.list[0], longSpec(req), sn::Across::Auto);
    } else if (in.list.size() == 1) {
        rated.push_back(sn::ratedFromWide(in.list[0], ""));
    } else {
        rated = sn::ratedFromFiles(in.list);
    }
    sn::ReliabilityResult r = sn::reliability(rated, options(req));
    sn::addToReport(report, r);
    return {{"reliability", std::move(r.summary)}, {"icc", std::move(r.icc)}, {"pairs", std::move(r.pairs)}};
}

std::vector<std::pair<std::string, Table>> runAgreement(const Request& req, const Inputs& in, stats::Report& report) {
    requireFiles(req, 2, "two files (method a, method b) or one file with both methods");
    sn::MethodPair methods;
    if (in.list.size() == 2) {
        methods = sn::methodsFromTables(in.list[0], in.list[1]);
    } else if (req.longForm) {
        methods = sn::methodsFromLong(in.list[0], longSpec(req));
    } else {
        stats::WideTable w = sn::wideTable(in.list[0]);
        if (w.columns.size() != 2)
            throw stats::StatsError(req.files[0] + ": one file must hold exactly two method columns (found " +
                                    std::to_string(w.columns.size()) + "; choose them with --columns A,B)");
        methods = sn::methodsFromColumns(in.list[0], w.columns[0], w.columns[1]);
    }
    sn::Options o = options(req);
    sn::AgreementResult r = sn::agreement(methods, o);
    sn::addToReport(report, r, o);
    return {{"agreement", std::move(r.agreement)}};
}

std::vector<std::pair<std::string, Table>> runCorrelate(const Request& req, const Inputs& in, stats::Report& report) {
    requireFiles(req, 2, "a descriptor file and optionally a reference file");
    if (req.longForm) throw UsageError("stats correlate reads wide files only (subject, then one column per variable)");
    stats::WideTable descriptors = sn::wideTable(in.list[0]);
    std::optional<stats::WideTable> references;
    if (in.list.size() == 2) references = sn::wideTable(in.list[1]);
    sn::CorrelationResult r = sn::correlate(descriptors, references ? &*references : nullptr, options(req));
    sn::addToReport(report, r);
    return {{"correlations", std::move(r.correlations)},
            {"matrix", std::move(r.matrix)},
            {"regressions", std::move(r.regressions)}};
}

int writeResults(const Request& req, const std::vector<std::pair<std::string, Table>>& tables,
                 const stats::Report& report) {
    fs::create_directories(req.out);
    for (const auto& [name, table] : tables) {
        fs::path file = fs::path(req.out) / (name + ".csv");
        writeTableCsv(file, table);
        std::cout << file.string() << "\n";
    }
    fs::path html = fs::path(req.out) / "report.html";
    report.writeHtml(html.string());
    std::cout << html.string() << "\n";
    return 0;
}

int run(const Request& req) {
    Inputs in = readInputs(req);
    stats::Report report("soma stats " + req.analysis + ": " + [&] {
        std::string s;
        for (const std::string& f : req.files) s += (s.empty() ? "" : ", ") + fs::path(f).filename().string();
        return s;
    }());
    std::vector<std::pair<std::string, Table>> tables = req.analysis == "reliability" ? runReliability(req, in, report)
                                                        : req.analysis == "agreement" ? runAgreement(req, in, report)
                                                                                      : runCorrelate(req, in, report);
    return writeResults(req, tables, report);
}

} // namespace

int runStatsCommand(const std::vector<std::string>& args) {
    CLI::App app{"validation statistics on CSV files: reliability (ICC, alpha, r, paired t), agreement "
                 "(Bland-Altman, ISO 20685-1), correlate (r matrix, regressions)",
                 "soma stats"};
    Request req;
    app.add_option("analysis", req.analysis, "reliability | agreement | correlate")
        ->required()
        ->check(CLI::IsMember({"reliability", "agreement", "correlate"}));
    app.add_option("files", req.files, "CSV files: wide (subject, then one column each) or, with --long, long form")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_flag("--long", req.longForm, "long form: subject, measurement, rater or method, trial (optional), value");
    app.add_option("--missing", req.missing, "pairwise (default) or listwise deletion of missing values")
        ->check(CLI::IsMember({"pairwise", "listwise"}));
    app.add_option("--allowable-error", req.allowableError, "agreement: ISO 20685-1 maximum allowable error, data unit")
        ->check(CLI::PositiveNumber);
    app.add_option("--confidence", req.confidence, "level of the confidence intervals (default 0.95)")
        ->check(CLI::Range(0.5, 0.999));
    app.add_option("--method", req.method, "correlate: pearson (default) or spearman")
        ->check(CLI::IsMember({"pearson", "spearman"}));
    app.add_option("--subject", req.subject, "subject id column (default: the first column; long form: subject)");
    app.add_option("--columns", req.columns, "measurement columns to use (default: every numeric column)")
        ->delimiter(',');
    app.add_option("--out", req.out, "folder for the CSV tables and report.html (default results/stats)");
    if (std::optional<int> ended = graph::parseCommandArguments(app, args)) return *ended;
    return graph::exitCodeOf<UsageError, stats::StatsError, graph::ValueLoadError>([&] { return run(req); });
}

void registerStatsCommand(graph::Registries& r) {
    r.commands["stats"] = {"validation statistics on CSV files: reliability|agreement|correlate FILE... (options: soma "
                           "stats reliability --help)",
                           runStatsCommand};
}

} // namespace soma::nodes
