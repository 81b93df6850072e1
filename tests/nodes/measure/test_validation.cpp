// soma validate: the ISO 20685-1 verdict and agreement statistics against hand computations,
// the harness end to end on cheap pipelines (truth as the scan; a coarser mesh as the scan),
// and bad input (missing, off-body and merged markers; unknown names in a landmark file):
// each affected measurement is missing with a reason, the others are still produced.
#include "hw/subjects/body.h"
#include "nodes/landmarks/landmark_sets.h"
#include "nodes/measure/validate_command.h"
#include "nodes/measure/validation.h"
#include "nodes/register.h"
#include "nodes/values/landmarks_value.h"
#include "graph/cache.h"
#include "graph/evaluator.h"
#include "graph/pipeline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

using namespace soma;
namespace fs = std::filesystem;

namespace {

measure::Definition definition(const std::string& id, double allowableM) {
    measure::Definition d;
    d.id = id, d.table1 = id, d.allowableError = allowableM;
    return d;
}

std::vector<measure::PairedMeasurement> pairsWithDifferences(const std::string& id,
                                                             const std::vector<double>& differences) {
    std::vector<measure::PairedMeasurement> pairs;
    for (std::size_t i = 0; i < differences.size(); ++i)
        pairs.push_back(
            {"s" + std::to_string(i), id, 500.0 + 10 * double(i), 500.0 + 10 * double(i) + differences[i], {}, {}, {}});
    return pairs;
}

} // namespace

TEST(IsoVerdict, IntervalMustLieWithinTheAllowableErrorBoundsIncluded) {
    EXPECT_TRUE(measure::withinAllowableError(-1.0, 2.0, 4.0));
    EXPECT_TRUE(measure::withinAllowableError(-4.0, 4.0, 4.0)); // the bounds belong to the interval
    EXPECT_FALSE(measure::withinAllowableError(-1.0, 4.01, 4.0));
    EXPECT_FALSE(measure::withinAllowableError(-9.5, -5.0, 9.0));
    EXPECT_FALSE(measure::withinAllowableError(-6.0, 6.0, 5.0)); // mean 0 but too wide an interval
}

TEST(ValidationAgreement, StatisticsMatchAHandComputation) {
    // Differences 1, 2, 3, 4 mm: mean 2.5, SD sqrt(5/3) = 1.290994, MAE 2.5; t(0.975, 3) = 3.182446
    // (tables), so the 95% interval is 2.5 -+ 3.182446 x 1.290994 / 2 = [0.445739, 4.554261].
    std::vector<measure::PairedMeasurement> pairs = pairsWithDifferences("m", {1, 2, 3, 4});
    measure::MeasurementAgreement a = measure::agreementOf(definition("m", 0.005), pairs);
    EXPECT_EQ(a.n, 4u);
    EXPECT_NEAR(a.meanDifferenceMm, 2.5, 1e-12);
    EXPECT_NEAR(a.sdMm, 1.290994, 1e-6);
    EXPECT_NEAR(a.maeMm, 2.5, 1e-12);
    EXPECT_NEAR(a.ciLowerMm, 0.445739, 1e-5);
    EXPECT_NEAR(a.ciUpperMm, 4.554261, 1e-5);
    EXPECT_EQ(a.verdict, "pass");                                                   // within +-5 mm
    EXPECT_EQ(measure::agreementOf(definition("m", 0.004), pairs).verdict, "fail"); // 4.55 > 4 mm
}

TEST(ValidationAgreement, MissingCellsAreCountedByReasonNotDropped) {
    std::vector<measure::PairedMeasurement> pairs = pairsWithDifferences("m", {-1, 1, -2});
    pairs.push_back({"s3", "m", 510, NAN, "scan: landmark 'crotch' not provided", {}, {}});
    pairs.push_back({"s4", "m", 510, NAN, "scan: landmark 'crotch' not provided", {}, {}});
    pairs.push_back({"s5", "m", NAN, NAN, "pipeline failed: remesh: no points", {}, {}});
    pairs.push_back({"s0", "other", 1, 2, {}, {}, {}});
    measure::CohortAgreement c = measure::cohortAgreement({definition("m", 0.004), definition("never", 0.004)}, pairs);
    const measure::MeasurementAgreement& m = c.measurements[0];
    EXPECT_EQ(m.n, 3u);
    EXPECT_EQ(m.missingCount(), 3u);
    EXPECT_EQ(m.missing.at("scan: landmark 'crotch' not provided"), 2u);
    EXPECT_EQ(m.missing.at("pipeline failed: remesh: no points"), 1u);
    EXPECT_NEAR(m.maeMm, 4.0 / 3, 1e-12);
    EXPECT_EQ(c.measurements[1].verdict, "n/a (never measured)");
    EXPECT_NEAR(c.overallMaeMm, 4.0 / 3, 1e-12); // pooled over measured pairs of the listed measurements
    EXPECT_EQ(c.undecided, 1u);
}

TEST(ValidationCohort, CoversBothSexesThinToObeseSeveralPosturesAndDistinctSeeds) {
    std::vector<measure::CohortSubject> cohort = measure::validationCohort(30, 1);
    ASSERT_EQ(cohort.size(), 30u);
    std::set<std::string> presets, poses;
    std::set<std::uint64_t> seeds;
    for (const measure::CohortSubject& s : cohort) presets.insert(s.preset), poses.insert(s.pose), seeds.insert(s.seed);
    for (const char* p : {"female-thin", "female-obese", "male-athletic", "male-obese", "ansur-female", "ansur-male"})
        EXPECT_TRUE(presets.count(p)) << p;
    EXPECT_GE(poses.size(), 3u);
    EXPECT_EQ(seeds.size(), 30u);
    EXPECT_NE(measure::validationCohort(1, 2)[0].seed, cohort[0].seed);
}

TEST(ValidationCohort, CyclesTheGivenPosturesWithTheSameBodiesAndSeeds) {
    const std::vector<std::string> poses{"arms-touching", "hands-joined", "legs-touching"};
    std::vector<measure::CohortSubject> standard = measure::validationCohort(7, 1),
                                        other = measure::validationCohort(7, 1, poses);
    ASSERT_EQ(other.size(), 7u);
    for (std::size_t i = 0; i < other.size(); ++i) {
        EXPECT_EQ(other[i].pose, poses[i % 3]) << i;
        EXPECT_EQ(other[i].preset, standard[i].preset) << i;
        EXPECT_EQ(other[i].seed, standard[i].seed) << i;
    }
}

// ---- the harness end to end ------------------------------------------------------------------

namespace {

const graph::Registries& registries() {
    static const graph::Registries r = [] {
        graph::Registries out;
        nodes::registerAll(out);
        return out;
    }();
    return r;
}

nodes::ValidateOptions cheapRun(const std::string& pipeline, const std::string& name) {
    nodes::ValidateOptions o;
    o.subjects = 3, o.seed = 5, o.quick = true, o.resolution = 32, o.quiet = true;
    o.pipeline = fs::path(SOMA_LANDMARK_TEST_DIR) / pipeline;
    o.out = fs::temp_directory_path() / ("soma_validate_" + name);
    fs::remove_all(o.out);
    o.cache = o.out / "cache";
    return o;
}

std::vector<std::string> csvFields(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
        if (c == '"')
            quoted = !quoted;
        else if (c == ',' && !quoted)
            out.push_back(cell), cell.clear();
        else
            cell += c;
    }
    out.push_back(cell);
    return out;
}

/// measurement -> rows of a CSV the harness wrote (header skipped), keyed by the given column.
std::map<std::string, std::vector<std::vector<std::string>>> csvRows(const fs::path& file, std::size_t keyColumn) {
    std::ifstream in(file);
    std::map<std::string, std::vector<std::vector<std::string>>> rows;
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        std::vector<std::string> f = csvFields(line);
        rows[f.at(keyColumn)].push_back(f);
    }
    return rows;
}

} // namespace

TEST(ValidationHarness, ScanThatIsTheTruthAgreesExactly) {
    nodes::ValidateOptions o = cheapRun("validate_self.yaml", "self");
    nodes::ValidateRun run = nodes::runValidation(o, registries());
    ASSERT_EQ(run.pairs.size(), 3 * measure::table1Definitions().size());
    std::size_t measured = 0;
    for (const measure::PairedMeasurement& p : run.pairs) {
        if (!p.measured()) {
            // Only the landmarks the built-in body lacks may be missing, and then on the truth side too.
            EXPECT_EQ(p.missingReason.rfind("truth: landmark '", 0), 0u) << p.id << ": " << p.missingReason;
            continue;
        }
        ++measured;
        EXPECT_EQ(p.scanMm, p.truthMm) << p.subject << " " << p.id;
        // A built-in body's own source surface is a plausible adult's (measure.standard's checks).
        EXPECT_EQ(p.truthQc.find("implausible"), std::string::npos) << p.subject << " " << p.id << ": " << p.truthQc;
    }
    EXPECT_EQ(measured, 3 * measure::table1Definitions().size()); // the built-in body has every landmark Table 1 uses
    EXPECT_EQ(run.agreement.passing, measure::table1Definitions().size());
    EXPECT_EQ(run.agreement.overallMaeMm, 0.0);
    EXPECT_TRUE(fs::exists(o.out / "report.md"));
    // The true landmarks are the markers: every landmark error is 0, from a marker, in the CSV too.
    ASSERT_FALSE(run.landmarkErrors.empty());
    for (const nodes::LandmarkError& e : run.landmarkErrors) {
        EXPECT_EQ(e.errorMm, 0.0) << e.subject << " " << e.landmark;
        EXPECT_EQ(e.source, "marker") << e.subject << " " << e.landmark;
    }
    auto rows = csvRows(o.out / "landmark_errors.csv", 1);
    EXPECT_EQ(rows.at("acromion_r").size(), 3u);
    EXPECT_EQ(rows.at("acromion_r").at(0).at(3), "0.00");
}

// --landmarks fit: no truth places or names a landmark; on the template's own family (the virtual
// cohort) the fitted landmarks lie within millimetres of the truth. Measured on the quick scan:
// median 2.3 mm.
TEST(ValidationHarness, FitRouteTakesEveryLandmarkFromTheFittedTemplate) {
    nodes::ValidateOptions o = cheapRun("", "fit");
    o.pipeline.clear(), o.landmarks = "fit", o.subjects = 1, o.resolution = 0;
    nodes::ValidateRun run = nodes::runValidation(o, registries());
    std::vector<double> errors;
    for (const nodes::LandmarkError& e : run.landmarkErrors) {
        EXPECT_EQ(e.source, "fitted") << e.landmark;
        errors.push_back(e.errorMm);
    }
    ASSERT_GT(errors.size(), 20u);
    std::sort(errors.begin(), errors.end());
    EXPECT_LT(errors[errors.size() / 2], 6);
    for (const measure::PairedMeasurement& p : run.pairs) EXPECT_TRUE(p.measured()) << p.id << ": " << p.missingReason;
}

TEST(ValidationHarness, ReportedStatisticsMatchAnIndependentComputationFromItsCsv) {
    nodes::ValidateOptions o = cheapRun("validate_coarse.yaml", "coarse");
    nodes::ValidateRun run = nodes::runValidation(o, registries());
    auto cells = csvRows(o.out / "measurements.csv", 1);
    auto summary = csvRows(o.out / "agreement.csv", 0);
    std::size_t checked = 0;
    for (const measure::Definition& d : measure::table1Definitions()) {
        std::vector<double> diffs;
        for (const auto& row : cells[d.id])
            if (row.at(5) == "measured") diffs.push_back(std::stod(row.at(3)) - std::stod(row.at(2)));
        const std::vector<std::string>& s = summary.at(d.id).at(0);
        EXPECT_EQ(std::stoul(s.at(1)), diffs.size()) << d.id;
        EXPECT_EQ(std::stoul(s.at(2)), cells[d.id].size() - diffs.size()) << d.id;
        if (diffs.size() < 3) continue;
        double mean = 0, mae = 0, ss = 0;
        for (double x : diffs) mean += x / double(diffs.size()), mae += std::abs(x) / double(diffs.size());
        for (double x : diffs) ss += (x - mean) * (x - mean);
        double sd = std::sqrt(ss / double(diffs.size() - 1)), half = 4.302653 * sd / std::sqrt(3.0); // t(0.975, 2)
        EXPECT_NEAR(std::stod(s.at(3)), mean, 1e-5) << d.id;
        EXPECT_NEAR(std::stod(s.at(4)), sd, 1e-5) << d.id;
        EXPECT_NEAR(std::stod(s.at(5)), mae, 1e-5) << d.id;
        EXPECT_NEAR(std::stod(s.at(6)), mean - half, 1e-4) << d.id;
        EXPECT_NEAR(std::stod(s.at(7)), mean + half, 1e-4) << d.id;
        bool pass = mean - half >= -d.allowableError * 1e3 && mean + half <= d.allowableError * 1e3;
        EXPECT_EQ(s.at(9), pass ? "pass" : "fail") << d.id;
        ++checked;
    }
    EXPECT_GE(checked, 20u);
    EXPECT_GT(run.agreement.overallMaeMm, 0.0); // a coarser mesh does differ
    EXPECT_TRUE(fs::exists(o.out / "ba" / "waist_girth.svg"));
}

// ---- bad input: the affected measurements are missing with a reason, the others stay ---------

namespace {

struct TruthSubject {
    hw::Subject subject;
    std::map<std::string, measure::Point> landmarks;
    std::map<std::string, double> values; ///< every Table 1 measurement with the true landmarks (m)
};

const TruthSubject& truthSubject() {
    static const TruthSubject t = [] {
        TruthSubject out{
            hw::makeBodySubject(hw::bodyPreset("male-average"), hw::posePreset("standard"), {0.008, 3}), {}, {}};
        for (const hw::Landmark& l : out.subject.landmarks)
            out.landmarks[l.name] = {l.position[0], l.position[1], l.position[2]};
        measure::BodyFrame f = measure::bodyFrame(out.landmarks);
        for (const measure::Definition& d : measure::table1Definitions())
            out.values[d.id] = measure::measure(d, out.subject.mesh, out.landmarks, f).value;
        return out;
    }();
    return t;
}

/// Measures Table 1 with `landmarks`; for each measurement: the value, or NaN and the reason.
std::map<std::string, measure::Result> measureAll(const std::map<std::string, measure::Point>& landmarks) {
    std::map<std::string, measure::Result> out;
    measure::BodyFrame f = measure::bodyFrame(landmarks);
    for (const measure::Definition& d : measure::table1Definitions())
        out[d.id] = measure::measure(d, truthSubject().subject.mesh, landmarks, f);
    return out;
}

bool uses(const measure::Definition& d, const std::string& landmark) {
    for (const std::string& n : {d.at.a, d.at.b, d.to.a, d.to.b, d.line[0], d.line[1]})
        if (n == landmark) return true;
    return false;
}

/// Names markers placed at the given positions against the true landmarks, as the pipeline does.
std::map<std::string, measure::Point> named(const std::vector<std::array<double, 3>>& markers,
                                            const std::vector<bool>& merged = {}) {
    std::vector<landmarks::NamedPosition> expected;
    for (const auto& [name, p] : truthSubject().landmarks) expected.push_back({name, p});
    landmarks::Labelling l = landmarks::labelMarkers(markers, expected, {}, merged);
    std::map<std::string, measure::Point> out;
    for (const landmarks::LabelledMarker& m : l.assigned) out[m.name] = markers[m.marker];
    return out;
}

/// Every measurement that needs `landmark` is missing naming it; every other equals the truth.
void expectOnlyAffectedMissing(const std::map<std::string, measure::Result>& got, const std::string& landmark) {
    std::size_t affected = 0;
    for (const measure::Definition& d : measure::table1Definitions()) {
        double truth = truthSubject().values.at(d.id);
        const measure::Result& r = got.at(d.id);
        if (std::isnan(truth)) continue; // the built-in body lacks its landmarks
        if (uses(d, landmark)) {
            ++affected;
            EXPECT_TRUE(std::isnan(r.value)) << d.id;
            EXPECT_NE(r.missingReason.find("'" + landmark + "'"), std::string::npos) << d.id << ": " << r.missingReason;
        } else {
            EXPECT_NEAR(r.value, truth, 1e-9) << d.id;
        }
    }
    EXPECT_GE(affected, 1u) << landmark;
}

std::vector<std::array<double, 3>> trueMarkers(const std::string& except = {}) {
    std::vector<std::array<double, 3>> out;
    for (const auto& [name, p] : truthSubject().landmarks)
        if (name != except) out.push_back(p);
    return out;
}

} // namespace

TEST(ValidationBadInput, MissingMarkerLosesOnlyTheMeasurementsThatNeedIt) {
    expectOnlyAffectedMissing(measureAll(named(trueMarkers("knee_r"))), "knee_r");
}

TEST(ValidationBadInput, MarkerOffTheBodyStaysUnnamedAndOnlyItsMeasurementsAreMissing) {
    std::vector<std::array<double, 3>> markers = trueMarkers("navel");
    measure::Point navel = truthSubject().landmarks.at("navel");
    markers.push_back({navel[0], navel[1] + 0.30, navel[2]}); // a dot on the scanner's wall, 30 cm in front
    expectOnlyAffectedMissing(measureAll(named(markers)), "navel");
}

TEST(ValidationBadInput, MergedMarkersAreNotTrustedAndOnlyTheirMeasurementsAreMissing) {
    // Two dots that touched: one blob midway, flagged merged by the detector.
    std::vector<std::array<double, 3>> markers = trueMarkers("wrist_r");
    std::vector<bool> merged(markers.size(), false);
    measure::Point w = truthSubject().landmarks.at("wrist_r");
    markers.push_back({w[0], w[1] + 0.006, w[2]}), merged.push_back(true);
    std::vector<landmarks::NamedPosition> expected;
    for (const auto& [name, p] : truthSubject().landmarks) expected.push_back({name, p});
    landmarks::Labelling l = landmarks::labelMarkers(markers, expected, {}, merged);
    EXPECT_EQ(l.merged, std::vector<std::string>{"wrist_r"});
    expectOnlyAffectedMissing(measureAll(named(markers, merged)), "wrist_r");
}

TEST(ValidationBadInput, UnknownNameInALandmarkFileLosesOnlyThatLandmarksMeasurements) {
    // "nipple_right" is not a landmark name: kept with a warning, so the chest measurements lack nipple_r.
    fs::path file = fs::temp_directory_path() / "soma_validate_landmarks.csv";
    {
        std::ofstream out(file);
        out << "name,x [mm],y [mm],z [mm]\n" << std::setprecision(12);
        for (const auto& [name, p] : truthSubject().landmarks)
            out << (name == "nipple_r" ? "nipple_right" : name) << "," << p[0] * 1e3 << "," << p[1] * 1e3 << ","
                << p[2] * 1e3 << "\n";
    }
    landmarks::LandmarkFile f = landmarks::readLandmarkFile(file.string(), "mm");
    ASSERT_EQ(f.warnings.size(), 1u);
    EXPECT_NE(f.warnings[0].find("unknown landmark 'nipple_right' (did you mean 'nipple_r'?)"), std::string::npos)
        << f.warnings[0];
    std::map<std::string, measure::Point> lm;
    for (const landmarks::NamedPosition& p : f.points) lm[p.name] = p.position;
    std::map<std::string, measure::Result> got = measureAll(lm);
    for (const measure::Definition& d : measure::table1Definitions()) {
        double truth = truthSubject().values.at(d.id);
        if (std::isnan(truth)) continue;
        if (uses(d, "nipple_r"))
            EXPECT_NE(got.at(d.id).missingReason.find("'nipple_r'"), std::string::npos) << d.id;
        else
            EXPECT_NEAR(got.at(d.id).value, truth, 1e-9) << d.id;
    }
}

TEST(ValidationBadInput, LandmarksInTheWrongUnitsAreRefusedNamingTheFile) {
    fs::path file = fs::temp_directory_path() / "soma_validate_units.csv";
    {
        std::ofstream out(file);
        out << "name,x,y,z\n";
        for (const auto& [name, p] : truthSubject().landmarks)
            out << name << "," << p[0] * 1e3 << "," << p[1] * 1e3 << "," << p[2] * 1e3 << "\n";
    }
    try {
        landmarks::readLandmarkFile(file.string(), "cm"); // millimetres declared as centimetres: a 17 m body
        FAIL() << "accepted";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("wrong units?"), std::string::npos) << e.what();
    }
}

TEST(ValidationBadInput, LandmarksNoMarkerGivesComeFromTheAutomaticOnes) {
    std::vector<landmarks::NamedPosition> automatic = {
        {"crotch", {0, 0, 0.8}}, {"head_top", {0, 0, 1.75}}, {"neck_base", {0, 0, 1.5}}};
    std::vector<landmarks::NamedPosition> s =
        landmarks::automaticStandIns({"vertex", "crotch", "cervicale"}, automatic);
    ASSERT_EQ(s.size(), 2u); // no automatic cervicale: stays missing
    EXPECT_EQ(s[0].name, "vertex");
    EXPECT_EQ(s[0].position[2], 1.75);
    EXPECT_EQ(s[1].name, "crotch");
    EXPECT_EQ(s[1].position[2], 0.8);
}

// landmarks.label's stand-ins come in order: a marker, then segment.body's automatic landmark, then
// the fitted template's, which keeps its source ("fitted") so that measure.standard can say so.
TEST(ValidationBadInput, NamesNoMarkerGivesComeFromTheAutomaticOnesThenTheFittedTemplate) {
    const fs::path dir = fs::temp_directory_path() / "soma_label_fitted";
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto write = [&](const char* name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    };
    const std::string header = "name,x [m],y [m],z [m]\n";
    const std::string markers = write("markers.csv", header + "marker_001,0,0,1.701\n");
    const std::string expected =
        write("expected.csv", header + "vertex,0,0,1.7\ncrotch,0,0,0.8\nacromion_r,0.18,0,1.35\n");
    const std::string automatic = write("automatic.csv", header + "crotch,0,0,0.79\n");
    const std::string fitted =
        write("fitted.csv", "name,x [m],y [m],z [m],source\ncrotch,0,0,0.81,fitted\nacromion_r,0.185,0,1.36,fitted\n");
    const std::string yaml = "pipeline: p\nnodes:\n"
                             "  m: {type: landmarks.file, params: {path: '" +
                             markers +
                             "', units: m}}\n"
                             "  e: {type: landmarks.file, params: {path: '" +
                             expected +
                             "', units: m}}\n"
                             "  a: {type: landmarks.file, params: {path: '" +
                             automatic +
                             "', units: m}}\n"
                             "  f: {type: landmarks.file, params: {path: '" +
                             fitted +
                             "', units: m}}\n"
                             "  named: {type: landmarks.label, in: {markers: m.landmarks, expected: e.landmarks, "
                             "automatic: a.landmarks, fitted: f.landmarks}}\n"
                             "outputs: [named.landmarks, named.report]\n";
    graph::Pipeline p = graph::parsePipeline(yaml, "p.yaml", dir, registries().nodes);
    graph::DiskCache disk(dir / "cache");
    graph::MemoryCache memory(1 << 20);
    graph::FileHashes files;
    graph::Evaluator evaluator(p, registries().values, &disk, &memory, files);
    graph::RunResult r = evaluator.run({});
    ASSERT_TRUE(r.ok) << r.error;
    const auto named = graph::valueAs<nodes::LandmarksValue>(r.values.at("named.landmarks"));
    ASSERT_NE(named->find("vertex"), nullptr);
    EXPECT_EQ(named->find("vertex")->source, nodes::LandmarkSource::Marker);
    ASSERT_NE(named->find("crotch"), nullptr);
    EXPECT_EQ(named->find("crotch")->source, nodes::LandmarkSource::Automatic);
    EXPECT_EQ(named->find("crotch")->position[2], 0.79);
    ASSERT_NE(named->find("acromion_r"), nullptr);
    EXPECT_EQ(named->find("acromion_r")->source, nodes::LandmarkSource::Fitted);
    EXPECT_EQ(named->find("acromion_r")->position[0], 0.185);
}
