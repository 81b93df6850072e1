// OBJ: corner forms, relative indices, polygons, groups, and errors with line numbers.

#include "tests/io/io_test_util.h"

namespace soma::io::test {
namespace {

const std::string cube = "# unit cube in two groups\n"
                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                         "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
                         "g bottom\nf 1/1 4/2 3/3 2/1\n"
                         "g top lid\nf 5/1/1 6/2/1 7/3/1 8/3/1\n"
                         "g sides\nusemtl skin\ns 1\nf 1//1 2//1 6//1 5//1\nf -7 -6 -2 -3\n";

TEST(ObjReader, ReadsEveryCornerFormAndFanTriangulatesQuads) {
    const Mesh m = readMesh(writeFile("cube.obj", cube));
    EXPECT_EQ(m.vertexCount(), 8u);
    ASSERT_EQ(m.triangleCount(), 8u);
    EXPECT_EQ(m.triangles[0], (Triangle{0, 3, 2}));
    EXPECT_EQ(m.triangles[1], (Triangle{0, 2, 1}));
}

TEST(ObjReader, ResolvesNegativeIndicesRelativeToVerticesSoFar) {
    const Mesh m = readMesh(writeFile("cube_rel.obj", cube));
    EXPECT_EQ(m.triangles[6], (Triangle{1, 2, 6})); // f -7 -6 -2 with 8 vertices defined
    EXPECT_EQ(m.triangles[7], (Triangle{1, 6, 5}));
}

TEST(ObjReader, PolygonsBecomeFans) {
    const Mesh m = readMesh(writeFile("penta.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 2 0\nv 0 1 0\nf 1 2 3 4 5\n"));
    EXPECT_EQ(m.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
}

TEST(ObjReader, GroupSelectionKeepsOnlyTheirFacesAndReindexesVertices) {
    ReadOptions options;
    options.objGroups = {"lid"};
    const Mesh lid = readMesh(writeFile("cube_g.obj", cube), options);
    EXPECT_EQ(lid.positions, (std::vector<Vec3f>{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}));
    EXPECT_EQ(lid.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));

    options.objGroups = {"bottom", "sides"};
    const Mesh rest = readMesh(writeFile("cube_g2.obj", cube), options);
    EXPECT_EQ(rest.vertexCount(), 7u) << "vertex 8 is used by the lid only";
    EXPECT_EQ(rest.triangleCount(), 6u);
}

TEST(ObjReader, VertexColoursBecomeGray) {
    const Mesh m = readMesh(writeFile("colour.obj", "v 0 0 0 1 1 1\nv 1 0 0 0 0 0\nv 0 1 0 1 0 0\nf 1 2 3\n"));
    ASSERT_EQ(m.gray.size(), 3u);
    EXPECT_NEAR(m.gray[0], 1.0f, 1e-6);
    EXPECT_NEAR(m.gray[2], 0.299f, 1e-6);
}

TEST(ObjWriter, RoundTripsPositionsAndTrianglesExactly) {
    Mesh m = attributedTetrahedron();
    m.positions[1] = {0.1f, 1.0f / 3.0f, -123456.789f};
    const std::string path = scratchPath("tet.obj");
    writeMesh(path, m);
    const Mesh back = readMesh(path);
    EXPECT_EQ(back.positions, m.positions);
    EXPECT_EQ(back.triangles, m.triangles);
}

TEST(ObjReaderErrors, UnknownGroupListsTheGroupsThatExist) {
    ReadOptions options;
    options.objGroups = {"body"};
    expectReadError("groups.obj", cube, {"no group 'body'", "bottom, lid, sides, top"}, options);
}

TEST(ObjReaderErrors, FaceIndexOutOfRangeNamesLineAndVertexCount) {
    expectReadError("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9001\n",
                    {"range.obj:5: ", "face vertex index 9001 out of range (3 vertices defined"});
}

TEST(ObjReaderErrors, BadCornersAreNamed) {
    expectReadError("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", {"zero.obj:4: ", "index 0 is invalid"});
    expectReadError("vt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/5 2/1 3/1\n", {"vt.obj:4: ", "texture index 5"});
    expectReadError("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", {"neg.obj:4: ", "index -4 out of range"});
    expectReadError("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", {"two.obj:3: ", "face has 2 vertices"});
    expectReadError("junk.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", {"junk.obj:4: ", "found 'x'"});
}

TEST(ObjReaderErrors, TruncatedOrMalformedVertexNamesLine) {
    expectReadError("short.obj", "v 0 0 0\nv 1 0", {"short.obj:2: ", "vertex 2: expected 3 coordinates"});
    expectReadError("abc.obj", "v 0 0 0\nv 1 abc 0\n", {"abc.obj:2: ", "vertex 2: expected a number, found 'abc'"});
    expectReadError("inf.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n", {"inf.obj:2: ", "non-finite"});
}

TEST(ObjReaderErrors, FileWithoutVerticesIsRejected) {
    expectReadError("comments.obj", "# nothing here\nmtllib a.mtl\n", {"no vertices"});
}

} // namespace
} // namespace soma::io::test
