// Edge incidence on meshes whose boundary is known by construction.
#include "geometry/mesh_topology.h"
#include "io/mesh.h"

#include <gtest/gtest.h>

namespace {

using soma::io::Triangle;

// A closed octahedron: 8 faces, 12 edges, each used twice.
std::vector<Triangle> octahedron() {
    // Vertices: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z.
    return {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
}

TEST(MeshTopology, EdgeKeyIgnoresDirection) {
    EXPECT_EQ(soma::geometry::edgeKey(3, 7), soma::geometry::edgeKey(7, 3));
    EXPECT_NE(soma::geometry::edgeKey(3, 7), soma::geometry::edgeKey(3, 8));
}

TEST(MeshTopology, ClosedOctahedronHasNoOpenEdges) {
    soma::geometry::EdgeUses uses = soma::geometry::countEdgeUses(octahedron());
    EXPECT_EQ(uses.size(), 12u);
    soma::geometry::OpenEdges open = soma::geometry::countOpenEdges(uses);
    EXPECT_EQ(open.boundary, 0u);
    EXPECT_EQ(open.nonManifold, 0u);
    EXPECT_EQ(soma::geometry::countBoundaryLoops(uses), 0u);
}

TEST(MeshTopology, TwoRemovedFacesThatShareNoVertexAreTwoHoles) {
    std::vector<Triangle> t = octahedron();
    t.erase(t.begin() + 6); // {3, 1, 5}
    t.erase(t.begin());     // {0, 2, 4}: shares no vertex with the first
    soma::geometry::EdgeUses uses = soma::geometry::countEdgeUses(t);
    EXPECT_EQ(soma::geometry::countOpenEdges(uses).boundary, 6u);
    EXPECT_EQ(soma::geometry::countBoundaryLoops(uses), 2u);
}

TEST(MeshTopology, FinOnAnEdgeIsNonManifold) {
    std::vector<Triangle> t = octahedron();
    t.push_back({0, 2, 6}); // a third face on edge {0, 2}; its two other edges are boundary
    soma::geometry::EdgeUses uses = soma::geometry::countEdgeUses(t);
    soma::geometry::OpenEdges open = soma::geometry::countOpenEdges(uses);
    EXPECT_EQ(open.nonManifold, 1u);
    EXPECT_EQ(open.boundary, 2u);
    EXPECT_EQ(soma::geometry::countBoundaryLoops(uses), 1u);
}

} // namespace

TEST(MeshTopology, RepeatedIndexTriangleHasNoEdges) {
    std::vector<Triangle> t = octahedron();
    t.push_back({0, 2, 2}); // would otherwise make {0, 2} a third use and {2, 2} an edge
    soma::geometry::EdgeUses uses = soma::geometry::countEdgeUses(t);
    EXPECT_EQ(uses.size(), 12u);
    EXPECT_EQ(soma::geometry::countOpenEdges(uses).nonManifold, 0u);
}
