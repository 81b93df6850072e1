// rsg.label: equation (4) against hand computations, path voting on graphs with a known
// correspondence, and label transfer between two posed copies of an analytic shape.
#include "graph/registry.h"
#include "hw/phantoms.h"
#include "nodes/rsg/rsg_label.h"
#include "nodes/register.h"
#include "nodes/values/graph_value.h"
#include "nodes/values/grid_stack_value.h"
#include "nodes/values/points_value.h"
#include "vdb/area_projection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace soma;

namespace {

rsg::SymmetryPath path(std::size_t from, std::size_t to, std::vector<double> scale, double length) {
    rsg::SymmetryPath p;
    p.from = from, p.to = to, p.scale = std::move(scale), p.length = length;
    return p;
}

TEST(RsgLabel, DissimilarityIsEquationFourByHand) {
    const rsg::SymmetryPath a = path(0, 1, {0.1, 0.2, 0.3}, 1.0), b = path(0, 1, {0.2, 0.2, 0.1}, 0.5);
    // (0.1-0.2)^2/0.3 + 0 + (0.3-0.1)^2/0.4 + 2 (1-0.5)^2/1.5
    EXPECT_NEAR(rsg::pathDissimilarity(a, b, 2.0), 0.01 / 0.3 + 0.04 / 0.4 + 2 * 0.25 / 1.5, 1e-12);
    // b walked from its other end: 0.1 vs 0.1, 0.2 vs 0.2, 0.3 vs 0.2.
    EXPECT_NEAR(rsg::pathDissimilarity(a, b, 2.0, true), 0.01 / 0.5 + 2 * 0.25 / 1.5, 1e-12);
    EXPECT_DOUBLE_EQ(rsg::pathDissimilarity(a, a, 1.0), 0.0);
    EXPECT_THROW(rsg::pathDissimilarity(a, path(0, 1, {0.1}, 1.0), 1.0), std::invalid_argument);
}

TEST(RsgLabel, PathsAreSampledEvenlyByArcLength) {
    nodes::ShapeGraph g;
    g.nodeScalars["scale"];
    g.addNode({0, 0, 0}, "cass0");
    g.addNode({3, 0, 0}, "cass1");
    g.addNode({1, 0, 0});
    g.nodeScalars["scale"] = {0.1f, 0.1f, 0.3f};
    g.addPolyline({0, 2, 1}, "cass0-cass1"); // scale 0.1 at x = 0, 0.3 at x = 1, 0.1 at x = 3
    const std::vector<rsg::SymmetryPath> paths = rsg::symmetryPaths(g, 4); // x = 0, 1, 2, 3
    ASSERT_EQ(paths.size(), 1u);
    EXPECT_EQ(paths[0].from, 0u);
    EXPECT_EQ(paths[0].to, 1u);
    EXPECT_NEAR(paths[0].length, 3.0, 1e-6);
    const double expect[4] = {0.1, 0.3, 0.2, 0.1};
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(paths[0].scale[i], expect[i], 1e-6) << i;
    g.nodeNames[1] = "tip"; // an end that is not a CASS node
    EXPECT_THROW(rsg::symmetryPaths(g, 4), std::invalid_argument);
}

/// A star of three distinct arms joined at a hub: every pair path is sampled from the arm profiles.
std::vector<rsg::SymmetryPath> starPaths(const std::vector<std::size_t>& order) {
    // point order[k] sits at the tip of arm k (k = 0, 1, 2); arm k has scale s_k and length l_k.
    const double scale[3] = {0.10, 0.06, 0.03}, length[3] = {0.5, 0.3, 0.2};
    std::vector<rsg::SymmetryPath> out;
    for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = i + 1; j < 3; ++j) {
            std::vector<double> s;
            for (int n = 0; n < 6; ++n) s.push_back(n < 3 ? scale[i] : scale[j]);
            out.push_back(path(order[i], order[j], s, length[i] + length[j]));
        }
    return out;
}

TEST(RsgLabel, VotingRecoversLabelsOfRenumberedPoints) {
    const std::vector<rsg::SymmetryPath> templ = starPaths({0, 1, 2});
    const std::vector<std::string> labels = {"thick", "middle", "thin"};
    // The same star with its points numbered 2, 0, 1 and every path stored the other way round.
    std::vector<rsg::SymmetryPath> other = starPaths({2, 0, 1});
    for (auto& p : other) {
        std::swap(p.from, p.to);
        std::reverse(p.scale.begin(), p.scale.end());
    }
    rsg::LabelSettings s;
    s.samples = 6;
    const std::vector<rsg::PointLabel> got = rsg::labelByPathVoting(templ, labels, other, 3, s);
    ASSERT_EQ(got.size(), 3u);
    EXPECT_EQ(got[2].label, "thick");
    EXPECT_EQ(got[0].label, "middle");
    EXPECT_EQ(got[1].label, "thin");
    for (const auto& l : got) {
        EXPECT_EQ(l.votes, 2u); // every point ends two paths
        EXPECT_DOUBLE_EQ(l.confidence, 1.0);
    }
}

// ---- transfer between two posed copies of an analytic shape (the nodes end to end) ----------

/// Two capsules in an L: a thick one (R 0.1, cylinder 0.3) along z and a thin one (R 0.05,
/// cylinder 0.3) from its top cap centre, bent `bendDeg` away from the z axis, all scaled by `k`.
io::Mesh elbowShape(double bendDeg, double k) {
    io::Mesh thick = hw::capsule(0.1, 0.3, 32), thin = hw::capsule(0.05, 0.3, 24);
    io::Mesh out;
    const double c = std::cos(bendDeg * M_PI / 180), s = std::sin(bendDeg * M_PI / 180);
    for (const auto& p : thick.positions) out.positions.push_back({float(k * p[0]), float(k * p[1]), float(k * p[2])});
    out.triangles = thick.triangles;
    const std::uint32_t base = static_cast<std::uint32_t>(out.positions.size());
    for (const auto& p : thin.positions) {
        const double z = p[2] + 0.15 + 0.05; // the thin capsule's bottom cap centre at the pivot (0, 0, 0.15)
        const double x = c * p[0] + s * (z - 0.0), zz = -s * p[0] + c * z;
        out.positions.push_back({float(k * x), float(k * p[1]), float(k * (0.15 + zz))});
    }
    for (const auto& t : thin.triangles) out.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    return out;
}

/// Where the salient points of the shape are by construction, named.
std::vector<std::pair<std::string, openvdb::Vec3d>> elbowFeatures(double bendDeg, double k) {
    const double c = std::cos(bendDeg * M_PI / 180), s = std::sin(bendDeg * M_PI / 180);
    auto thinAxis = [&](double t) {
        return openvdb::Vec3d(k * s * t, 0, k * (0.15 + c * t));
    }; // t along the thin axis from the pivot
    return {{"thick_end", {0, 0, -k * 0.15}},
            {"thick_middle", {0, 0, 0}},
            {"elbow", {0, 0, k * 0.15}},
            {"thin_middle", thinAxis(0.05 + 0.15)},
            {"thin_end", thinAxis(0.05 + 0.3 + 0.05)}};
}

std::string nearestFeature(const std::array<double, 3>& p,
                           const std::vector<std::pair<std::string, openvdb::Vec3d>>& features) {
    std::string best;
    double bestD = 1e300;
    for (const auto& [name, q] : features) {
        const double d = (openvdb::Vec3d(p[0], p[1], p[2]) - q).length();
        if (d < bestD) bestD = d, best = name;
    }
    return best;
}

struct LabelNodes : ::testing::Test {
    graph::Registries registries;
    void SetUp() override {
        nodes::registerValueTypes(registries);
        nodes::registerCassNodes(registries);
        nodes::registerFastMarchingNodes(registries);
        nodes::registerRsgNodes(registries);
    }
    std::map<std::string, graph::ValuePtr> run(const std::string& type, std::map<std::string, graph::ValuePtr> inputs) {
        const graph::NodeType* node = registries.nodes.find(type);
        EXPECT_NE(node, nullptr) << type;
        graph::Params params;
        for (const graph::ParamDecl& p : node->params)
            if (p.defaultValue) params.set(p.name, *p.defaultValue);
        graph::ComputeContext ctx(
            *node, "n1", "0123456789abcdef", params, std::move(inputs), std::filesystem::temp_directory_path(),
            [](double, const std::string&) {}, [](const std::string& w) { std::printf("warning: %s\n", w.c_str()); },
            nullptr);
        node->compute(ctx);
        return ctx.outputs();
    }
    std::shared_ptr<nodes::GridStackValue> stackOf(const io::Mesh& mesh) {
        vdb::AreaProjectionSettings s;
        s.voxelSize =
            0.01; // 5 voxels across the thin capsule's radius (at 0.015 m its points fall below the threshold)
        std::vector<double> radii;
        for (int i = 3; i <= 16; ++i) radii.push_back(0.01 * i);
        auto r =
            vdb::multiscaleAreaProjection<openvdb::FloatGrid>(vdb::sampleTriangleMesh(mesh, s.voxelSize / 2), radii, s);
        std::vector<nodes::GridStackValue::Scale> scales;
        for (std::size_t i = 0; i < r.scales.size(); ++i) scales.push_back({r.radii[i], r.scales[i]});
        return std::make_shared<nodes::GridStackValue>(scales, r.jmapt, r.smapt);
    }
    struct Shape {
        graph::ValuePtr points, graph;
    };
    Shape cassAndGraph(const io::Mesh& mesh) {
        auto stack = stackOf(mesh);
        auto cass = run("cass.extract", {{"mapt", stack}}).at("points");
        auto g = run("rsg.build", {{"points", cass}, {"stack", stack}}).at("graph");
        return {cass, g};
    }
};

TEST_F(LabelNodes, LabelsTransferToAScaledRebentCopy) {
    Shape templ = cassAndGraph(elbowShape(30, 1.0));
    nodes::SalientPoints labelled = graph::valueAs<nodes::PointsValue>(templ.points)->points();
    const auto templFeatures = elbowFeatures(30, 1.0);
    labelled.labels.clear();
    for (const auto& p : labelled.positions) labelled.labels.push_back(nearestFeature(p, templFeatures));
    for (std::size_t i = 0; i < labelled.size(); ++i)
        std::printf("template point %zu: %s (%.3f %.3f %.3f)\n", i, labelled.labels[i].c_str(),
                    labelled.positions[i][0], labelled.positions[i][1], labelled.positions[i][2]);
    ASSERT_GE(labelled.size(), 4u);

    const double bend = 60, k = 1.1;
    Shape other = cassAndGraph(elbowShape(bend, k));
    auto out = run("rsg.label", {{"template_points", std::make_shared<nodes::PointsValue>(labelled)},
                                 {"template_graph", templ.graph},
                                 {"points", other.points},
                                 {"graph", other.graph}})
                   .at("points");
    const nodes::SalientPoints& got = graph::valueAs<nodes::PointsValue>(out)->points();
    const auto features = elbowFeatures(bend, k);
    ASSERT_EQ(got.labels.size(), got.size());
    ASSERT_NE(got.column("label_confidence"), nullptr);
    std::size_t correct = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
        const std::string truth = nearestFeature(got.positions[i], features);
        correct += got.labels[i] == truth;
        std::printf("point %zu: %s (truth %s), confidence %.2f\n", i, got.labels[i].c_str(), truth.c_str(),
                    (*got.column("label_confidence"))[i]);
    }
    EXPECT_EQ(correct, got.size());
}

TEST_F(LabelNodes, TemplateWithoutLabelsIsAnError) {
    nodes::SalientPoints p;
    p.positions = {{0, 0, 0}};
    nodes::ShapeGraph g;
    auto points = std::make_shared<nodes::PointsValue>(p);
    auto graphValue = std::make_shared<nodes::GraphValue>(g);
    try {
        run("rsg.label",
            {{"template_points", points}, {"template_graph", graphValue}, {"points", points}, {"graph", graphValue}});
        FAIL() << "no error";
    } catch (const graph::NodeError& e) {
        EXPECT_NE(std::string(e.what()).find("label"), std::string::npos) << e.what();
    }
}

} // namespace
