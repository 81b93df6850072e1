// The built-in parametric body (hw/subjects) in the poses where curve skeletons fail: arms
// touching the trunk, legs touching. Truth labels come from the implicit body's own parts.
#include "hw/subjects/body.h"
#include "nodes/segment/body_segmentation.h"
#include "nodes/segment/frame_table.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <utility>

using namespace soma;

namespace {

class BuiltinPose : public ::testing::TestWithParam<const char*> {};

} // namespace

TEST_P(BuiltinPose, LimbsAndTrunkAgreeWithTheBodysParts) {
    auto start = std::chrono::steady_clock::now();
    hw::BodyMeshOptions options;
    options.voxel = 0.006;
    hw::Subject subject = hw::makeBodySubject(hw::bodyPreset("female-obese"), hw::posePreset(GetParam()), options);
    double meshing = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    segment::BodySegmentation body = segment::segmentBody(subject.mesh);
    std::vector<double> agree = segment::labelAgreement(subject.mesh.labels, body.labels);
    std::printf("  female-obese %s (%zu vertices, meshed in %.1f s): trunk %.3f arm L %.3f R %.3f leg L %.3f R %.3f head %.3f reliable %d\n",
                GetParam(), subject.mesh.vertexCount(), meshing, agree[2], agree[3], agree[4], agree[5], agree[6], agree[1],
                int(body.reliable));
    for (const auto& issue : body.issues) std::printf("    issue: %s\n", issue.c_str());
    for (const auto& [name, p] : body.landmarks)
        if (name == "crotch" || name.rfind("leg_attachment", 0) == 0 || name.rfind("axilla", 0) == 0)
            std::printf("    %s at (%.3f, %.3f, %.3f)\n", name.c_str(), p.x(), p.y(), p.z());
    for (const auto& l : subject.landmarks)
        if (l.name == "crotch") std::printf("    truth crotch at (%.3f, %.3f, %.3f)\n", l.position.x(), l.position.y(), l.position.z());
    EXPECT_GE(agree[segment::kTrunk], 0.90);
    for (int p = segment::kArmLeft; p <= segment::kLegRight; ++p) EXPECT_GE(agree[p], 0.85) << segment::partName(p);
}

INSTANTIATE_TEST_SUITE_P(Poses, BuiltinPose, ::testing::Values("arms-relaxed", "arms-touching", "legs-touching"),
                         [](const auto& info) {
                             std::string name = info.param;
                             for (char& c : name) if (c == '-') c = '_';
                             return name;
                         });

// Where the thighs touch, one section loop holds both legs and the mesh runs across the contact,
// so a geodesic front from one leg's root could take part of the other thigh (subject s22 of
// docs/validation.md). Each leg must keep at least 90% of its own vertices and give at most 1%
// to the other leg (measured with segment.body 3: 0.917 / 0.918 and 0.16% for the obese female,
// 0.930 / 0.932 and 0.15% for the obese male legs touching, 0.952-0.956 and 0 arms relaxed, at 6 mm).
TEST(TouchingThighs, EachLegKeepsItsOwnVertices) {
    for (auto [preset, pose] : {std::pair{"female-obese", "legs-touching"}, {"male-obese", "legs-touching"}, {"female-average", "arms-relaxed"},
                                {"male-average", "arms-relaxed"}}) {
        hw::BodyMeshOptions options;
        options.voxel = 0.006;
        hw::Subject subject = hw::makeBodySubject(hw::bodyPreset(preset), hw::posePreset(pose), options);
        segment::BodySegmentation body = segment::segmentBody(subject.mesh);
        std::vector<double> agree = segment::labelAgreement(subject.mesh.labels, body.labels);
        double crossed[2] = {0, 0}, total[2] = {0, 0};
        for (std::size_t i = 0; i < body.labels.size(); ++i)
            for (int s = 0; s < 2; ++s)
                if (subject.mesh.labels[i] == segment::kLegLeft + s) total[s] += 1, crossed[s] += body.labels[i] == segment::kLegRight - s;
        std::printf("  %s %s: leg L %.3f R %.3f, given to the other leg: L %.4f R %.4f\n", preset, pose, agree[segment::kLegLeft],
                    agree[segment::kLegRight], crossed[0] / total[0], crossed[1] / total[1]);
        EXPECT_GE(agree[segment::kLegLeft], 0.90) << preset;
        EXPECT_GE(agree[segment::kLegRight], 0.90) << preset;
        for (int s = 0; s < 2; ++s) EXPECT_LE(crossed[s] / total[s], 0.01) << preset << (s ? " right" : " left");
    }
}

// A watertight remesh closes the scanner's holes under the soles with a bulge below the floor;
// the stature is the head's top above the floor (clean.scan's plane) when one is given.
TEST(Stature, IsTakenFromTheFloorNotFromASoleBulge) {
    hw::BodyMeshOptions options;
    options.voxel = 0.008;
    hw::Subject subject = hw::makeBodySubject(hw::bodyPreset("male-average"), hw::posePreset("standard"), options);
    const double truth = subject.landmark("vertex")->position[2]; // floor at z = 0
    const float bulge = 0.009f;                                   // m, as Poisson gives at 6 mm
    for (io::Vec3f& p : subject.mesh.positions)
        if (p[2] < 0.004f) p[2] -= bulge;
    segment::SegmentationOptions fromFloor;
    fromFloor.floorHeight = 0;
    EXPECT_NEAR(segment::segmentBody(subject.mesh).frame.stature, truth + bulge, 0.002) << "no floor: from the lowest vertex";
    EXPECT_NEAR(segment::segmentBody(subject.mesh, fromFloor).frame.stature, truth, 0.002);
    // A floor far from the feet is a wrong input: flagged, and the lowest vertex is used.
    fromFloor.floorHeight = -0.2;
    segment::BodySegmentation far = segment::segmentBody(subject.mesh, fromFloor);
    EXPECT_NEAR(far.frame.stature, truth + bulge, 0.002);
    ASSERT_FALSE(far.issues.empty());
    EXPECT_NE(far.issues.back().find("floor at z = -0.200 m"), std::string::npos) << far.issues.back();
}

TEST(Stature, FloorHeightIsReadFromCleanScansReport) {
    nodes::Table report;
    report.addText("step", {"duplicate vertices", "floor"}).addText("note", {"merged", "plane z = -0.012000 m, tilt 0.4 deg"});
    EXPECT_DOUBLE_EQ(segment::floorHeightFromCleanReport(report), -0.012);
    nodes::Table none;
    none.addText("step", {"floor"}).addText("note", {"no floor found (nothing removed)"});
    EXPECT_TRUE(std::isnan(segment::floorHeightFromCleanReport(none)));
    nodes::Table odd;
    odd.addText("step", {"floor"}).addText("note", {"z is low"});
    EXPECT_THROW(segment::floorHeightFromCleanReport(odd), std::invalid_argument);
    EXPECT_THROW(segment::floorHeightFromCleanReport(nodes::Table()), std::invalid_argument);
}
