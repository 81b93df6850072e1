// acquire.virtual and acquire.file through the registry, the Landmarks value on disk, `soma scan`.
#include "nodes/register.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_value.h"

#include <gtest/gtest.h>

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
    int rc = r.commands.at("scan").run({"--preset", "male-athletic", "--pose", "legs-apart", "--voxel", "0.012", "--resolution",
                                        "60", "--seed", "3", "--out", out});
    ASSERT_EQ(rc, 0);
    for (const char* f : {"scan.ply", "truth.ply", "landmarks.csv", "landmarks.json", "truth.json"})
        EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
    EXPECT_EQ(r.commands.at("scan").run({"--bogus"}), 2);
}
