// OFF (plain, COFF, NOFF), STL (ASCII, binary, welding) and XYZ point clouds.

#include "tests/io/io_test_util.h"

#include <cmath>
#include <cstring>

namespace soma::io::test {
namespace {

const std::string offSquare = "OFF\n# a square\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";

TEST(OffReader, ReadsPlainOffAndTriangulatesQuads) {
    const Mesh m = readMesh(writeFile("square.off", offSquare));
    EXPECT_EQ(m.vertexCount(), 4u);
    EXPECT_EQ(m.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
}

TEST(OffReader, ReadsCoffColoursAsGrayAndNoffNormals) {
    const Mesh c = readMesh(writeFile("c.off", "COFF 3 1 0\n0 0 0 255 255 255 255\n1 0 0 0 0 0 255\n"
                                               "0 1 0 255 0 0 255\n3 0 1 2 10 20 30\n"));
    ASSERT_EQ(c.gray.size(), 3u);
    EXPECT_NEAR(c.gray[0], 1.0f, 1e-6);
    EXPECT_NEAR(c.gray[2], 0.299f, 1e-6);
    const Mesh n = readMesh(writeFile("n.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"));
    EXPECT_EQ(n.normals, (std::vector<Vec3f>{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}));
}

TEST(OffReaderErrors, HeaderCountsThatLieAreCaught) {
    expectReadError("fewer.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n",
                    {"vertex 4: expected 3 coordinates, found end of file"});
    expectReadError("more.off", offSquare + "3 0 1 2\n", {"more.off:9: ", "after the last face"});
    expectReadError("noface.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n", {"face 0: ", "found end of file"});
}

TEST(OffReaderErrors, BadFacesAndHeadersAreNamed) {
    expectReadError("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                    {"range.off:6: ", "face 0: index '3' out of range (file has 3 vertices)"});
    expectReadError("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n",
                    {"short.off:6: ", "face 0: expected at least 3 vertex indices"});
    expectReadError("magic.off", "PLY\n", {"not an OFF file"});
    expectReadError("counts.off", "OFF\nthree 1 0\n", {"counts.off:2: ", "vertex count"});
    expectReadError("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", {"nan.off:4: ", "non-finite"});
}

std::string asciiStlSquare() {
    return "solid square\n"
           "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 1 1 0\n"
           "    endloop\n  endfacet\n"
           "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 1 0\n      vertex 0 1 -0\n"
           "    endloop\n  endfacet\n"
           "endsolid square\n";
}

TEST(StlReader, ReadsAsciiAndWeldsIdenticalCorners) {
    const Mesh m = readMesh(writeFile("square.stl", asciiStlSquare()));
    EXPECT_EQ(m.vertexCount(), 4u);
    EXPECT_EQ(m.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
}

TEST(StlWriter, BinaryRoundTripKeepsGeometryAndWeldsOnlyExactDuplicates) {
    Mesh m;
    const float nearlyOne = std::nextafter(1.0f, 2.0f);
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {nearlyOne, 0, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 2, 1}};
    const std::string path = scratchPath("square_out.stl");
    writeMesh(path, m);
    const Mesh back = readMesh(path);
    EXPECT_EQ(back.positions, m.positions) << "first-appearance order equals the original order here";
    EXPECT_EQ(back.triangles, m.triangles);
}

TEST(StlReader, BinaryFileWhoseHeaderStartsWithSolidIsReadAsBinary) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    std::string bytes = writeMeshToMemory("x.stl", m);
    std::memcpy(bytes.data(), "solid fooled you", 16);
    EXPECT_EQ(readMesh(writeFile("solid_binary.stl", bytes)).triangles, m.triangles);
}

TEST(StlReaderErrors, BinarySizeMustMatchTriangleCount) {
    std::string bytes(80, ' ');
    const std::uint32_t count = 100;
    bytes.append(reinterpret_cast<const char*>(&count), 4);
    bytes.resize(3000, '\0');
    expectReadError("size.stl", bytes, {"binary STL declares 100 triangles (5084 bytes) but file has 3000 bytes"});
    expectReadError("tiny.stl", "abc", {"84-byte header, file has 3 bytes"});
}

TEST(StlReaderErrors, TruncatedBinaryFileWhoseHeaderSaysSolidGetsTheSizeError) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 1}};
    std::string bytes = writeMeshToMemory("x.stl", m);
    std::memcpy(bytes.data(), "solid body", 10);
    bytes.resize(bytes.size() - 7);
    expectReadError("solid_trunc.stl", bytes, {"binary STL declares 2 triangles (184 bytes) but file has 177 bytes"});
}

TEST(StlReaderErrors, TruncatedAsciiNamesFacet) {
    std::string text = asciiStlSquare();
    text.resize(text.find("vertex 1 1 0", 150) + 9);
    expectReadError("trunc.stl", text, {"facet 1: expected 3 vertex coordinates, found end of file"});
    expectReadError("nosolid.stl", "solid x\nendsolid x\n", {"no facets"});
    expectReadError("word.stl", "solid x\n facet normal 0 0 1\n outer lop\n", {"word.stl:3: ", "expected 'loop'"});
}

TEST(XyzReader, ReadsPointsWithAndWithoutNormals) {
    const Mesh p = readMesh(writeFile("p.xyz", "# scanner export\n1 2 3\n\n4 5 6\n"));
    EXPECT_EQ(p.positions, (std::vector<Vec3f>{{1, 2, 3}, {4, 5, 6}}));
    EXPECT_TRUE(p.normals.empty());
    const Mesh n = readMesh(writeFile("n.xyz", "1 2 3 0 0 1\r\n4 5 6 1 0 0\r\n"));
    EXPECT_EQ(n.normals, (std::vector<Vec3f>{{0, 0, 1}, {1, 0, 0}}));
    EXPECT_TRUE(n.isPointCloud());
}

TEST(XyzReaderErrors, InconsistentOrMalformedLinesAreNamed) {
    expectReadError("cut.xyz", "1 2 3 0 0 1\n4 5 6 1 0\n", {"cut.xyz:2: ", "point 1: expected 6 values, found 5"});
    expectReadError("two.xyz", "1 2\n", {"two.xyz:1: ", "expected 3 or 6 values"});
    expectReadError("word.xyz", "1 2 3\n1 x 3\n", {"word.xyz:2: ", "found 'x'"});
    expectReadError("blank.xyz", "\n# only a comment\n", {"no vertices"});
}

} // namespace
} // namespace soma::io::test
