// Errors common to every format: missing, empty and unknown files, non-finite handling, writers.

#include "tests/io/io_test_util.h"

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>

namespace soma::io::test {
namespace {

class RemoveScratchDir : public ::testing::Environment {
    void TearDown() override { std::filesystem::remove_all(scratchDir()); }
};
const auto* const removeScratchDir = ::testing::AddGlobalTestEnvironment(new RemoveScratchDir);

TEST(MeshIoErrors, EmptyFileOfEveryFormatIsRejected) {
    for (const char* name : {"e.ply", "e.obj", "e.off", "e.stl", "e.xyz"}) expectReadError(name, "", {"empty file"});
}

TEST(MeshIoErrors, UnknownExtensionAndMissingFileAreNamed) {
    expectReadError("scan.abc", "whatever", {"unknown mesh file extension 'abc'", ".ply"});
    const std::string missing = scratchPath("does_not_exist.ply");
    EXPECT_EQ(readError(missing).rfind(missing + ": cannot open", 0), 0u);
}

TEST(MeshIoErrors, AFolderIsNamedAsUnreadable) {
    const std::string folder = scratchPath("folder.ply");
    std::filesystem::create_directories(folder);
    const std::string message = readError(folder);
    EXPECT_EQ(message.rfind(folder + ": ", 0), 0u) << message;
    EXPECT_NE(message.find("read error"), std::string::npos) << message;
}

TEST(MeshIo, ReadsAMeshThroughAPipe) {
    // A pipe cannot be mapped; it is read into memory instead.
    const std::string bytes = writeMeshToMemory("t.ply", attributedTetrahedron());
    const std::string fifo = scratchPath("pipe.ply");
    std::filesystem::remove(fifo);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << bytes; });
    Mesh m;
    try {
        m = readMesh(fifo);
    } catch (...) {
        ::close(::open(fifo.c_str(), O_RDONLY | O_NONBLOCK)); // lets the writer finish
        writer.join();
        throw;
    }
    writer.join();
    expectSameMesh(m, attributedTetrahedron());
}

TEST(MeshIoErrors, ExtensionIsCaseInsensitive) {
    EXPECT_EQ(readMesh(writeFile("UPPER.XYZ", "1 2 3\n")).vertexCount(), 1u);
}

TEST(MeshIoErrors, GroupsOnANonObjFileAreRejected) {
    ReadOptions options;
    options.objGroups = {"body"};
    expectReadError("g.xyz", "1 2 3\n", {"only OBJ files have groups"}, options);
}

TEST(NonFiniteVertices, AreDroppedWithTheirFacesAndAWarningWhenAsked) {
    std::ostringstream log;
    auto logger = std::make_shared<spdlog::logger>("capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
    auto previous = spdlog::default_logger();
    spdlog::set_default_logger(logger);

    ReadOptions options;
    options.dropNonFinite = true;
    const std::string obj = "v 0 0 0\nv nan 0 0\nv 1 0 0\nv 0 1 0\nv inf 1 1\nf 1 3 4\nf 1 2 3\nf 5 3 4\n";
    const Mesh m = readMesh(writeFile("nan.obj", obj), options);
    spdlog::set_default_logger(previous);

    EXPECT_EQ(m.positions, (std::vector<Vec3f>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
    EXPECT_EQ(m.triangles, (std::vector<Triangle>{{0, 1, 2}}));
    EXPECT_NE(log.str().find("nan.obj: dropped 2 vertices with non-finite coordinates and 2 triangles"),
              std::string::npos)
        << log.str();
}

TEST(NonFiniteVertices, FailWithTheLineByDefault) {
    expectReadError("nan2.obj", "v 0 0 0\nv nan 0 0\nv 1 0 0\nf 1 2 3\n", {"nan2.obj:2: vertex: non-finite"});
}

TEST(NonFiniteVertices, DroppingEveryVertexLeavesNoMeshAndFails) {
    ReadOptions options;
    options.dropNonFinite = true;
    expectReadError("allnan.xyz", "nan 0 0\n", {"no vertices"}, options);
}

TEST(MeshWriterErrors, InconsistentMeshesAndUnknownFormatsAreRefused) {
    Mesh m = attributedTetrahedron();
    m.gray.pop_back();
    EXPECT_THROW(writeMesh(scratchPath("bad.ply"), m), MeshIoError);
    Mesh badIndex = attributedTetrahedron();
    badIndex.triangles[0][1] = 4;
    EXPECT_THROW(writeMesh(scratchPath("bad.obj"), badIndex), MeshIoError);
    EXPECT_THROW(writeMesh(scratchPath("t.off"), attributedTetrahedron()), MeshIoError);
    Mesh cloud;
    cloud.positions = {{0, 0, 0}};
    EXPECT_THROW(writeMesh(scratchPath("cloud.stl"), cloud), MeshIoError);
    EXPECT_THROW(writeMesh(scratchPath("empty.ply"), Mesh{}), MeshIoError);
}

TEST(MeshWriterErrors, ARefusedMeshLeavesTheExistingFileAsItWas) {
    const std::string path = scratchPath("kept.ply");
    writeMesh(path, attributedTetrahedron());
    Mesh bad = attributedTetrahedron();
    bad.labels.pop_back();
    EXPECT_THROW(writeMesh(path, bad), MeshIoError);
    expectSameMesh(readMesh(path), attributedTetrahedron());
}

} // namespace
} // namespace soma::io::test
