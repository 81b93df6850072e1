// PLY: ASCII and binary of both endians, attributes, polygons, unknown elements, round trips.

#include "tests/io/io_test_util.h"

#include <cstring>
#include <iterator>
#include <limits>

namespace soma::io::test {
namespace {

/// Appends a value in big-endian byte order, the order a SPARC-era scanner would write.
template <class T>
void putBigEndian(std::string& out, T value) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    for (std::size_t i = sizeof(T); i-- > 0;) out.push_back(static_cast<char>(raw[i]));
}

/// A square (two vertices with colour) split into a quad face, written by hand in big endian,
/// with an unknown element holding a list between vertices and faces.
std::string bigEndianSquare() {
    std::string ply = "ply\nformat binary_big_endian 1.0\ncomment by hand\n"
                      "element vertex 4\nproperty double x\nproperty float y\nproperty float z\n"
                      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty short label\n"
                      "element material 1\nproperty list ushort int ids\nproperty float shine\n"
                      "element face 1\nproperty uchar flags\nproperty list ushort uint vertex_index\n"
                      "end_header\n";
    const float corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int i = 0; i < 4; ++i) {
        putBigEndian(ply, double(corners[i][0]));
        putBigEndian(ply, corners[i][1]);
        putBigEndian(ply, 0.5f);
        for (int c = 0; c < 3; ++c) ply.push_back(char(i == 3 ? 255 : 0));
        putBigEndian(ply, std::int16_t(i - 1));
    }
    putBigEndian(ply, std::uint16_t(2));
    putBigEndian(ply, std::int32_t(10)), putBigEndian(ply, std::int32_t(11));
    putBigEndian(ply, 0.75f);
    ply.push_back(char(9));
    putBigEndian(ply, std::uint16_t(4));
    for (std::uint32_t v = 0; v < 4; ++v) putBigEndian(ply, v);
    return ply;
}

TEST(PlyReader, ReadsHandWrittenBigEndianFileWithColourLabelsAndSkippedElement) {
    const Mesh m = readMesh(writeFile("big.ply", bigEndianSquare()));
    ASSERT_EQ(m.vertexCount(), 4u);
    EXPECT_EQ(m.positions[2], (Vec3f{1, 1, 0.5f}));
    EXPECT_EQ(m.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
    EXPECT_EQ(m.labels, (std::vector<std::int32_t>{-1, 0, 1, 2}));
    ASSERT_EQ(m.gray.size(), 4u);
    EXPECT_FLOAT_EQ(m.gray[0], 0.0f);
    EXPECT_NEAR(m.gray[3], 1.0f, 1e-6);
    EXPECT_TRUE(m.scalars.empty()); // "shine" belongs to another element
}

TEST(PlyReader, ReadsAsciiWithNormalsIntensityScalarsAndPolygons) {
    const std::string ply = "ply\r\nformat ascii 1.0\r\nelement vertex 5\r\n"
                            "property float x\r\nproperty float y\r\nproperty float z\r\n"
                            "property float nx\r\nproperty float ny\r\nproperty float nz\r\n"
                            "property uchar intensity\r\nproperty float confidence\r\nproperty list uchar int junk\r\n"
                            "element face 1\r\nproperty list uchar int vertex_indices\r\nproperty float area\r\n"
                            "end_header\r\n"
                            "0 0 0 0 0 1 0 0.5 0\r\n1 0 0 0 0 1 255 1.5 2 7 8\r\n"
                            "1 1 0 0 0 1 51 2.5 1 4\r\n0.5 1.5 0 0 0 1 0 3.5 0\r\n0 1 0 0 0 1 0 4.5 0\r\n"
                            "5 0 1 2 3 4 0.25\r\n";
    const Mesh m = readMesh(writeFile("ascii.ply", ply));
    ASSERT_EQ(m.vertexCount(), 5u);
    EXPECT_EQ(m.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
    EXPECT_EQ(m.normals[1], (Vec3f{0, 0, 1}));
    EXPECT_FLOAT_EQ(m.gray[1], 1.0f);
    EXPECT_FLOAT_EQ(m.gray[2], 0.2f);
    ASSERT_EQ(m.scalars.count("confidence"), 1u);
    EXPECT_EQ(m.scalars.at("confidence"), (std::vector<float>{0.5f, 1.5f, 2.5f, 3.5f, 4.5f}));
}

TEST(PlyReader, ReadsPointCloudWithoutFaceElement) {
    const Mesh m = readMesh(writeFile("cloud.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                                   "property float y\nproperty float z\nend_header\n1 2 3\n4 5 6\n"));
    EXPECT_TRUE(m.isPointCloud());
    EXPECT_EQ(m.positions, (std::vector<Vec3f>{{1, 2, 3}, {4, 5, 6}}));
}

TEST(PlyWriter, RoundTripsEveryAttributeBitForBit) {
    Mesh original = attributedTetrahedron();
    original.positions[1] = {-0.0f, 1e-40f, 3.4e38f}; // negative zero, a denormal, near max
    const std::string path = scratchPath("roundtrip.ply");
    writeMesh(path, original);
    expectSameMesh(readMesh(path), original);
}

/// A grid of quads big enough that every writer hands its bytes on in several chunks.
Mesh largeAttributedGrid(int side) {
    Mesh m;
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            m.positions.push_back({x * 0.001f, y * 0.001f, float(x ^ y) * 1e-6f});
            m.normals.push_back({0, 0, 1});
            m.gray.push_back(float((x * y) % 256) / 255.0f);
            m.labels.push_back(x % 7);
            m.scalars["noise_sd"].push_back(float(y) * 1e-5f);
        }
    for (int y = 0; y + 1 < side; ++y)
        for (int x = 0; x + 1 < side; ++x) {
            const std::uint32_t v = std::uint32_t(y * side + x), up = v + std::uint32_t(side);
            m.triangles.push_back({v, v + 1, up + 1});
            m.triangles.push_back({v, up + 1, up});
        }
    return m;
}

TEST(MeshWriter, FilesWrittenInChunksHaveTheBytesOfTheInMemoryEncoding) {
    const Mesh grid = largeAttributedGrid(300); // PLY 4.4 MB, OBJ about 8 MB, STL 8.9 MB
    for (const char* name : {"grid.ply", "grid.obj", "grid.stl"}) {
        const std::string path = scratchPath(name);
        writeMesh(path, grid);
        std::ifstream in(path, std::ios::binary);
        const std::string onDisk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::string inMemory = writeMeshToMemory(path, grid);
        EXPECT_GT(inMemory.size(), 4u << 20) << name;
        EXPECT_TRUE(onDisk == inMemory) << name << ": " << onDisk.size() << " vs " << inMemory.size() << " bytes";
    }
    expectSameMesh(readMesh(scratchPath("grid.ply")), grid);
}

TEST(PlyWriter, LittleAndBigEndianFilesReadTheSame) {
    const Mesh big = readMesh(writeFile("big2.ply", bigEndianSquare()));
    const std::string path = scratchPath("little.ply");
    writeMesh(path, big);
    expectSameMesh(readMesh(path), big);
}

TEST(PlyWriter, RoundTripsPointCloudWithNormals) {
    Mesh cloud;
    cloud.positions = {{1, 2, 3}, {4, 5, 6}};
    cloud.normals = {{0, 0, 1}, {1, 0, 0}};
    const std::string path = scratchPath("cloud_out.ply");
    writeMesh(path, cloud);
    expectSameMesh(readMesh(path), cloud);
}

TEST(PlyWriter, RefusesScalarNamesThatWouldReadBackAsSomethingElse) {
    Mesh m = attributedTetrahedron();
    m.scalars["nx"] = {1, 2, 3, 4};
    EXPECT_THROW(writeMesh(scratchPath("reserved.ply"), m), MeshIoError);
    Mesh noGray = attributedTetrahedron();
    noGray.gray.clear();
    noGray.scalars["quality"] = {1, 2, 3, 4};
    EXPECT_THROW(writeMesh(scratchPath("quality.ply"), noGray), MeshIoError);
}

const std::string asciiHeader3 =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(PlyReaderErrors, TruncatedAsciiVertexNamesVertexAndProperty) {
    expectReadError("trunc.ply", asciiHeader3 + "0 0 0\n1 0 0\n0 1",
                    {"trunc.ply:12: ", "vertex 2: property 'z'", "found end of file"});
}

TEST(PlyReaderErrors, FaceIndexOutOfRangeNamesFaceAndVertexCount) {
    expectReadError("range.ply", asciiHeader3 + "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n",
                    {"face 0", "index 9 out of range (file has 3 vertices)"});
}

TEST(PlyReaderErrors, FaceWithTwoCornersIsRejected) {
    expectReadError("two.ply", asciiHeader3 + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", {"face 0", "2 vertices"});
}

TEST(PlyReaderErrors, HeaderCountTooSmallLeavesDataBehind) {
    expectReadError("toosmall.ply", asciiHeader3 + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n",
                    {"after the last element"});
    Mesh m = attributedTetrahedron();
    std::string bytes = writeMeshToMemory("x.ply", m) + std::string(5, '\0');
    expectReadError("toosmall_bin.ply", bytes, {"5 bytes after the last element"});
}

TEST(PlyReaderErrors, BinaryHeaderThatLiesAboutCountsFailsBeforeReading) {
    std::string bytes = writeMeshToMemory("x.ply", attributedTetrahedron());
    const std::string from = "element vertex 4\n", to = "element vertex 4000000000\n";
    bytes.replace(bytes.find(from), from.size(), to);
    expectReadError("lies.ply", bytes, {"declares 4000000000 vertex elements", "bytes of data are left"});
}

TEST(PlyReaderErrors, TruncatedBinaryFaceNamesFace) {
    std::string bytes = writeMeshToMemory("x.ply", attributedTetrahedron());
    bytes.resize(bytes.size() - 3);
    expectReadError("trunc_bin.ply", bytes, {"face"});
}

TEST(PlyReaderErrors, MalformedHeadersAreNamed) {
    expectReadError("noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", {"no end_header"});
    expectReadError("magic.ply", "plx\n", {"not a PLY file"});
    expectReadError("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flt x\nend_header\n",
                    {"type.ply:4:", "unknown property type 'flt'"});
    expectReadError("noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
                    {"vertex element lacks"});
    expectReadError("nofmt.ply", "ply\nelement vertex 1\nend_header\n", {"no format line"});
}

TEST(PlyReaderErrors, NonFiniteAsciiCoordinateNamesTheLine) {
    expectReadError("nan_ascii.ply", asciiHeader3 + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
                    {"nan_ascii.ply:11: vertex: non-finite coordinate"});
}

TEST(PlyReaderErrors, NonFiniteCoordinateNamesVertex) {
    std::string bytes = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n";
    const float xyz[3] = {0, std::numeric_limits<float>::quiet_NaN(), 0};
    bytes.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    expectReadError("nan.ply", bytes, {"vertex 0: non-finite coordinate"});
}

} // namespace
} // namespace soma::io::test
