// segment.body -> measure.trunk_profiles through `soma run`: the outputs land in results/, read
// back, a warm re-run after changing only the slice step recomputes only the measurement, and a
// non-body fails the run with a message naming the node.
#include "support.h"

#include "nodes/values/table_value.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace soma;

namespace {

struct SomaRun {
    int rc;
    std::string output;
};

SomaRun runSoma(const fs::path& dir, const std::string& args) {
    std::string command = "cd '" + dir.string() + "' && '" SOMA_BINARY "' " + args + " 2>&1";
    SomaRun r{0, {}};
    FILE* pipe = popen(command.c_str(), "r");
    char buffer[4096];
    while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) r.output.append(buffer, n);
    int status = pclose(pipe);
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

fs::path workDir(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / ("soma_segment_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void writePipeline(const fs::path& dir, const std::string& mesh, const std::string& extra) {
    std::ofstream(dir / "p.yaml") << "pipeline: trunk\nnodes:\n"
                                  << "  mh:    {type: acquire.file, params: {path: '" << mesh << "', " << extra << "}}\n"
                                  << "  body:  {type: segment.body, in: {mesh: mh.mesh}}\n"
                                  << "  trunk: {type: measure.trunk_profiles, in: {body: body.segments, frame: body.frame}}\n"
                                  << "outputs: [trunk.summary, trunk.profile, trunk.plot, body.stick, body.landmarks, body.segments]\n";
}

} // namespace

TEST(TrunkPipeline, MakeHumanRunsColdThenWarmAfterAStepChange) {
    std::string mesh = test::sharedData("makehuman/base.obj");
    if (mesh.empty()) GTEST_SKIP() << "../shared/data/makehuman not found";
    fs::path dir = workDir("pipeline");
    writePipeline(dir, mesh, "units: dm, up: y, groups: body");
    SomaRun cold = runSoma(dir, "run p.yaml --cache cache");
    ASSERT_EQ(cold.rc, 0) << cold.output;
    fs::path results = dir / "results" / "trunk";
    for (const char* f : {"trunk.summary.csv", "trunk.profile.csv", "trunk.plot.svg", "body.stick.ply", "body.landmarks.csv", "body.segments.ply"})
        EXPECT_TRUE(fs::exists(results / f)) << f << "\n" << cold.output;
    nodes::Table summary = nodes::readTableCsv(results / "trunk.summary.csv");
    EXPECT_EQ(summary.rowCount(), 1u);
    EXPECT_EQ(summary.column("waist_girth").unit, "m");
    EXPECT_EQ(summary.numbers("reliable").at(0), 1.0);
    double waist = summary.numbers("waist_girth").at(0), hip = summary.numbers("hip_girth").at(0);
    std::printf("  MakeHuman base: waist %.1f cm, hip %.1f cm (README loops: 75.1, 97.4; loops read above a tape)\n", 100 * waist, 100 * hip);
    EXPECT_GT(waist, 0.6);
    EXPECT_LT(waist, 0.80);
    EXPECT_GT(hip, 0.85);
    EXPECT_LT(hip, 1.0);

    SomaRun warm = runSoma(dir, "run p.yaml --cache cache --set trunk.step=10");
    ASSERT_EQ(warm.rc, 0) << warm.output;
    EXPECT_NE(warm.output.find("1 computed"), std::string::npos) << warm.output;
}

TEST(TrunkPipeline, ArmadilloFailsTheRunOrIsFlaggedUnreliable) {
    std::string mesh = test::sharedData("armadillo/armadillo.obj");
    if (mesh.empty()) GTEST_SKIP() << "../shared/data/armadillo not found";
    fs::path dir = workDir("sphere");
    writePipeline(dir, mesh, "units: m, up: y");
    SomaRun r = runSoma(dir, "run p.yaml --cache cache");
    // The armadillo is either refused as a body (by extent or by segment.body), or measured with
    // the summary flagged unreliable.
    if (r.rc == 0) {
        nodes::Table summary = nodes::readTableCsv(dir / "results" / "trunk" / "trunk.summary.csv");
        EXPECT_EQ(summary.numbers("reliable").at(0), 0.0) << summary.text("issues").at(0);
    } else {
        EXPECT_EQ(r.rc, 1) << r.output;
        EXPECT_NE(r.output.find("node '"), std::string::npos) << r.output;
    }
    std::printf("  armadillo: rc %d: %s\n", r.rc, r.output.substr(0, 300).c_str());
}
