// segment.body -> measure.trunk_profiles through `soma run`: the outputs land in results/, read
// back, a warm re-run after changing only the slice step recomputes only the measurement, and a
// non-body fails the run with a message naming the node.
#include "tests/nodes/segment/support.h"
#include "tests/graph/run_command.h"

#include "io/mesh_io.h"
#include "nodes/segment/body_segmentation.h"
#include "nodes/values/table_value.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace fs = std::filesystem;
using namespace soma;

namespace {

using SomaRun = test::CommandOutcome;

SomaRun runSoma(const fs::path& dir, const std::string& args) {
    return test::runCommand("cd '" + dir.string() + "' && '" SOMA_BINARY "' " + args);
}

// `soma run ... --json`: the events (stderr, JSON lines) apart from the summary (stdout).
SomaRun runSomaJson(const fs::path& dir, const std::string& args, const std::string& events) {
    SomaRun r = runSoma(dir, args + " --json 2>'" + events + "' >/dev/null; exit $?");
    std::ifstream in(dir / events);
    std::stringstream text;
    text << in.rdbuf();
    r.output += text.str();
    return r;
}

// A node that runs over a second reports progress on the way, with an estimate of the time left:
// at least one report strictly between its start and its end. Returns the slow nodes.
std::size_t expectProgressFromEverySlowNode(const fs::path& events) {
    std::map<std::string, double> seconds;
    std::map<std::string, int> reports;
    std::ifstream in(events);
    for (std::string line; std::getline(in, line);) {
        nlohmann::json e = nlohmann::json::parse(line);
        const std::string node = e.at("node");
        if (e.at("event") == "finished") seconds[node] = e.at("seconds");
        if (e.at("event") == "progress" && e.at("fraction") > 0 && e.at("fraction") < 1 && e.contains("remaining_s"))
            ++reports[node];
    }
    std::size_t slow = 0;
    for (const auto& [node, s] : seconds)
        if (s > 1) {
            ++slow;
            EXPECT_GE(reports[node], 1) << node << " ran " << s << " s without a progress report";
        }
    return slow;
}

fs::path workDir(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / ("soma_segment_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

/// A fresh work dir `name` holding p.yaml: segment.body and measure.trunk_profiles on the shared
/// data file `relative`, read with the acquire.file parameters `extra`; nullopt without the file.
std::optional<fs::path> trunkPipelineOn(const std::string& relative, const std::string& name,
                                        const std::string& extra) {
    const std::string mesh = test::sharedData(relative);
    if (mesh.empty()) return std::nullopt;
    const fs::path dir = workDir(name);
    std::ofstream(dir / "p.yaml")
        << "pipeline: trunk\nnodes:\n"
        << "  mh:    {type: acquire.file, params: {path: '" << mesh << "', " << extra << "}}\n"
        << "  body:  {type: segment.body, in: {mesh: mh.mesh}}\n"
        << "  trunk: {type: measure.trunk_profiles, in: {body: body.segments, frame: body.frame}}\n"
        << "outputs: [trunk.summary, trunk.profile, trunk.plot, body.stick, body.landmarks, body.segments]\n";
    return dir;
}

} // namespace

TEST(TrunkPipeline, MakeHumanRunsColdThenWarmAfterAStepChange) {
    const std::optional<fs::path> made =
        trunkPipelineOn("makehuman/base.obj", "pipeline", "units: dm, up: y, groups: body");
    if (!made) GTEST_SKIP() << "../shared/data/makehuman not found";
    const fs::path dir = *made;
    SomaRun cold = runSoma(dir, "run p.yaml --cache cache");
    ASSERT_EQ(cold.status, 0) << cold.output;
    fs::path results = dir / "results" / "trunk";
    for (const char* f : {"trunk.summary.csv", "trunk.profile.csv", "trunk.plot.svg", "body.stick.ply",
                          "body.landmarks.csv", "body.segments.ply"})
        EXPECT_TRUE(fs::exists(results / f)) << f << "\n" << cold.output;
    nodes::Table summary = nodes::readTableCsv(results / "trunk.summary.csv");
    EXPECT_EQ(summary.rowCount(), 1u);
    EXPECT_EQ(summary.column("waist_girth").unit, "m");
    EXPECT_EQ(summary.numbers("reliable").at(0), 1.0);
    double waist = summary.numbers("waist_girth").at(0), hip = summary.numbers("hip_girth").at(0);
    std::printf("  MakeHuman base: waist %.1f cm, hip %.1f cm (README loops: 75.1, 97.4; loops read above a tape)\n",
                100 * waist, 100 * hip);
    EXPECT_GT(waist, 0.6);
    EXPECT_LT(waist, 0.80);
    EXPECT_GT(hip, 0.85);
    EXPECT_LT(hip, 1.0);
    // The run says what it measured: the summary's cells, as in the file (4 significant digits).
    char waistLine[80];
    std::snprintf(waistLine, sizeof waistLine, "\n  %-26s %.4g m\n", "waist_girth", waist);
    std::size_t at = cold.output.find("trunk.summary:\n");
    ASSERT_NE(at, std::string::npos) << cold.output;
    EXPECT_NE(cold.output.find(waistLine, at), std::string::npos) << waistLine << cold.output;
    EXPECT_NE(cold.output.find("\n  reliable                   1\n", at), std::string::npos) << cold.output;

    SomaRun warm = runSoma(dir, "run p.yaml --cache cache --set trunk.step=10");
    ASSERT_EQ(warm.status, 0) << warm.output;
    EXPECT_NE(warm.output.find("1 computed"), std::string::npos) << warm.output;
}

// The committed pipelines are what a user runs first; `soma graph` loads each (YAML, node types,
// parameters, ports and their types) without computing, and fails on any mismatch. One that
// reads files a user supplies (validate_replay: an exported cohort) may fail on those files only.
TEST(CommittedPipelines, EveryOneLoadsWithItsNodesAndPortsConnected) {
    std::size_t checked = 0;
    for (const auto& entry : fs::directory_iterator(SOMA_PIPELINES)) {
        if (entry.path().extension() != ".yaml") continue;
        SomaRun r = runSoma(fs::temp_directory_path(), "graph '" + entry.path().string() + "'");
        std::istringstream lines(r.output);
        std::size_t errors = 0, missingInputs = 0;
        for (std::string line; std::getline(lines, line);)
            if (line.find("error:") != std::string::npos)
                ++errors, missingInputs += line.find("cannot read file") != std::string::npos;
        EXPECT_TRUE(r.status == 0 || (errors > 0 && errors == missingInputs)) << entry.path() << ":\n" << r.output;
        ++checked;
    }
    EXPECT_GE(checked, 5u); // anthropometry, anthropometry_file, salient_points, validate_replay, validate_subject
}

// pipelines/anthropometry_file.yaml is the default job on a user's scan file. A virtual scan
// written by `soma scan` (binary PLY, metres) and read back must give the summary the default
// job gives on the same scan in memory, number for number (coarse scanner and voxel for time).
TEST(FilePipeline, AScanFileGivesTheDefaultJobsSummaryOfTheSameScan) {
    fs::path dir = workDir("file_pipeline");
    const std::string subject = "--preset female-average --pose standard --seed 3 --resolution 200";
    SomaRun scan = runSoma(dir, "scan " + subject + " --out scan");
    ASSERT_EQ(scan.status, 0) << scan.output;
    SomaRun file =
        runSomaJson(dir,
                    "run '" SOMA_PIPELINES
                    "/anthropometry_file.yaml' --cache cache --set scan=scan/scan.ply units=m up=z voxel=0.008",
                    "file.jsonl");
    ASSERT_EQ(file.status, 0) << file.output;
    SomaRun virt = runSomaJson(dir,
                               "run '" SOMA_PIPELINES
                               "/anthropometry.yaml' --cache cache --set scan.preset=female-average scan.pose=standard "
                               "scan.seed=3 scan.resolution=200 voxel=0.008",
                               "virtual.jsonl");
    ASSERT_EQ(virt.status, 0) << virt.output;
    // remesh at least (2 s in Release; everything is slower under the sanitizers)
    EXPECT_GE(expectProgressFromEverySlowNode(dir / "file.jsonl") +
                  expectProgressFromEverySlowNode(dir / "virtual.jsonl"),
              1u);
    nodes::Table a = nodes::readTableCsv(dir / "results" / "anthropometry_file" / "trunk.summary.csv");
    nodes::Table b = nodes::readTableCsv(dir / "results" / "anthropometry" / "trunk.summary.csv");
    EXPECT_EQ(a.numbers("reliable").at(0), 1.0) << a.text("issues").at(0);
    for (const char* column : {"waist_girth", "hip_girth", "trunk_volume", "body_volume", "stature"}) {
        EXPECT_EQ(a.numbers(column).at(0), b.numbers(column).at(0)) << column;
        EXPECT_GT(a.numbers(column).at(0), 0) << column;
    }
    fs::remove_all(dir);
}

TEST(TrunkPipeline, ArmadilloFailsTheRunOrIsFlaggedUnreliable) {
    const std::optional<fs::path> made = trunkPipelineOn("armadillo/armadillo.obj", "sphere", "units: m, up: y");
    if (!made) GTEST_SKIP() << "../shared/data/armadillo not found";
    const fs::path dir = *made;
    SomaRun r = runSoma(dir, "run p.yaml --cache cache");
    // The armadillo is either refused as a body (by extent or by segment.body), or measured with
    // the summary flagged unreliable.
    if (r.status == 0) {
        nodes::Table summary = nodes::readTableCsv(dir / "results" / "trunk" / "trunk.summary.csv");
        EXPECT_EQ(summary.numbers("reliable").at(0), 0.0) << summary.text("issues").at(0);
    } else {
        EXPECT_EQ(r.status, 1) << r.output;
        EXPECT_NE(r.output.find("node '"), std::string::npos) << r.output;
    }
    std::printf("  armadillo: rc %d: %s\n", r.status, r.output.substr(0, 300).c_str());
}

// On a remeshed scan the Poisson fill can fuse the thighs where the scanner saw no gap, and a
// geodesic front from one leg's root then ran down the other's inner thigh (validation subject
// s02, female-average arms-relaxed seed 1002: a third of the left thigh's section labelled right
// leg, its mid-thigh girth 90 mm too large). The body is symmetric about x = 0 (hw's left leg at
// x < 0), so between the knees and the crotch a leg vertex more than 2 cm from the midline
// belongs to that side's leg; at most 0.5% may not (measured: 0 after segment.body 3).
// The crotch landmark on the same scan: it lies in the scanner's hole between the legs, and is
// put at the top of that hole, within 2 cm above the source's crotch (segment.body 4: 30 mm
// above, the level where the legs have joined; 9: 13 mm).
TEST(TrunkPipeline, ScannedThighsKeepTheirSideWhereTheRemeshFusesThem) {
    fs::path dir = workDir("thighs");
    std::ofstream(dir / "p.yaml")
        << "pipeline: thighs\nnodes:\n"
        << "  scan:   {type: acquire.virtual, params: {preset: female-average, pose: arms-relaxed, seed: 1002, "
           "resolution: 520, voxel: 0.004}}\n"
        << "  clean:  {type: clean.scan, in: {mesh: scan.mesh}}\n"
        << "  remesh: {type: remesh.poisson, in: {mesh: clean.mesh}, params: {voxel: 0.006}}\n"
        << "  body:   {type: segment.body, in: {mesh: remesh.mesh, floor: clean.report}}\n"
        << "outputs: [body.segments, body.landmarks, scan.landmarks]\n";
    SomaRun run = runSoma(dir, "run p.yaml --cache cache --quiet");
    ASSERT_EQ(run.status, 0) << run.output;
    io::Mesh body = io::readMesh((dir / "results/thighs/body.segments.ply").string());
    ASSERT_EQ(body.labels.size(), body.vertexCount());
    auto crotchHeight = [&](const char* file) { // landmark CSV rows: name,x,y,z,source
        std::ifstream landmarks(dir / "results/thighs" / file);
        for (std::string line; std::getline(landmarks, line);)
            if (line.rfind("crotch,", 0) == 0) return std::stod(line.substr(line.rfind(',', line.rfind(',') - 1) + 1));
        return 0.0;
    };
    const double crotch = crotchHeight("body.landmarks.csv"), truthCrotch = crotchHeight("scan.landmarks.csv");
    ASSERT_GT(crotch, 0.5);
    ASSERT_GT(truthCrotch, 0.5);
    std::printf("  crotch %.1f mm from the source's\n", 1e3 * (crotch - truthCrotch));
    EXPECT_GT(crotch, truthCrotch - 0.01);
    EXPECT_LT(crotch, truthCrotch + 0.02);
    std::size_t legs = 0, wrongSide = 0;
    for (std::size_t i = 0; i < body.vertexCount(); ++i) {
        const io::Vec3f& p = body.positions[i];
        bool leg = body.labels[i] == segment::kLegLeft || body.labels[i] == segment::kLegRight;
        if (!leg || p[2] < 0.55 || p[2] > crotch - 0.05 || std::abs(p[0]) < 0.02) continue;
        ++legs;
        wrongSide += (p[0] < 0) != (body.labels[i] == segment::kLegLeft);
    }
    ASSERT_GT(legs, 1000u);
    std::printf("  %zu thigh vertices, %zu labelled as the other leg\n", legs, wrongSide);
    EXPECT_LE(double(wrongSide) / double(legs), 0.005);
    fs::remove_all(dir);
}

// The trunk measured on a virtual scan against the same tool on its source mesh (the robustness
// criterion of docs/studies/trunk_robustness.md; subjects of pipelines/trunk_robustness.yaml with their
// seeds in scripts/trunk_robustness.py). ISO 20685-1 allowances: 5 mm for a length, 9 mm for a
// large girth; 1% for a volume.
static void expectScannedTrunkMatchesItsSource(const char* name, const std::string& subject) {
    if (test::sharedData("makehuman/base.obj").empty()) GTEST_SKIP() << "../shared/data/makehuman not found";
    fs::path dir = workDir(name);
    SomaRun run =
        runSoma(dir, std::string("run '") + SOMA_PIPELINES + "/trunk_robustness.yaml' --cache cache --quiet " +
                         subject + " --set scan.data_dir='" SOMA_SHARED_DATA "'");
    ASSERT_EQ(run.status, 0) << run.output;
    auto summary = [&](const char* file) {
        std::ifstream in(dir / "results/trunk_robustness" / file);
        std::string header, row;
        std::getline(in, header), std::getline(in, row);
        std::map<std::string, double> values;
        std::stringstream h(header), r(row);
        for (std::string name, cell; std::getline(h, name, ',') && std::getline(r, cell, ',');)
            if (!cell.empty() && cell.front() != '"') values[name] = std::stod(cell);
        return values;
    };
    auto scan = summary("trunk.summary.csv"), source = summary("source.summary.csv");
    ASSERT_TRUE(scan.count("trunk_height [m]") && source.count("trunk_height [m]")) << run.output;
    const double height = scan["trunk_height [m]"] - source["trunk_height [m]"];
    const double volume = scan["trunk_volume [m^3]"] / source["trunk_volume [m^3]"] - 1;
    const double hip = scan["hip_girth [m]"] - source["hip_girth [m]"],
                 waist = scan["waist_girth [m]"] - source["waist_girth [m]"];
    std::printf("  %s, scan - source: trunk height %+.1f mm, trunk volume %+.2f%%, waist %+.1f mm, hip %+.1f mm\n",
                name, 1e3 * height, 100 * volume, 1e3 * waist, 1e3 * hip);
    EXPECT_LT(std::abs(height), 0.005);
    EXPECT_LT(std::abs(volume), 0.01);
    EXPECT_LT(std::abs(waist), 0.009);
    EXPECT_LT(std::abs(hip), 0.009);
    fs::remove_all(dir);
}

// MakeHuman's average male at rest, where the scan's remesh bridges the gluteal cleft. With
// segment.body 14 the legs joined 30 mm lower on the scan: trunk height +30.1 mm, trunk volume
// +7.1%, hip girth +25.0 mm.
TEST(TrunkPipeline, ScannedTrunkMatchesItsSourceWithinTheAllowances) {
    expectScannedTrunkMatchesItsSource("robustness", "--set gender=1 --set pose=rest --set seed=112");
}

// The default job's built-in body with the closing remesh (remesh.vdb) instead of Poisson: its
// plugs close the scanner's holes (armpits, crotch, crown, soles) and leave the gaps between arm
// and trunk and between the thighs open, so the trunk agrees with its source within the same
// allowances (measured with remesh.vdb 7: trunk height -3.9 mm, volume +0.02%, waist +2.5 mm,
// hip +2.1 mm; version 6: -3.5 mm, +0.68%, +5.8 mm, +1.8 mm).
TEST(TrunkPipeline, TheClosingRemeshGivesTheBuiltInBodysTrunkWithinTheAllowances) {
    expectScannedTrunkMatchesItsSource("robustness_vdb",
                                       "--set scan.subject=builtin --set pose=standard --set remesh.type=remesh.vdb");
}

// MakeHuman's average female with her thighs touching: the scan's remesh joins them lower than
// the source does. With segment.body 41 the leg centres stayed where the loops merged, 12 mm
// more medial on the scan, and the legs joined 11 mm high there: trunk height -8.9 mm, trunk
// volume -1.73% (segment.body 44: the centres spread over the shared loop).
TEST(TrunkPipeline, ScannedTouchingThighsJoinWhereTheSourcesDo) {
    expectScannedTrunkMatchesItsSource("robustness_legs", "--set gender=0 --set pose=legs-touching --set seed=107");
}
