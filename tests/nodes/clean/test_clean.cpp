// clean.scan: each repair on a small hand-made mesh, then a synthetic body scan with every
// defect at once, and bad input.
#include "tests/nodes/clean/synthetic_scan.h"

#include "graph/evaluator.h"
#include "hw/phantoms.h"
#include "geometry/mesh_geometry.h"
#include "nodes/clean/scan_cleaning.h"
#include "geometry/surface_distance.h"
#include "nodes/register.h"
#include "nodes/values/mesh_stats.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/table_value.h"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

namespace soma::test {
namespace {

clean::CleanOptions objectOptions() {
    clean::CleanOptions o;
    o.expectBody = false;
    return o;
}

// Distances to one right triangle in the z = 0 plane, with legs 1 along x and y: closed forms.
TEST(SurfaceDistance, PointTriangleDistanceInEveryVoronoiRegion) {
    const io::Vec3f a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    EXPECT_NEAR(geometry::pointTriangleDistanceSquared({0.25f, 0.25f, 2}, a, b, c), 4.0, 1e-9); // face: height
    EXPECT_NEAR(geometry::pointTriangleDistanceSquared({-1, -1, 0}, a, b, c), 2.0, 1e-9);       // corner a
    EXPECT_NEAR(geometry::pointTriangleDistanceSquared({0.5f, -3, 0}, a, b, c), 9.0, 1e-9);     // edge ab
    EXPECT_NEAR(geometry::pointTriangleDistanceSquared({1, 1, 0}, a, b, c), 0.5, 1e-9);         // edge bc
}

TEST(SurfaceDistance, ZeroAreaTriangleIsItsLongestEdge) {
    // Collinear corners (a scan's sliver): the distance is that to segment [0, 2] on the x axis.
    const io::Vec3f a{0, 0, 0}, b{1, 0, 0}, c{2, 0, 0};
    EXPECT_NEAR(geometry::pointTriangleDistanceSquared({1.5f, 3, 4}, a, b, c), 25.0, 1e-9);
    EXPECT_NEAR(geometry::pointTriangleDistanceSquared({3, 0, 0}, a, b, c), 1.0, 1e-9);
    EXPECT_NEAR(geometry::pointTriangleDistanceSquared({1, 2, 0}, a, a, a), 5.0, 1e-9); // a point
}

const clean::CleanStep& stepNamed(const clean::CleanResult& r, const std::string& name) {
    for (const clean::CleanStep& s : r.steps)
        if (s.step == name) return s;
    throw std::runtime_error("no step " + name);
}

// A body-sized closed surface standing on z = 0 (MakeHuman when present, else a capsule).
io::Mesh bodyOrCapsule() {
    io::Mesh body = makeHumanBody();
    if (!body.positions.empty()) return body;
    io::Mesh c = hw::capsule(0.15, 1.4, 48);
    for (io::Vec3f& p : c.positions) p[2] += 0.85f;
    return c;
}

TEST(CleanRepairs, NonManifoldEdgeLosesTheFin) {
    io::Mesh m = hw::sphere(0.1, 2);
    std::uint32_t a = m.triangles[0][0], b = m.triangles[0][1];
    m.positions.push_back({0.0f, 0.0f, 0.0f}); // a fin into the centre: third triangle on edge ab
    m.normals.push_back({0.0f, 0.0f, 1.0f});
    m.triangles.push_back({a, b, std::uint32_t(m.positions.size() - 1)});
    clean::CleanOptions o = objectOptions();
    o.removeFloor = false, o.radiusNeighbours = 0; // a coarse ball: 3 cm between vertices
    clean::CleanResult r = clean::cleanScan(m, o);
    EXPECT_EQ(stepNamed(r, "non-manifold edges").triangles, 1u);
    nodes::MeshStats s = nodes::computeMeshStats(r.mesh);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_TRUE(s.closed());
}

TEST(CleanRepairs, BowtieVertexIsSplitAndDuplicatesWelded) {
    // Two triangles touching at one vertex, plus an exact duplicate of one corner.
    io::Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {1, 0, 0}};
    m.triangles = {{0, 1, 2}, {0, 3, 4}, {0, 5, 2}};
    clean::CleanOptions o = objectOptions();
    o.removeFloor = false, o.radiusNeighbours = 0, o.outlierSigma = 100, o.minComponentFraction = 0;
    clean::CleanResult r = clean::cleanScan(m, o);
    EXPECT_EQ(stepNamed(r, "duplicate vertices").vertices, 1u);
    EXPECT_EQ(stepNamed(r, "duplicate triangles").triangles, 1u); // {0,5,2} became {0,1,2}
    EXPECT_EQ(stepNamed(r, "non-manifold vertices").vertices, 1u);
    EXPECT_EQ(r.mesh.vertexCount(), 6u);
    EXPECT_EQ(nodes::computeMeshStats(r.mesh).components, 2u);
}

TEST(CleanRepairs, WeldMergesWithinToleranceOnlyAcrossCellBorders) {
    // Pairs of separate triangles whose first corners lie 0.6 tolerance apart (to merge) or
    // 1.4 tolerance apart (to stay), straddling the weld's hash-cell borders (multiples of 2 x
    // tolerance) and on negative coordinates: 4 of the 8 pairs merge, whatever the cell layout.
    const double tol = 1e-5;
    io::Mesh m;
    int pair = 0;
    for (double gap : {0.6 * tol, 1.4 * tol})
        for (double centre : {2 * tol * 1000, -2 * tol * 1000, 2 * tol * 1000 + tol, -2 * tol * 1000 - tol}) {
            for (float side : {-1.0f, 1.0f}) { // the two triangles open away from each other
                auto v = std::uint32_t(m.positions.size());
                float x = float(centre + side * gap / 2), y = 0.01f * float(pair);
                m.positions.push_back({x, y, 0});
                m.positions.push_back({x + 0.5f * side, y, 0});
                m.positions.push_back({x, y + 0.5f * side, 0});
                m.triangles.push_back({v, v + 1, v + 2});
            }
            ++pair;
        }
    clean::CleanOptions o = objectOptions();
    o.weldTolerance = tol;
    o.removeFloor = false, o.radiusNeighbours = 0, o.outlierSigma = 100, o.minComponentFraction = 0;
    clean::CleanResult r = clean::cleanScan(m, o);
    EXPECT_EQ(stepNamed(r, "duplicate vertices").vertices, 4u);
}

TEST(CleanRepairs, NeedleIsCollapsedAndZeroAreaTriangleRemoved) {
    io::Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 0.001f, 0}, {0.5f, 1, 0}, {2, 0, 0}};
    // Needle 0-1-2 (edge 1-2 is 1 mm of 1 m), its neighbour 1-3-2 and a collinear triangle 0-1-4.
    m.triangles = {{0, 1, 2}, {2, 3, 0}, {1, 3, 2}, {0, 4, 1}};
    clean::CleanOptions o = objectOptions();
    o.removeFloor = false, o.radiusNeighbours = 0, o.outlierSigma = 100, o.minComponentFraction = 0;
    clean::CleanResult r = clean::cleanScan(m, o);
    const clean::CleanStep& s = stepNamed(r, "degenerate and needle triangles");
    EXPECT_EQ(s.vertices, 1u);  // one needle edge collapsed
    EXPECT_GE(s.triangles, 2u); // the needle's two triangles and the collinear one
    for (const io::Triangle& t : r.mesh.triangles) EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
}

TEST(CleanScan, SyntheticBodyScanLosesEveryDefectAndKeepsTheSkin) {
    io::Mesh body = bodyOrCapsule();
    ScanDefects d;
    SyntheticScan s = makeScan(body, d);
    clean::CleanResult r = clean::cleanScan(s.scan, clean::CleanOptions{});
    for (const clean::CleanStep& st : r.steps)
        std::cout << "  " << st.step << ": " << st.vertices << " vertices, " << st.triangles << " triangles, "
                  << st.area << " m^2; " << st.note << "\n";
    EXPECT_TRUE(r.floorFound);
    EXPECT_NEAR(-r.floorPlane[3] / r.floorPlane[2], 0.0, 0.002); // the floor is at z = 0
    EXPECT_GT(stepNamed(r, "floor").vertices, 2000u);
    EXPECT_GT(stepNamed(r, "floor").area, 0.9); // 1 m^2 of floor
    EXPECT_GT(stepNamed(r, "doubled layers").vertices, 10u);
    EXPECT_GT(stepNamed(r, "duplicate vertices").vertices, 10u);
    // Nothing but skin is left: every vertex within 2 mm of the truth (noise is 0.3 mm).
    geometry::SurfaceDistance truth(s.truth);
    std::vector<double> d2 = truth.distances(r.mesh.positions);
    EXPECT_LT(*std::max_element(d2.begin(), d2.end()), 0.002);
    // And almost all the skin stays (the floor band takes the lowest 5 mm of the feet).
    EXPECT_GT(double(r.mesh.vertexCount()), 0.97 * double(s.skinVertices));
    nodes::MeshStats stats = nodes::computeMeshStats(r.mesh);
    EXPECT_EQ(stats.nonManifoldEdges, 0u);
    // The floor band (5 mm) and the random holes (2 cm, through fingers or toes) may cut off a few
    // small pieces; the body stays one piece holding nearly all vertices.
    std::uint32_t count = 0;
    std::vector<std::uint32_t> component = geometry::vertexComponents(r.mesh, &count);
    std::vector<std::size_t> size(count, 0);
    for (std::uint32_t c : component) ++size[c];
    EXPECT_GT(double(*std::max_element(size.begin(), size.end())), 0.97 * double(r.mesh.vertexCount()));
}

TEST(CleanScan, NodeOutputsMeshAndRemovalTable) {
    graph::Registries registries;
    nodes::registerAll(registries);
    io::Mesh body = bodyOrCapsule();
    SyntheticScan s = makeScan(body, ScanDefects{});
    const graph::NodeType* type = registries.nodes.find("clean.scan");
    ASSERT_NE(type, nullptr);
    graph::Params params;
    for (const graph::ParamDecl& p : type->params) params.set(p.name, *p.defaultValue);
    std::vector<std::string> warnings;
    graph::ComputeContext ctx(
        *type, "clean", "key", params, {{"mesh", std::make_shared<nodes::MeshValue>(s.scan)}}, ".", nullptr,
        [&](const std::string& w) { warnings.push_back(w); }, nullptr);
    type->compute(ctx);
    auto table = graph::valueAs<nodes::TableValue>(ctx.outputs().at("report"))->table();
    EXPECT_EQ(table.column("area").unit, "m^2");
    EXPECT_EQ(table.column("vertices").unit, "count");
    EXPECT_GE(table.rowCount(), 10u);
    EXPECT_TRUE(warnings.empty());
}

TEST(CleanBadInput, EmptyMeshIsAClearError) {
    try {
        clean::cleanScan(io::Mesh{}, clean::CleanOptions{});
        FAIL();
    } catch (const clean::CleanError& e) {
        EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos);
    }
}

// A scatter of points (about one per 2e-2 m^3) set against a dense scan's 1 cm radius: every
// point but two is an outlier, and the guard keeps them all rather than empty the scan, saying why
// (clean.scan 5: before, cleaning removed all and failed with "nothing is left").
TEST(CleanBadInput, AScatterTheRadiusTestWouldEmptyIsKeptWithAWarning) {
    io::Mesh m;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.8f);
    for (int i = 0; i < 300; ++i) m.positions.push_back({u(rng), u(rng), u(rng)});
    clean::CleanOptions o;
    o.outlierRadius = 0.01;
    const clean::CleanResult r = clean::cleanScan(m, o);
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_NE(r.warnings.back().find("radius outliers: would remove"), std::string::npos) << r.warnings.back();
    EXPECT_NE(r.warnings.back().find("of 300 points (9"), std::string::npos) << r.warnings.back();
}

TEST(CleanBadInput, AFlatObjectIsAllFloorAndSaysSo) {
    // A 1.7 m square lying flat: body sized, but every vertex is in the floor plane. This crashed
    // in the component step when the floor left an empty mesh.
    io::Mesh m;
    const int n = 60;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) m.positions.push_back({1.7f * i / (n - 1), 1.7f * j / (n - 1), 0.0f});
    for (std::uint32_t i = 0; i + 1 < n; ++i)
        for (std::uint32_t j = 0; j + 1 < n; ++j) {
            std::uint32_t a = i * n + j;
            m.triangles.push_back({a, a + n, a + 1}), m.triangles.push_back({a + 1, a + n, a + n + 1});
        }
    try {
        clean::cleanScan(m, clean::CleanOptions{});
        FAIL();
    } catch (const clean::CleanError& e) {
        EXPECT_NE(std::string(e.what()).find("nothing is left of the scan's 3600 vertices after removing the floor"),
                  std::string::npos)
            << e.what();
    }
    clean::CleanOptions keepFloor;
    keepFloor.removeFloor = false;
    EXPECT_EQ(clean::cleanScan(m, keepFloor).mesh.vertexCount(), 3600u);
}

TEST(CleanBadInput, NoFloorIsAFallbackNotAnError) {
    SyntheticScan s = makeScan(bodyOrCapsule(), [] {
        ScanDefects d;
        d.floor = false;
        return d;
    }());
    clean::CleanResult r = clean::cleanScan(s.scan, clean::CleanOptions{});
    EXPECT_FALSE(r.floorFound);
    EXPECT_EQ(stepNamed(r, "floor").vertices, 0u);
    EXPECT_NE(stepNamed(r, "floor").note.find("no floor"), std::string::npos);
}

TEST(CleanBadInput, ThousandTimesTooLargeNamesTheUnits) {
    io::Mesh body = bodyOrCapsule();
    for (io::Vec3f& p : body.positions)
        for (float& x : p) x *= 1000; // millimetres read as metres
    try {
        clean::cleanScan(body, clean::CleanOptions{});
        FAIL();
    } catch (const clean::CleanError& e) {
        EXPECT_NE(std::string(e.what()).find("mm"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace soma::test

namespace soma::test {
namespace {
/// A square sheet of nx x ny cells of `cell` m at height z, its corner at (x0, 0).
void addSheet(io::Mesh& m, int nx, int ny, double cell, double x0, double z) {
    auto base = std::uint32_t(m.positions.size());
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) m.positions.push_back({float(x0 + i * cell), float(j * cell), float(z)});
    auto id = [&](int i, int j) { return base + std::uint32_t(j * (nx + 1) + i); };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
}
} // namespace

TEST(CleanRepairs, DoubledLayerLosesItsOverlapButKeepsItsUncoveredRest) {
    // A 40 x 40 cell sheet (5 mm cells) and a second patch 1 mm above it, 36 x 40 cells, shifted
    // 8 cells: 32 of its 37 columns of vertices double the sheet (86%, a layer), the last 5 (the
    // part beyond the sheet's edge, x > 0.2 m) are the only view of that region and must stay.
    io::Mesh m;
    addSheet(m, 40, 40, 0.005, 0.0, 0.0);
    addSheet(m, 36, 40, 0.005, 0.04, 0.001);
    clean::CleanOptions o = objectOptions();
    o.removeFloor = false, o.radiusNeighbours = 0, o.outlierSigma = 100;
    clean::CleanResult r = clean::cleanScan(m, o);
    std::size_t beyond = 0, doubled = 0;
    for (const io::Vec3f& p : r.mesh.positions) beyond += p[0] > 0.2001f, doubled += p[2] > 0.0005f && p[0] < 0.1999f;
    EXPECT_EQ(beyond, 4u * 41u) << "the uncovered columns x = 0.205 .. 0.22 m";
    EXPECT_EQ(doubled, 0u) << "no vertex of the patch over the sheet";
    EXPECT_EQ(stepNamed(r, "doubled layers").vertices, 33u * 41u); // x = 0.04 .. 0.2 m, both ends included
}

} // namespace soma::test
