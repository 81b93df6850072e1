// Not a standing human: a clear error, or a result flagged unreliable, never silent garbage.
#include "tests/nodes/segment/support.h"

#include "hw/phantoms.h"
#include "io/mesh_io.h"
#include "nodes/segment/body_segmentation.h"

#include <gtest/gtest.h>

using namespace soma;

namespace {

/// Either segmentBody throws a SegmentationError, or it returns a result flagged unreliable.
void expectRejectedOrFlagged(const io::Mesh& mesh, const char* what) {
    try {
        segment::BodySegmentation body = segment::segmentBody(mesh);
        std::printf("  %s: flagged unreliable=%d:", what, int(!body.reliable));
        for (const auto& issue : body.issues) std::printf(" [%s]", issue.c_str());
        std::printf("\n");
        EXPECT_FALSE(body.reliable) << what << " was reported as a reliable body";
    } catch (const segment::SegmentationError& e) {
        std::printf("  %s: error: %s\n", what, e.what());
        EXPECT_FALSE(std::string(e.what()).empty());
    }
}

io::Mesh scaledToHeight(io::Mesh mesh, double height) {
    float lo = 1e9f, hi = -1e9f;
    for (const auto& p : mesh.positions) lo = std::min(lo, p[2]), hi = std::max(hi, p[2]);
    float k = float(height / (hi - lo));
    for (auto& p : mesh.positions) p = {p[0] * k, p[1] * k, (p[2] - lo) * k};
    return mesh;
}

} // namespace

TEST(BadInput, SpheresAreRejected) {
    EXPECT_THROW(segment::segmentBody(hw::sphere(0.3, 5)), segment::SegmentationError);
    expectRejectedOrFlagged(hw::sphere(0.85, 5), "sphere of body height");
}

TEST(BadInput, PointCloudIsRejected) {
    io::Mesh cloud = hw::sphere(0.85, 3);
    cloud.triangles.clear();
    EXPECT_THROW(segment::segmentBody(cloud), segment::SegmentationError);
}

TEST(BadInput, ArmadilloIsRejectedOrFlagged) {
    std::string path = test::sharedData("armadillo/armadillo.obj");
    if (path.empty()) GTEST_SKIP() << "../shared/data/armadillo not found";
    io::ReadOptions options;
    options.up = io::UpAxis::Y;
    io::Mesh armadillo = io::readMesh(path, options);
    expectRejectedOrFlagged(armadillo, "armadillo as read");
    expectRejectedOrFlagged(scaledToHeight(armadillo, 1.7), "armadillo scaled to 1.7 m");
}

TEST(BadInput, UpperBodyOnlyScanIsRejected) {
    auto subject = test::makeHuman();
    if (!subject) GTEST_SKIP() << "../shared/data/makehuman not found";
    io::Mesh upper = subject->mesh, cut;
    float zCut = 0.9f; // m: just below the hips of a 1.67 m body
    std::vector<std::uint32_t> index(upper.positions.size(), UINT32_MAX);
    for (std::size_t i = 0; i < upper.positions.size(); ++i)
        if (upper.positions[i][2] >= zCut)
            index[i] = std::uint32_t(cut.positions.size()), cut.positions.push_back(upper.positions[i]);
    for (const auto& t : upper.triangles)
        if (index[t[0]] != UINT32_MAX && index[t[1]] != UINT32_MAX && index[t[2]] != UINT32_MAX)
            cut.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
    for (auto& p : cut.positions) p[2] -= zCut;
    expectRejectedOrFlagged(cut, "upper body only");
    EXPECT_THROW(segment::segmentBody(cut), segment::SegmentationError);
}

TEST(BadInput, LyingSubjectIsRejected) {
    auto subject = test::makeHuman();
    if (!subject) GTEST_SKIP() << "../shared/data/makehuman not found";
    EXPECT_THROW(segment::segmentBody(test::rotatedAboutX(subject->mesh, 90)), segment::SegmentationError);
    expectRejectedOrFlagged(test::rotatedAboutX(subject->mesh, 35), "subject leaning 35 degrees");
}
