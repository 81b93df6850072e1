// acquire.virtual and acquire.file through the registry, the Landmarks value on disk, `soma scan`.
#include "io/mesh_io.h"
#include "nodes/register.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_value.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

using namespace soma;

TEST(LandmarksValue, CsvRoundTripIsExact) {
    std::vector<nodes::NamedPoint> points = {{"vertex", {0.1, -0.2, 1.6543210987654321}, nodes::LandmarkSource::Truth},
                                             {"navel", {0, 0.13, 0.98}, nodes::LandmarkSource::Marker}};
    graph::Registries r;
    nodes::registerAll(r);
    const graph::ValueType* type = r.values.find("Landmarks");
    ASSERT_NE(type, nullptr);
    std::filesystem::path dir = ::testing::TempDir();
    nodes::LandmarksValue value(points);
    EXPECT_EQ(type->save(value, dir, "lm").size(), 2u);
    auto back = graph::valueAs<nodes::LandmarksValue>(type->load(dir, "lm"));
    ASSERT_EQ(back->points().size(), 2u);
    EXPECT_EQ(back->points()[0].position, points[0].position);
    EXPECT_EQ(back->points()[1].source, nodes::LandmarkSource::Marker);
    EXPECT_EQ(back->contentHash(), value.contentHash());
}

TEST(AcquireNodes, AreRegisteredWithTheirPorts) {
    graph::Registries r;
    nodes::registerAll(r);
    const graph::NodeType* v = r.nodes.find("acquire.virtual");
    ASSERT_NE(v, nullptr);
    EXPECT_NE(v->output("mesh"), nullptr);
    EXPECT_EQ(v->output("truth")->type, "Mesh");
    EXPECT_EQ(v->output("landmarks")->type, "Landmarks");
    ASSERT_NE(r.nodes.find("acquire.file"), nullptr);
    EXPECT_EQ(r.commands.count("scan"), 1u);
}

TEST(AcquireNodes, ScanCommandWritesScanAndTruth) {
    graph::Registries r;
    nodes::registerAll(r);
    std::string out = ::testing::TempDir() + "/soma_scan_test";
    int rc = r.commands.at("scan").run({"--preset", "male-athletic", "--pose", "legs-apart", "--voxel", "0.012",
                                        "--resolution", "60", "--seed", "3", "--out", out});
    ASSERT_EQ(rc, 0);
    for (const char* f : {"scan.ply", "truth.ply", "landmarks.csv", "landmarks.json", "truth.json"})
        EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
    EXPECT_EQ(r.commands.at("scan").run({"--bogus"}), 2);
}

TEST(AcquireNodes, ScanCommandPosesMakeHumanAndRefusesRestForTheBuiltinBody) {
    graph::Registries r;
    nodes::registerAll(r);
    std::string out = ::testing::TempDir() + "/soma_scan_makehuman";
    EXPECT_EQ(r.commands.at("scan").run({"--pose", "rest", "--voxel", "0.012", "--resolution", "40", "--out", out}), 1)
        << "the built-in body has no rest pose";
    if (!std::filesystem::is_directory(std::string(SOMA_SHARED_DATA) + "/makehuman/rigs"))
        GTEST_SKIP() << "shared data not found at " SOMA_SHARED_DATA " (MakeHuman scan skipped)";
    setenv("SOMA_SHARED_DATA", SOMA_SHARED_DATA, 0);
    ASSERT_EQ(r.commands.at("scan").run(
                  {"--subject", "makehuman", "--pose", "hands-joined", "--resolution", "60", "--out", out}),
              0);
    io::Mesh truth = io::readMesh(out + "/truth.ply");
    ASSERT_EQ(truth.labels.size(), 13380u);
    std::size_t arm = 0;
    for (std::int32_t l : truth.labels) arm += l == 3 || l == 4;
    EXPECT_GT(arm, 1000u) << "rig labels: both arms, hands included";
}
