// Mesh -> level set -> mesh on analytic phantoms, through the real engine and node types.
#include "graph/evaluator.h"
#include "hw/phantoms.h"
#include "nodes/register.h"
#include "nodes/values/grid_value.h"
#include "nodes/values/mesh_stats.h"
#include "nodes/values/mesh_value.h"
#include "vdb/filter.h"

#include <gtest/gtest.h>
#include <openvdb/tools/Filter.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/Morphology.h>

#include <cmath>
#include <random>

namespace soma::test {
namespace {

using nodes::GridValue;
using nodes::MeshValue;

graph::RunResult runPipeline(const graph::Registries& r, const std::string& yaml) {
    graph::Pipeline p = graph::parsePipeline(yaml, "p.yaml", ".", r.nodes);
    graph::FileHashes files;
    graph::Evaluator evaluator(p, r.values, nullptr, nullptr, files);
    graph::RunResult result = evaluator.run({});
    EXPECT_TRUE(result.ok) << result.error;
    return result;
}

class VdbNodes : public ::testing::Test {
protected:
    VdbNodes() { nodes::registerAll(registries); }
    graph::Registries registries;
};

TEST_F(VdbNodes, SphereRoundTripKeepsVolumeAndRadius) {
    const double radius = 0.1, voxel = 0.004;
    graph::RunResult r = runPipeline(registries, R"(pipeline: t
nodes:
  s: {type: acquire.phantom, params: {shape: sphere, radius: 0.1, detail: 5}}
  sdf: {type: vdb.mesh_to_sdf, in: {mesh: s.mesh}, params: {voxel: 0.004}}
  m: {type: vdb.sdf_to_mesh, in: {sdf: sdf.sdf}}
outputs: [m.mesh, sdf.sdf]
)");
    const io::Mesh& mesh = graph::valueAs<MeshValue>(r.values.at("m.mesh"))->mesh();
    nodes::MeshStats stats = nodes::computeMeshStats(mesh);
    EXPECT_TRUE(stats.closed());
    EXPECT_EQ(stats.components, 1u);
    EXPECT_EQ(stats.eulerCharacteristic, 2); // genus 0
    // Volume within 1% of 4/3 pi r^3; every vertex within half a voxel of the sphere.
    EXPECT_NEAR(stats.volume, hw::sphereVolume(radius), 0.01 * hw::sphereVolume(radius));
    double worst = 0;
    for (const io::Vec3f& p : mesh.positions)
        worst = std::max(worst,
                         std::abs(std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]) - radius));
    EXPECT_LT(worst, 0.5 * voxel);
    auto grid = graph::valueAs<GridValue>(r.values.at("sdf.sdf"))->floatGrid();
    EXPECT_EQ(grid->getGridClass(), openvdb::GRID_LEVEL_SET);
    EXPECT_NEAR(grid->voxelSize()[0], voxel, 1e-12);
    EXPECT_EQ(grid->metaValue<std::string>("soma_node"), "sdf");
    // Signed distance at the centre is -r (the band is narrow, so sample near the surface).
    openvdb::Vec3d inside(0.1 - 2 * voxel, 0, 0);
    openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(*grid);
    EXPECT_NEAR(sampler.wsSample(inside), -2 * voxel, 0.1 * voxel);
}

TEST_F(VdbNodes, TorusRoundTripHasGenusOne) {
    graph::RunResult r = runPipeline(registries, R"(pipeline: t
nodes:
  s: {type: acquire.phantom, params: {shape: torus, radius: 0.2, minor_radius: 0.05}}
  sdf: {type: vdb.mesh_to_sdf, in: {mesh: s.mesh}, params: {voxel: 0.005}}
  m: {type: vdb.sdf_to_mesh, in: {sdf: sdf.sdf}}
outputs: [m.mesh]
)");
    nodes::MeshStats stats = nodes::computeMeshStats(graph::valueAs<MeshValue>(r.values.at("m.mesh"))->mesh());
    EXPECT_TRUE(stats.closed());
    EXPECT_EQ(stats.eulerCharacteristic, 0);
    EXPECT_NEAR(stats.volume, hw::torusVolume(0.2, 0.05), 0.01 * hw::torusVolume(0.2, 0.05));
}

TEST_F(VdbNodes, LevelSetSmoothingStaysALevelSetAndLosesLittleVolume) {
    // Gaussian smoothing rounds the cylinder's rims and pulls curved skin inward slightly:
    // measured 0.970 of the exact volume here (5 mm voxels, 2 passes of width 1).
    graph::RunResult r = runPipeline(registries, R"(pipeline: t
nodes:
  s: {type: acquire.phantom, params: {shape: cylinder, radius: 0.1, height: 0.3}}
  sdf: {type: vdb.mesh_to_sdf, in: {mesh: s.mesh}, params: {voxel: 0.005}}
  f: {type: vdb.filter, in: {grid: sdf.sdf}, params: {op: gaussian, width: 1, iterations: 2}}
  m: {type: vdb.sdf_to_mesh, in: {sdf: f.grid}}
outputs: [m.mesh, f.grid]
)");
    auto grid = graph::valueAs<GridValue>(r.values.at("f.grid"))->floatGrid();
    EXPECT_EQ(grid->getGridClass(), openvdb::GRID_LEVEL_SET);
    nodes::MeshStats stats = nodes::computeMeshStats(graph::valueAs<MeshValue>(r.values.at("m.mesh"))->mesh());
    double exact = hw::cylinderVolume(0.1, 0.3);
    EXPECT_LT(stats.volume, exact);
    EXPECT_GT(stats.volume, 0.95 * exact);
    EXPECT_TRUE(stats.closed());
}

TEST(Filter, MeanOfAFogVolumeSpreadsBeyondTheOldActiveSet) {
    // One voxel of 27 under a 3x3x3 box mean becomes 27 voxels of 1: the support is dilated first.
    openvdb::FloatGrid grid(0.0f);
    grid.tree().setValue(openvdb::Coord(0, 0, 0), 27.0f);
    openvdb::FloatGrid::Ptr out = vdb::filterGrid(grid, vdb::FilterKind::Mean, 1, 1);
    auto acc = out->getConstAccessor();
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z) EXPECT_NEAR(acc.getValue(openvdb::Coord(x, y, z)), 1.0f, 1e-6f);
    EXPECT_NEAR(acc.getValue(openvdb::Coord(2, 0, 0)), 0.0f, 1e-6f);
}

TEST(Filter, BoxAndGaussianAreBitForBitOpenVdbsToolsFilter) {
    // A sparse fog: random blobs over several leaves, inactive voxels holding values too (a box
    // pass reads them), and an inactive tile beside the leaves, so every read path is taken.
    openvdb::FloatGrid grid(0.0f);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    std::uniform_int_distribution<int> at(-20, 27);
    for (int n = 0; n < 3000; ++n) grid.tree().setValue(openvdb::Coord{at(rng), at(rng), at(rng)}, value(rng));
    for (int n = 0; n < 500; ++n) grid.tree().setValueOff(openvdb::Coord{at(rng), at(rng), at(rng)}, value(rng));
    grid.tree().addTile(1, openvdb::Coord(128, 0, 0), 0.25f, false);
    for (int x = 120; x < 128; ++x) grid.tree().setValue(openvdb::Coord(x, 3, 4), value(rng));
    for (vdb::FilterKind kind : {vdb::FilterKind::Mean, vdb::FilterKind::Gaussian})
        for (int width : {1, 2, 9}) {
            openvdb::FloatGrid::Ptr ours = vdb::filterGrid(grid, kind, width, 2);
            // The reference: the same dilation, then tools::Filter.
            openvdb::FloatGrid::Ptr theirs = grid.deepCopy();
            openvdb::tools::dilateActiveValues(theirs->tree(), width * 2, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                               openvdb::tools::EXPAND_TILES);
            openvdb::tools::Filter<openvdb::FloatGrid> filter(*theirs);
            for (int i = 0; i < 2; ++i) kind == vdb::FilterKind::Mean ? filter.mean(width) : filter.gaussian(width);
            ASSERT_EQ(ours->activeVoxelCount(), theirs->activeVoxelCount());
            auto acc = theirs->getConstAccessor();
            std::size_t differ = 0;
            for (auto it = ours->cbeginValueOn(); it; ++it)
                differ += *it != acc.getValue(it.getCoord()) || !acc.isValueOn(it.getCoord());
            EXPECT_EQ(differ, 0u) << (kind == vdb::FilterKind::Mean ? "mean" : "gaussian") << " width " << width;
        }
}

TEST(Phantoms, ClosedOutwardAndCloseToTheirAnalyticVolumes) {
    struct Case {
        const char* name;
        io::Mesh mesh;
        double volume;
        long euler;
    };
    std::vector<Case> cases;
    cases.push_back({"sphere", hw::sphere(0.1, 5), hw::sphereVolume(0.1), 2});
    cases.push_back({"cylinder", hw::cylinder(0.1, 0.3, 256), hw::cylinderVolume(0.1, 0.3), 2});
    cases.push_back({"capsule", hw::capsule(0.15, 0.6, 256), hw::capsuleVolume(0.15, 0.6), 2});
    cases.push_back({"torus", hw::torus(0.2, 0.05, 256), hw::torusVolume(0.2, 0.05), 0});
    cases.push_back({"ellipsoid", hw::ellipsoid(0.15, 0.1, 0.3, 5), 4.0 / 3.0 * M_PI * 0.15 * 0.1 * 0.3, 2});
    for (const Case& c : cases) {
        nodes::MeshStats s = nodes::computeMeshStats(c.mesh);
        EXPECT_TRUE(s.closed()) << c.name;
        EXPECT_EQ(s.components, 1u) << c.name;
        EXPECT_EQ(s.eulerCharacteristic, c.euler) << c.name;
        // Inscribed polyhedra: the volume deficit is O(h^2), under 0.2% at these resolutions.
        EXPECT_LT(s.volume, c.volume) << c.name;
        EXPECT_GT(s.volume, 0.998 * c.volume) << c.name;
    }
}

} // namespace
} // namespace soma::test
