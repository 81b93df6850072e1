#pragma once
// Helpers for the io tests: scratch files and checks on error messages.

#include "io/mesh_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include <unistd.h>

namespace soma::io::test {

/// A per-process scratch folder, so parallel ctest runs do not collide (removed at exit).
inline std::filesystem::path scratchDir() {
    return std::filesystem::temp_directory_path() / ("soma_io_tests_" + std::to_string(::getpid()));
}

inline std::string scratchPath(const std::string& name) {
    std::filesystem::create_directories(scratchDir());
    return (scratchDir() / name).string();
}

inline std::string writeFile(const std::string& name, const std::string& bytes) {
    const std::string path = scratchPath(name);
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

/// The message of the MeshIoError that reading `path` throws ("" if it does not throw).
inline std::string readError(const std::string& path, const ReadOptions& options = {}) {
    try {
        readMesh(path, options);
    } catch (const MeshIoError& e) {
        return e.what();
    }
    return "";
}

/// Reading must fail with a message that starts with the path and contains every fragment
/// (the element and what was expected).
inline void expectReadError(const std::string& name, const std::string& bytes,
                            std::initializer_list<const char*> fragments, const ReadOptions& options = {}) {
    const std::string path = writeFile(name, bytes);
    const std::string message = readError(path, options);
    ASSERT_FALSE(message.empty()) << name << " was read without error";
    EXPECT_EQ(message.rfind(path, 0), 0u) << "message does not start with the path: " << message;
    for (const char* fragment : fragments)
        EXPECT_NE(message.find(fragment), std::string::npos) << "'" << fragment << "' missing in: " << message;
}

/// A unit tetrahedron with every kind of attribute, for round trips.
inline Mesh attributedTetrahedron() {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    m.normals = {{-0.577f, -0.577f, -0.577f}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.gray = {0.0f, 0.25f, 0.5f, 1.0f};
    m.labels = {-1, 0, 7, 2147483647};
    m.scalars["curvature"] = {0.1f, -2.5f, 3e-8f, 1e30f};
    m.scalars["mapt"] = {1, 2, 3, 4};
    return m;
}

inline void expectSameMesh(const Mesh& a, const Mesh& b) {
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.normals, b.normals);
    EXPECT_EQ(a.gray, b.gray);
    EXPECT_EQ(a.labels, b.labels);
    EXPECT_EQ(a.scalars, b.scalars);
}

} // namespace soma::io::test

namespace soma::io::test {

/// The real meshes of other people (SCAPE, SHREC'07; ../shared/data/real/README.md):
/// $SOMA_REAL_DATA, else ~/.cache/somagraph/real; "" when neither holds them.
inline std::string realDataDir() {
    namespace fs = std::filesystem;
    if (const char* env = std::getenv("SOMA_REAL_DATA"); env && fs::is_directory(fs::path(env) / "scape")) return env;
    if (const char* home = std::getenv("HOME");
        home && fs::is_directory(fs::path(home) / ".cache/somagraph/real/scape"))
        return (fs::path(home) / ".cache/somagraph/real").string();
    return {};
}

#define REQUIRE_REAL_DATA(var)                                                                                         \
    const std::string var = ::soma::io::test::realDataDir();                                                           \
    if (var.empty())                                                                                                   \
    GTEST_SKIP() << "real meshes absent ($SOMA_REAL_DATA or ~/.cache/somagraph/real): see "                            \
                    "../shared/data/real/README.md"

} // namespace soma::io::test
