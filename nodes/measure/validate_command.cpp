// soma validate: the cohort through the per-subject pipeline, then the agreement report.
#include "nodes/measure/validate_command.h"

#include "graph/cache.h"
#include "graph/cli.h"
#include "graph/evaluator.h"
#include "graph/pipeline.h"
#include "hw/subjects/body.h"
#include "nodes/measure/standard_measures.h"
#include "nodes/stats/descriptive.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/table_value.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>

namespace soma::nodes {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& file, const std::string& text) {
    if (file.has_parent_path()) fs::create_directories(file.parent_path());
    std::ofstream out(file);
    out << text;
    if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

/// --landmarks -> the shipped per-subject pipeline of that route.
const std::map<std::string, std::string> kRoutes = {{"markers-truth", "validate_subject.yaml"},
                                                    {"markers-fit", "validate_subject_markers_fit.yaml"},
                                                    {"fit", "validate_subject_fit.yaml"}};

fs::path pipelineFile(const ValidateOptions& o) {
    return o.pipeline.empty() ? graph::shippedPipeline(kRoutes.at(o.landmarks)) : o.pipeline;
}

/// The output that feeds `measured`'s landmarks (named.landmarks, fit.landmarks, ...), or none.
std::optional<graph::PortRef> landmarkSource(const graph::Pipeline& pipeline) {
    const graph::NodeInstance* measured = pipeline.find("measured");
    if (!measured) return std::nullopt;
    auto it = measured->inputs.find("landmarks");
    return it == measured->inputs.end() ? std::nullopt : std::optional<graph::PortRef>(it->second);
}

const LandmarksValue* landmarksOf(const graph::RunResult& r, const std::string& port) {
    auto it = r.values.find(port);
    return it == r.values.end() ? nullptr : dynamic_cast<const LandmarksValue*>(it->second.get());
}

/// Every true landmark (scan.landmarks) against the scan's landmark of the same name.
std::vector<LandmarkError> landmarkErrorsOf(const std::string& subject, const graph::RunResult& r,
                                            const std::optional<graph::PortRef>& source) {
    std::vector<LandmarkError> out;
    const LandmarksValue* truth = landmarksOf(r, "scan.landmarks");
    if (!truth) return out;
    const LandmarksValue* scan = source ? landmarksOf(r, source->str()) : nullptr;
    for (const NamedPoint& t : truth->points()) {
        const NamedPoint* p = scan ? scan->find(t.name) : nullptr;
        out.push_back({subject, t.name, p ? landmarkSourceName(p->source) : "",
                       p ? measure::distanceBetween(p->position, t.position) * 1e3 : NAN});
    }
    return out;
}

void writeLandmarkErrorsCsv(const fs::path& file, const std::vector<LandmarkError>& errors) {
    std::string text = "subject,landmark,source,error [mm]\n";
    for (const LandmarkError& e : errors)
        text += fmt::format("{},{},{},{}\n", e.subject, e.landmark, e.source,
                            std::isnan(e.errorMm) ? std::string("missing") : fmt::format("{:.2f}", e.errorMm));
    writeText(file, text);
}

/// stats::quantile (linear interpolation) of a list, NaN for none.
double quantile(const std::vector<double>& v, double q) {
    return v.empty() ? NAN : stats::quantile(Eigen::Map<const stats::Sample>(v.data(), Eigen::Index(v.size())), q);
}

/// The report's landmark section: median, 90th percentile and maximum error per landmark and over all.
std::string landmarkSection(const std::vector<LandmarkError>& errors, const std::string& route) {
    if (errors.empty()) return "";
    std::map<std::string, std::vector<double>> by;
    std::map<std::string, std::size_t> missing;
    std::vector<double> all;
    for (const LandmarkError& e : errors) {
        if (std::isnan(e.errorMm)) {
            ++missing[e.landmark];
            continue;
        }
        by[e.landmark].push_back(e.errorMm), all.push_back(e.errorMm);
        missing.try_emplace(e.landmark, 0); // every landmark gets a row, missing or not
    }
    std::string s = fmt::format(
        "\n## Landmarks ({})\n\nDistance from each scan landmark to the true one (landmark_errors.csv). Over all: "
        "median {:.1f} mm, 90th percentile {:.1f} mm, n {}.\n\n| landmark | n | missing | median [mm] | p90 [mm] | "
        "max [mm] |\n|---|---|---|---|---|---|\n",
        route, quantile(all, 0.5), quantile(all, 0.9), all.size());
    for (const auto& [name, m] : missing) {
        const std::vector<double>& v = by[name];
        s += fmt::format("| {} | {} | {} | {:.1f} | {:.1f} | {:.1f} |\n", name, v.size(), m, quantile(v, 0.5),
                         quantile(v, 0.9), v.empty() ? NAN : *std::max_element(v.begin(), v.end()));
    }
    return s;
}

fs::path cacheDir(const ValidateOptions& o) { return o.cache.empty() ? graph::defaultCacheDir() : o.cache; }

int resolution(const ValidateOptions& o) { return o.resolution > 0 ? o.resolution : o.quick ? 200 : 520; }
double remeshVoxel(const ValidateOptions& o) { return o.remeshVoxel > 0 ? o.remeshVoxel : o.quick ? 0.012 : 0.006; }
double bodyVoxel(const ValidateOptions& o) { return o.quick ? 0.008 : 0.004; }

/// The subject's settings, for those parameters the pipeline declares (a pipeline that replays stored
/// scans may take only `subject`).
std::vector<graph::Override> overridesFor(const measure::CohortSubject& s, const ValidateOptions& o,
                                          const std::map<std::string, std::string>& declared) {
    std::vector<graph::Override> list;
    for (const std::string& kv :
         {"subject=" + s.id, "preset=" + s.preset, "pose=" + s.pose, "seed=" + std::to_string(s.seed),
          "resolution=" + std::to_string(resolution(o)), fmt::format("body_voxel={}", bodyVoxel(o)),
          fmt::format("remesh_voxel={}", remeshVoxel(o))})
        if (declared.count(kv.substr(0, kv.find('=')))) list.push_back(graph::Override::parse(kv));
    for (const std::string& kv : o.sets) list.push_back(graph::Override::parse(kv));
    return list;
}

struct DetailRow {
    double value = NAN; ///< mm
    std::string status, qc;
};

/// id -> its row of a measure.standard details table.
std::map<std::string, DetailRow> byId(const Table& details) {
    std::map<std::string, DetailRow> out;
    const auto& ids = details.text("id");
    for (std::size_t i = 0; i < ids.size(); ++i)
        out[ids[i]] = {details.numbers("value")[i], details.text("status")[i],
                       details.has("qc") ? details.text("qc")[i] : ""};
    return out;
}

/// "missing: landmark 'crotch' not provided" -> "landmark 'crotch' not provided (marker: no marker within
/// max_distance)": the naming report says why the scan has no such landmark.
std::string scanReason(const std::string& status, const Table* naming) {
    std::string reason = status.rfind("missing: ", 0) == 0 ? status.substr(9) : status;
    std::size_t a = reason.find("landmark '"), b = a == std::string::npos ? a : reason.find('\'', a + 10);
    if (!naming || b == std::string::npos) return reason;
    std::string name = reason.substr(a + 10, b - a - 10);
    const auto& names = naming->text("landmark");
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return reason + " (marker " + naming->text("status")[i] + ")";
    return reason;
}

const Table* tableOf(const graph::RunResult& r, const std::string& port) {
    auto it = r.values.find(port);
    auto* v = it == r.values.end() ? nullptr : dynamic_cast<const TableValue*>(it->second.get());
    return v ? &v->table() : nullptr;
}

std::vector<measure::PairedMeasurement> pairsOf(const std::string& subject, const graph::RunResult& r) {
    std::vector<measure::PairedMeasurement> pairs;
    const Table *truth = tableOf(r, "truth.details"), *scan = tableOf(r, "measured.details");
    std::map<std::string, DetailRow> t, s;
    if (r.ok && truth && scan) t = byId(*truth), s = byId(*scan);
    for (const measure::Definition& d : measure::table1Definitions()) {
        measure::PairedMeasurement p{subject, d.id, NAN, NAN, {}, {}, {}};
        if (!r.ok)
            p.missingReason = "pipeline failed: " + r.error;
        else if (!t.count(d.id) || !s.count(d.id))
            p.missingReason = "not in the pipeline's details tables";
        else {
            p.truthMm = t[d.id].value, p.scanMm = s[d.id].value, p.truthQc = t[d.id].qc, p.scanQc = s[d.id].qc;
            if (t[d.id].status != "measured")
                p.missingReason = "truth: " + scanReason(t[d.id].status, nullptr);
            else if (s[d.id].status != "measured")
                p.missingReason = "scan: " + scanReason(s[d.id].status, tableOf(r, "named.report"));
        }
        pairs.push_back(std::move(p));
    }
    return pairs;
}

/// One subject through the pipeline, with caches of its own so that subjects can run side by side.
graph::RunResult runSubject(const measure::CohortSubject& s, const ValidateOptions& o,
                            const graph::Registries& registries) {
    const std::map<std::string, std::string> declared = graph::loadPipeline(pipelineFile(o), registries.nodes).params;
    graph::Pipeline pipeline = graph::loadPipeline(pipelineFile(o), registries.nodes, overridesFor(s, o, declared));
    graph::DiskCache disk(cacheDir(o));
    graph::MemoryCache memory(std::size_t(256) << 20);
    graph::FileHashes files; // nothing remembered between subjects: each reads its own files, if any
    std::optional<graph::Evaluator> evaluator;
    try {
        evaluator.emplace(pipeline, registries.values, &disk, &memory, files);
    } catch (const std::runtime_error& e) { // an input file of this subject is unreadable: its cells go missing
        graph::RunResult failed;
        failed.ok = false, failed.error = e.what();
        return failed;
    }
    graph::RunOptions run;
    run.targets = {{"measured", "details", {}}, {"truth", "details", {}}};
    if (pipeline.find("named")) run.targets.push_back({"named", "report", {}}); // why a landmark is missing
    if (pipeline.find("scan") && pipeline.find("scan")->type->output("landmarks"))
        run.targets.push_back({"scan", "landmarks", {}});
    if (std::optional<graph::PortRef> source = landmarkSource(pipeline)) run.targets.push_back(*source);
    run.jobs = o.parallel > 1 ? 1 : o.threads;
    return evaluator->run(run);
}

/// One SVG per measurement under out/ba/; returns id -> path relative to the report.
std::map<std::string, std::string> writePlots(const measure::CohortAgreement& a, const fs::path& out,
                                              const fs::path& report) {
    std::map<std::string, std::string> plots;
    for (const measure::MeasurementAgreement& m : a.measurements) {
        std::string svg = measure::blandAltmanPlot(m);
        if (svg.empty()) continue;
        fs::path file = out / "ba" / (m.id + ".svg");
        writeText(file, svg);
        plots[m.id] = fs::relative(fs::absolute(file), fs::absolute(report).parent_path()).generic_string();
    }
    return plots;
}

std::string settingsLine(const ValidateOptions& o) {
    return fmt::format(
        "Pipeline `{}`: scanner 8 heads at {} x {} pixels, source body voxel {} mm, remesh.poisson voxel {} mm, "
        "cohort seed {}.",
        pipelineFile(o).generic_string(), resolution(o), std::lround(0.54 * resolution(o)), bodyVoxel(o) * 1e3,
        remeshVoxel(o) * 1e3, o.seed);
}

std::string rerunCommand(const ValidateOptions& o) {
    std::string c = fmt::format("soma validate --subjects {} --seed {}", o.subjects, o.seed);
    for (std::size_t i = 0; i < o.poses.size(); ++i) c += (i ? "," : " --poses ") + o.poses[i];
    if (o.quick) c += " --quick";
    if (o.resolution > 0) c += fmt::format(" --resolution {}", o.resolution);
    if (o.remeshVoxel > 0) c += fmt::format(" --remesh-voxel {}", o.remeshVoxel);
    if (o.parallel > 1) c += fmt::format(" --parallel {}", o.parallel);
    if (o.landmarks != "markers-truth") c += " --landmarks " + o.landmarks;
    if (!o.pipeline.empty()) c += " --pipeline " + o.pipeline.generic_string();
    for (const std::string& kv : o.sets) c += " --set " + kv;
    c += " --out " + o.out.generic_string();
    return o.report.empty() ? c : c + " --report " + o.report.generic_string();
}

} // namespace

ValidateRun runValidation(const ValidateOptions& o, const graph::Registries& registries) {
    using Clock = std::chrono::steady_clock;
    ValidateRun result;
    const std::vector<measure::CohortSubject>& cohort = result.description.subjects =
        measure::validationCohort(o.subjects, o.seed, o.poses);
    std::vector<std::vector<measure::PairedMeasurement>> perSubject(cohort.size());
    std::vector<std::vector<LandmarkError>> landmarkErrors(cohort.size());
    const std::optional<graph::PortRef> source = landmarkSource(graph::loadPipeline(pipelineFile(o), registries.nodes));
    std::vector<double> seconds(cohort.size());
    std::vector<std::size_t> computed(cohort.size());
    std::mutex log;
    std::size_t done = 0; // subjects finished, under `log`
    Clock::time_point start = Clock::now();
    // Subjects side by side (--parallel) keep both cores busy while one waits in single-threaded Poisson.
    tbb::task_arena lanes(std::max(1, o.parallel));
    lanes.execute([&] {
        tbb::parallel_for(
            std::size_t(0), cohort.size(),
            [&](std::size_t i) {
            const measure::CohortSubject& s = cohort[i];
            Clock::time_point t0 = Clock::now();
            graph::RunResult r = runSubject(s, o, registries);
            seconds[i] = std::chrono::duration<double>(Clock::now() - t0).count();
            perSubject[i] = pairsOf(s.id, r);
            landmarkErrors[i] = landmarkErrorsOf(s.id, r, source);
            computed[i] = r.count(graph::NodeState::Computed);
            std::lock_guard<std::mutex> lock(log);
            // The estimate: the subjects so far took this long each, the rest will too.
            const std::size_t finished = ++done;
            const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
            const double left = elapsed / double(finished) * double(cohort.size() - finished);
            if (!o.quiet)
                std::cerr << fmt::format(
                    "[{}/{}, about {:.0f} s left] {} {} {} seed {}: {} ({} computed, {} cached) {:.1f} s\n", finished,
                    cohort.size(), left, s.id, s.preset, s.pose, s.seed, r.ok ? "ok" : "FAILED: " + r.error,
                    r.count(graph::NodeState::Computed),
                    r.count(graph::NodeState::DiskHit) + r.count(graph::NodeState::MemoryHit), seconds[i]);
            },
            tbb::simple_partitioner());
    });
    for (std::size_t i = 0; i < cohort.size(); ++i) {
        result.description.subjectSeconds[cohort[i].id] = seconds[i];
        result.description.subjectComputed[cohort[i].id] = computed[i];
        result.pairs.insert(result.pairs.end(), perSubject[i].begin(), perSubject[i].end());
        result.landmarkErrors.insert(result.landmarkErrors.end(), landmarkErrors[i].begin(), landmarkErrors[i].end());
    }
    result.description.totalSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    result.description.settings = settingsLine(o);
    result.description.command = rerunCommand(o);
    result.description.note = o.note;
    result.agreement = measure::cohortAgreement(measure::table1Definitions(), result.pairs);
    fs::path report = o.report.empty() ? o.out / "report.md" : o.report;
    measure::writePairsCsv(o.out / "measurements.csv", result.pairs);
    measure::writeAgreementCsv(o.out / "agreement.csv", result.agreement);
    writeLandmarkErrorsCsv(o.out / "landmark_errors.csv", result.landmarkErrors);
    writeText(report, "# Validation: Table 1 on virtual scans against truth (ISO 20685-1)\n\n" +
                          measure::markdownReport(result.agreement, result.pairs, result.description,
                                                  writePlots(result.agreement, o.out, report)) +
                          landmarkSection(result.landmarkErrors, o.pipeline.empty() ? o.landmarks : "--pipeline"));
    return result;
}

int runValidateCommand(const std::vector<std::string>& args, const graph::Registries& registries) {
    CLI::App app{"validate Table 1 on a virtual cohort against truth (ISO 20685-1, Bland-Altman)", "soma validate"};
    ValidateOptions o;
    app.add_option("--subjects", o.subjects, "cohort size (default 30)")->check(CLI::Range(1, 1000));
    app.add_option("--seed", o.seed, "cohort seed: scanner noise and ANSUR draws (default 1)");
    app.add_option("--out", o.out,
                   "folder for measurements.csv, agreement.csv, report.md, ba/*.svg (default results/validate)");
    app.add_option("--report", o.report, "Markdown report path (default OUT/report.md)");
    app.add_option("--landmarks", o.landmarks,
                   "where the scan's landmarks come from: markers-truth (markers named by the true landmarks, the "
                   "default), markers-fit (named by a fitted body template) or fit (the fitted template's landmarks, "
                   "no truth)")
        ->check(CLI::IsMember({"markers-truth", "markers-fit", "fit"}));
    app.add_option("--pipeline", o.pipeline,
                   "per-subject pipeline (default: the --landmarks route's, pipelines/validate_subject*.yaml)")
        ->check(CLI::ExistingFile);
    app.add_option("--cache", o.cache, "cache folder (default $SOMA_CACHE or .soma-cache)");
    const std::vector<std::string> poses = hw::poseNames();
    app.add_option("--poses", o.poses,
                   "postures cycled over the subjects, comma-separated (default standard,arms-relaxed,legs-apart)")
        ->delimiter(',')
        ->check(CLI::IsMember(poses));
    app.add_flag("--quick", o.quick, "coarse scanner (200 rows) and voxels (body 8 mm, remesh 12 mm), for CI");
    app.add_option("--resolution", o.resolution, "scanner rows per head (default 520)")->check(CLI::Range(16, 4096));
    app.add_option("--remesh-voxel", o.remeshVoxel, "remesh.poisson voxel in m (default 0.006)")
        ->check(CLI::Range(0.001, 0.05));
    app.add_option("--threads", o.threads, "evaluator worker threads per subject (default: all cores)")
        ->check(CLI::Range(0, 256));
    app.add_option("--parallel", o.parallel, "subjects run side by side, one thread each (default 1)")
        ->check(CLI::Range(1, 64));
    app.add_flag("--quiet", o.quiet, "no per-subject lines on stderr");
    app.add_option("--set", o.sets, "KEY=VALUE override for every subject's pipeline (as soma run --set)");
    app.add_option("--note", o.note, "text added to the report under its introduction (e.g. what a cold run cost)");
    if (std::optional<int> ended = graph::parseCommandArguments(app, args)) return *ended;
    // std::invalid_argument: a malformed --set
    return graph::exitCodeOf<std::invalid_argument, graph::PipelineError>([&] {
        ValidateRun r = runValidation(o, registries);
        std::cout << fmt::format("{} of {} measurements pass ISO 20685-1, overall MAE {:.2f} mm; report in {}\n",
                                 r.agreement.passing, r.agreement.measurements.size(), r.agreement.overallMaeMm,
                                 (o.report.empty() ? o.out / "report.md" : o.report).generic_string());
        return 0;
    });
}

void registerValidateCommand(graph::Registries& registries) {
    const graph::Registries* r = &registries; // lives as long as the CLI that runs the command
    registries.commands["validate"] = {
        "run a virtual cohort through scan -> pipeline and report ISO 20685-1 agreement (--help)",
        [r](const std::vector<std::string>& args) { return runValidateCommand(args, *r); }};
}

} // namespace soma::nodes
