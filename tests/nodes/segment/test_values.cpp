// Graph and Document value types: disk forms round-trip, damaged files are refused.
#include "nodes/values/document_value.h"
#include "nodes/values/graph_value.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace soma;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / ("soma_segment_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir / name;
}

nodes::ShapeGraph stick() {
    nodes::ShapeGraph g;
    auto a = g.addNode({0, 0, 0.9f}, "pelvis"), b = g.addNode({0, 0, 1.4f}, "neck_base"),
         c = g.addNode({0.2f, 0, 1.3f}, "shoulder_l");
    auto d = g.addNode({0.25f, 0.01f, 1.0f});
    g.nodeScalars["radius"] = {0.1f, 0.05f, 0.04f, 0.03f};
    g.addPolyline({a, b}, "spine");
    g.addPolyline({b, c, d}, "arm_l");
    return g;
}

} // namespace

TEST(GraphValue, PlyRoundTripKeepsNodesPolylinesNamesAndScalars) {
    nodes::ShapeGraph g = stick();
    fs::path file = scratch("stick.ply");
    nodes::writeGraphPly(file, g);
    nodes::ShapeGraph back = nodes::readGraphPly(file);
    EXPECT_EQ(back.nodes, g.nodes);
    EXPECT_EQ(back.polylines, g.polylines);
    EXPECT_EQ(back.nodeNames, g.nodeNames);
    EXPECT_EQ(back.polylineNames, g.polylineNames);
    EXPECT_EQ(back.nodeScalars, g.nodeScalars);
    EXPECT_EQ(back.edgeCount(), 3u);
    EXPECT_EQ(nodes::GraphValue(back).contentHash(), nodes::GraphValue(g).contentHash());
    EXPECT_EQ(back.findNode("shoulder_l"), 2);
}

TEST(GraphValue, TruncatedOrInconsistentFilesAreRefused) {
    fs::path file = scratch("bad.ply");
    nodes::writeGraphPly(file, stick());
    std::string text;
    {
        std::ifstream in(file);
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    std::ofstream(file) << text.substr(0, text.size() - 8);
    EXPECT_THROW(nodes::readGraphPly(file), graph::ValueLoadError);
    std::string dangling = text;
    dangling.replace(dangling.rfind("2 3 1"), 5, "2 9 1");
    std::ofstream(file) << dangling;
    EXPECT_THROW(nodes::readGraphPly(file), graph::ValueLoadError);
    nodes::ShapeGraph g;
    g.addNode({0, 0, 0});
    g.polylines.push_back({0});
    EXPECT_THROW(nodes::GraphValue{g}, std::invalid_argument);
}

TEST(DocumentValue, SavesAsItsFormatAndLoadsBack) {
    graph::ValueType type = nodes::documentValueType();
    nodes::DocumentValue doc("svg", "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n");
    fs::path dir = scratch("doc");
    fs::create_directories(dir);
    auto files = type.save(doc, dir, "plot");
    ASSERT_EQ(files, std::vector<std::string>{"plot.svg"});
    auto back = graph::valueAs<nodes::DocumentValue>(type.load(dir, "plot"));
    EXPECT_EQ(back->text(), doc.text());
    EXPECT_EQ(back->format(), "svg");
    EXPECT_THROW(nodes::DocumentValue("exe", ""), std::invalid_argument);
}

#include "hw/phantoms.h"
#include "nodes/segment/mcf_skeleton.h"

#include <cmath>

TEST(McfSkeleton, CapsuleCollapsesOntoItsAxisWithItsRadius) {
    io::Mesh capsule = hw::capsule(0.1, 0.6, 48);
    nodes::ShapeGraph g = segment::meanCurvatureSkeleton(capsule);
    ASSERT_GE(g.nodes.size(), 3u);
    ASSERT_FALSE(g.polylines.empty());
    double worstOffAxis = 0, radiusSum = 0;
    int mid = 0;
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
        const auto& p = g.nodes[i];
        worstOffAxis = std::max(worstOffAxis, std::hypot(double(p[0]), double(p[1])));
        if (std::abs(p[2]) < 0.2) radiusSum += g.nodeScalars.at("radius")[i], ++mid;
    }
    std::printf(
        "  capsule skeleton: %zu nodes, %zu branches, %.1f mm off axis at worst, mean radius %.1f mm (true 100)\n",
        g.nodes.size(), g.polylines.size(), 1000 * worstOffAxis, mid ? 1000 * radiusSum / mid : 0.0);
    EXPECT_LT(worstOffAxis, 0.01);
    ASSERT_GT(mid, 0);
    EXPECT_NEAR(radiusSum / mid, 0.1, 0.015);
    io::Mesh open = capsule;
    open.triangles.pop_back();
    EXPECT_THROW(segment::meanCurvatureSkeleton(open), std::invalid_argument);
}
