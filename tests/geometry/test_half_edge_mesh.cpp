// The half-edge facility (OpenMesh) on meshes whose loops, rings and surfaces are known by
// construction: a square sheet with a square hole, a tube, an octahedron, a fin, a bow tie, a
// sphere.
#include "geometry/half_edge_mesh.h"
#include "geometry/constants.h"
#include "geometry/mesh_topology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace {

using soma::geometry::BoundaryLoop;
using soma::geometry::HalfEdgeMesh;
using soma::io::Mesh;

using soma::geometry::kPi;

// An n x n grid of square cells of side h in the plane z = 0, two triangles per cell, without
// the cells whose indices satisfy `skip(i, j)`.
template <class Skip>
Mesh grid(int n, double h, Skip skip) {
    Mesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.positions.push_back({float(i * h), float(j * h), 0.f});
    auto at = [n](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            if (skip(i, j)) continue;
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

// A sheet of 10 x 10 cells of 1 cm with the 4 x 4 cells at (3..6, 3..6) cut out.
Mesh sheetWithHole() {
    return grid(10, 0.01, [](int i, int j) { return i >= 3 && i <= 6 && j >= 3 && j <= 6; });
}

Mesh uvSphere(double r, int rings, int segments) {
    Mesh m;
    m.positions.push_back({0, 0, float(r)});
    for (int a = 1; a < rings; ++a)
        for (int b = 0; b < segments; ++b) {
            const double t = kPi * a / rings, p = 2 * kPi * b / segments;
            m.positions.push_back(
                {float(r * std::sin(t) * std::cos(p)), float(r * std::sin(t) * std::sin(p)), float(r * std::cos(t))});
        }
    m.positions.push_back({0, 0, float(-r)});
    const std::uint32_t south = std::uint32_t(m.positions.size() - 1);
    auto at = [segments](int a, int b) { return std::uint32_t(1 + (a - 1) * segments + (b % segments)); };
    for (int b = 0; b < segments; ++b) {
        m.triangles.push_back({0, at(1, b), at(1, b + 1)});
        m.triangles.push_back({south, at(rings - 1, b + 1), at(rings - 1, b)});
        for (int a = 1; a + 1 < rings; ++a) {
            m.triangles.push_back({at(a, b), at(a + 1, b), at(a + 1, b + 1)});
            m.triangles.push_back({at(a, b), at(a + 1, b + 1), at(a, b + 1)});
        }
    }
    return m;
}

TEST(HalfEdgeMesh, SheetWithAHoleHasItsOutlineAndTheHolesWithPerimeterAndSpan) {
    HalfEdgeMesh he(sheetWithHole());
    std::vector<BoundaryLoop> loops = he.boundaryLoops();
    ASSERT_EQ(loops.size(), 2u);
    // Longest first: the outline (4 x 10 cm, 40 vertices), then the hole (4 x 4 cm, 16 vertices).
    EXPECT_NEAR(loops[0].perimeter, 0.40, 1e-6);
    EXPECT_NEAR(loops[0].span, 0.10 * std::sqrt(2.0), 1e-6);
    EXPECT_EQ(loops[0].vertices.size(), 40u);
    EXPECT_NEAR(loops[1].perimeter, 0.16, 1e-6);
    EXPECT_NEAR(loops[1].span, 0.04 * std::sqrt(2.0), 1e-6);
    EXPECT_EQ(loops[1].vertices.size(), 16u);
    EXPECT_TRUE(he.refusedTriangles().empty());
    // The walk follows edges: consecutive loop vertices are 1 cm apart.
    const Mesh m = sheetWithHole();
    for (const BoundaryLoop& loop : loops)
        for (std::size_t i = 0; i < loop.vertices.size(); ++i) {
            const auto& a = m.positions[loop.vertices[i]];
            const auto& b = m.positions[loop.vertices[(i + 1) % loop.vertices.size()]];
            EXPECT_NEAR(std::hypot(a[0] - b[0], a[1] - b[1]), 0.01, 1e-6);
        }
}

TEST(HalfEdgeMesh, LoopCountAgreesWithTheEdgeCountOnAManifoldScan) {
    // Three holes, one touching the outline's corner cell row: the triangle-list count
    // (mesh_topology.h) and the half-edge walk must agree where both apply.
    Mesh m = grid(20, 0.01, [](int i, int j) {
        return (i == 5 && j == 5) || (i >= 10 && i <= 12 && j == 8) || (j == 15 && i == 3);
    });
    EXPECT_EQ(HalfEdgeMesh(m).boundaryLoops().size(),
              soma::geometry::countBoundaryLoops(soma::geometry::countEdgeUses(m.triangles)));
    EXPECT_EQ(HalfEdgeMesh(m).boundaryLoops().size(), 4u);
}

TEST(HalfEdgeMesh, OpenTubeHasTwoRimsOfTheCirclesPolygonPerimeterAndDiameterSpan) {
    const int n = 32;
    const double r = 0.05;
    Mesh m;
    for (int k = 0; k < 2; ++k)
        for (int i = 0; i < n; ++i)
            m.positions.push_back(
                {float(r * std::cos(2 * kPi * i / n)), float(r * std::sin(2 * kPi * i / n)), float(0.2 * k)});
    for (std::uint32_t i = 0; i < std::uint32_t(n); ++i) {
        const std::uint32_t j = (i + 1) % n;
        m.triangles.push_back({i, j, j + n});
        m.triangles.push_back({i, j + n, i + n});
    }
    std::vector<BoundaryLoop> loops = HalfEdgeMesh(m).boundaryLoops();
    ASSERT_EQ(loops.size(), 2u);
    for (const BoundaryLoop& loop : loops) {
        EXPECT_NEAR(loop.perimeter, n * 2 * r * std::sin(kPi / n), 1e-6);
        EXPECT_NEAR(loop.span, 2 * r, 1e-6);
    }
}

TEST(HalfEdgeMesh, OctahedronApexRingIsItsFourNeighboursAndHasNoLoop) {
    Mesh m;
    m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    HalfEdgeMesh he(m);
    EXPECT_TRUE(he.boundaryLoops().empty());
    EXPECT_TRUE(he.nonManifoldVertices().empty());
    std::vector<std::uint32_t> ring = he.oneRing(4);
    EXPECT_EQ(std::set<std::uint32_t>(ring.begin(), ring.end()), (std::set<std::uint32_t>{0, 1, 2, 3}));
    // Fan order: consecutive ring vertices share a triangle with the apex.
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const std::uint32_t a = ring[i], b = ring[(i + 1) % ring.size()];
        EXPECT_TRUE(std::any_of(
            m.triangles.begin(), m.triangles.end(),
            [&](const auto& t) {
            return std::count(t.begin(), t.end(), 4u) && std::count(t.begin(), t.end(), a) &&
                   std::count(t.begin(), t.end(), b);
            }))
            << a << " " << b;
    }
    EXPECT_THROW(he.oneRing(6), std::out_of_range);
}

TEST(HalfEdgeMesh, ThirdTriangleOnAnEdgeIsRefusedAndListedAndABowTieVertexIsNamed) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {-1, 0, 0}, {-1, 1, 0}, {0, 0, 0}};
    // Triangles 0, 1 share edge 0-1; triangle 2 is a fin on it; triangle 3 repeats a corner;
    // triangle 4 touches the others at vertex 0 only (a bow tie).
    m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {2, 2, 1}, {0, 5, 6}};
    HalfEdgeMesh he(m);
    EXPECT_EQ(he.refusedTriangles(), (std::vector<std::uint32_t>{2}));
    EXPECT_EQ(he.degenerateTriangles(), (std::vector<std::uint32_t>{3}));
    EXPECT_EQ(he.triangleCount(), 3u);
    EXPECT_EQ(he.nonManifoldVertices(), (std::vector<std::uint32_t>{0}));
    m.triangles.push_back({0, 1, 9});
    try {
        HalfEdgeMesh bad(m);
        ADD_FAILURE() << "a triangle with vertex 9 of 8 was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "triangle 5 uses vertex 9 of 8");
    }
}

TEST(HalfEdgeMesh, TwoClosedTetrahedraPinchedAtAVertexShowNoHole) {
    // Closed surfaces touching at vertex 0: every edge used twice, so no hole; the second
    // tetrahedron's triangles at vertex 0 cannot join the first's closed fan.
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
    m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
    ASSERT_EQ(soma::geometry::countOpenEdges(soma::geometry::countEdgeUses(m.triangles)).boundary, 0u);
    HalfEdgeMesh he(m);
    EXPECT_EQ(he.refusedTriangles(), (std::vector<std::uint32_t>{4, 5, 6}));
    EXPECT_TRUE(he.boundaryLoops().empty());
}

TEST(HalfEdgeMesh, DecimatedSphereKeepsItsVerticesOnTheSphereAndItsTrianglesNearIt) {
    const double r = 0.1;
    Mesh sphere = uvSphere(r, 100, 200); // 19,802 vertices
    sphere.labels.resize(sphere.vertexCount());
    for (std::size_t v = 0; v < sphere.vertexCount(); ++v) sphere.labels[v] = std::int32_t(v);
    soma::geometry::DecimateOptions o;
    o.targetVertices = 2000;
    Mesh out = soma::geometry::decimate(sphere, o);
    EXPECT_LE(out.vertexCount(), 2000u);
    EXPECT_GE(out.vertexCount(), 1900u);
    // A subset of the input's vertices, each with its own attributes.
    for (std::size_t v = 0; v < out.vertexCount(); ++v)
        EXPECT_EQ(out.positions[v], sphere.positions[std::size_t(out.labels[v])]);
    // Closed still (no hole opened, no edge used three times), and the triangles near the
    // sphere: ~2,000 vertices on 0.126 m^2 leave equilateral triangles of edge e = 8.5 mm, whose
    // centroids sag e^2 / (6 r) = 0.12 mm. Random candidates leave the triangles less even: the
    // default's mean is bounded at 2.5 times that and its worst at a 3 cm triangle's 1.5 mm; the
    // exact priority order keeps the mean under 0.2 mm and all under 1 mm (a 2.4 cm triangle).
    soma::geometry::OpenEdges open = soma::geometry::countOpenEdges(soma::geometry::countEdgeUses(out.triangles));
    EXPECT_EQ(open.boundary, 0u);
    EXPECT_EQ(open.nonManifold, 0u);
    auto sag = [&](const Mesh& m, double* mean) {
        double worst = 0, sum = 0;
        for (const auto& t : m.triangles) {
            auto c = soma::io::triangleCentroid(m, t);
            const double d = r - std::sqrt(double(c[0]) * c[0] + double(c[1]) * c[1] + double(c[2]) * c[2]);
            worst = std::max(worst, d), sum += d;
        }
        *mean = sum / double(m.triangleCount());
        return worst;
    };
    double mean = 0;
    EXPECT_LT(sag(out, &mean), 0.0015);
    EXPECT_LT(mean, 0.0003);
    o.multipleChoice = false;
    EXPECT_LT(sag(soma::geometry::decimate(sphere, o), &mean), 0.001);
    EXPECT_LT(mean, 0.0002);
}

TEST(HalfEdgeMesh, DecimationKeepsAHolesOutlineExactlyWhenBoundariesAreKept) {
    Mesh sheet = grid(40, 0.0025, [](int i, int j) { return i >= 12 && i < 28 && j >= 12 && j < 28; });
    soma::geometry::DecimateOptions o;
    o.targetVertices = 200;
    o.maxNormalDeviation = 0;
    Mesh out = soma::geometry::decimate(sheet, o);
    std::vector<BoundaryLoop> before = HalfEdgeMesh(sheet).boundaryLoops(), after = HalfEdgeMesh(out).boundaryLoops();
    ASSERT_EQ(after.size(), 2u);
    for (int k = 0; k < 2; ++k) {
        EXPECT_NEAR(after[k].perimeter, before[k].perimeter, 1e-6);
        EXPECT_NEAR(after[k].span, before[k].span, 1e-6);
    }
    EXPECT_LT(out.vertexCount(), sheet.vertexCount());
    for (const auto& p : out.positions) EXPECT_EQ(p[2], 0.f);
    EXPECT_THROW(soma::geometry::decimate(sheet, {0}), std::invalid_argument);
}

} // namespace
