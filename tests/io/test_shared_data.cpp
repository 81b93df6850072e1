// Real body meshes from ../shared/data (MakeHuman, SMPL). Skipped with a message when the
// shared data are absent, as in a user's fresh clone.

#include "tests/io/io_test_util.h"

#include <algorithm>
#include <map>
#include <utility>

namespace soma::io::test {
namespace {

std::string sharedFile(const std::string& relative) {
    const std::string path = std::string(SOMA_SHARED_DATA) + "/" + relative;
    return std::filesystem::exists(path) ? path : "";
}

#define REQUIRE_SHARED(var, relative)                                                                                  \
    const std::string var = sharedFile(relative);                                                                      \
    if (var.empty()) GTEST_SKIP() << "shared data absent: " << SOMA_SHARED_DATA << "/" << relative

/// Closed = every undirected edge is shared by exactly two triangles.
bool isClosed(const Mesh& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const Triangle& t : m.triangles)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t[k], b = t[(k + 1) % 3];
            ++edges[{std::min(a, b), std::max(a, b)}];
        }
    return std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; });
}

float extent(const Mesh& m, int axis) {
    const auto [lo, hi] = std::minmax_element(m.positions.begin(), m.positions.end(),
                                              [axis](const Vec3f& a, const Vec3f& b) { return a[axis] < b[axis]; });
    return (*hi)[axis] - (*lo)[axis];
}

TEST(SharedData, MakeHumanBodyGroupIsAClosedBodyOfKnownStature) {
    REQUIRE_SHARED(path, "makehuman/base.obj");
    ReadOptions options;
    options.units = LengthUnit::Decimetre;
    options.up = UpAxis::Y;
    options.objGroups = {"body"};
    const Mesh body = readMesh(path, options);
    EXPECT_EQ(body.vertexCount(), 13380u);
    EXPECT_TRUE(isClosed(body));
    EXPECT_NEAR(extent(body, 2), 1.666, 0.002);
    EXPECT_NO_THROW(checkBodyExtent(body, options.units, path));
}

TEST(SharedData, SmplManIsYUpInMetres) {
    REQUIRE_SHARED(path, "smpl/human_man.obj");
    ReadOptions options;
    options.up = UpAxis::Y; // the file's y runs from 0 to 1.79: y up
    const Mesh man = readMesh(path, options);
    EXPECT_EQ(man.vertexCount(), 6890u);
    EXPECT_EQ(man.triangleCount(), 13776u);
    EXPECT_NEAR(extent(man, 2), 1.791, 0.002);
    EXPECT_NO_THROW(checkBodyExtent(man, options.units, path));
}

TEST(SharedData, MakeHumanReadAsMetresIsFlaggedWithTheFittingUnit) {
    REQUIRE_SHARED(path, "makehuman/base.obj");
    ReadOptions options;
    options.up = UpAxis::Y;
    options.objGroups = {"body"};
    const Mesh body = readMesh(path, options);
    try {
        checkBodyExtent(body, LengthUnit::Metre, path);
        FAIL() << "16.66 m accepted as a body";
    } catch (const MeshIoError& e) {
        EXPECT_NE(std::string(e.what()).find("with units dm it would be 1.666 m"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace soma::io::test
