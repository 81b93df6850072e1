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
    std::printf("  female-obese %s (%zu vertices, meshed in %.1f s): trunk %.3f arm L %.3f R %.3f leg L %.3f R %.3f "
                "head %.3f reliable %d\n",
                GetParam(), subject.mesh.vertexCount(), meshing, agree[2], agree[3], agree[4], agree[5], agree[6],
                agree[1], int(body.reliable));
    for (const auto& issue : body.issues) std::printf("    issue: %s\n", issue.c_str());
    for (const auto& [name, p] : body.landmarks)
        if (name == "crotch" || name.rfind("leg_attachment", 0) == 0 || name.rfind("axilla", 0) == 0)
            std::printf("    %s at (%.3f, %.3f, %.3f)\n", name.c_str(), p.x(), p.y(), p.z());
    for (const auto& l : subject.landmarks)
        if (l.name == "crotch")
            std::printf("    truth crotch at (%.3f, %.3f, %.3f)\n", l.position.x(), l.position.y(), l.position.z());
    // The crotch landmark is the top of the gap between the legs (the body's own: where its
    // midline leaves the skin, or where it passes from trunk to legs when they touch). Measured
    // with segment.body 13: -12 mm arms relaxed and touching, +9 mm legs touching (+4 mm with
    // segment.body 18, whose legs join at 0.770 m instead of 0.775 m; segment.body 12
    // kept the legs' joined level on a mesh without the `measured` flag: +26 mm).
    double ours = std::nan(""), truth = std::nan("");
    for (const auto& [name, p] : body.landmarks)
        if (name == "crotch") ours = p.z();
    for (const auto& l : subject.landmarks)
        if (l.name == "crotch") truth = l.position.z();
    EXPECT_NEAR(ours, truth, 0.015);
    EXPECT_GE(agree[segment::kTrunk], 0.90);
    for (int p = segment::kArmLeft; p <= segment::kLegRight; ++p) EXPECT_GE(agree[p], 0.85) << io::bodyPartName(p);
}

INSTANTIATE_TEST_SUITE_P(Poses, BuiltinPose, ::testing::Values("arms-relaxed", "arms-touching", "legs-touching"),
                         [](const auto& info) {
    std::string name = info.param;
    for (char& c : name)
        if (c == '-') c = '_';
    return name;
});

// Where the thighs touch, one section loop holds both legs and the mesh runs across the contact,
// so a geodesic front from one leg's root could take part of the other thigh (subject s22 of
// docs/studies/validation.md). Each leg must keep at least 90% of its own vertices and give at most 1%
// to the other leg (measured with segment.body 3: 0.917 / 0.918 and 0.16% for the obese female,
// 0.930 / 0.932 and 0.15% for the obese male legs touching, 0.952-0.956 and 0 arms relaxed, at 6 mm;
// segment.body 13: 0.941-0.943 arms relaxed, the pubic V giving the trunk the thighs' tops beside the gap;
// segment.body 18: 0.911 / 0.912 obese female legs touching, 0.934 / 0.943 average female / male arms relaxed).
TEST(TouchingThighs, EachLegKeepsItsOwnVertices) {
    for (auto [preset, pose] : {std::pair{"female-obese", "legs-touching"},
                                {"male-obese", "legs-touching"},
                                {"female-average", "arms-relaxed"},
                                {"male-average", "arms-relaxed"}}) {
        hw::BodyMeshOptions options;
        options.voxel = 0.006;
        hw::Subject subject = hw::makeBodySubject(hw::bodyPreset(preset), hw::posePreset(pose), options);
        segment::BodySegmentation body = segment::segmentBody(subject.mesh);
        std::vector<double> agree = segment::labelAgreement(subject.mesh.labels, body.labels);
        double crossed[2] = {0, 0}, total[2] = {0, 0};
        for (std::size_t i = 0; i < body.labels.size(); ++i)
            for (int s = 0; s < 2; ++s)
                if (subject.mesh.labels[i] == segment::kLegLeft + s)
                    total[s] += 1, crossed[s] += body.labels[i] == segment::kLegRight - s;
        std::printf("  %s %s: leg L %.3f R %.3f, given to the other leg: L %.4f R %.4f\n", preset, pose,
                    agree[segment::kLegLeft], agree[segment::kLegRight], crossed[0] / total[0], crossed[1] / total[1]);
        EXPECT_GE(agree[segment::kLegLeft], 0.90) << preset;
        EXPECT_GE(agree[segment::kLegRight], 0.90) << preset;
        for (int s = 0; s < 2; ++s) EXPECT_LE(crossed[s] / total[s], 0.01) << preset << (s ? " right" : " left");
    }
}

// With hands joined the forearms and hands lie in front of the abdomen, inside the trunk's
// lateral limits: as loops of their own, or fused with the trunk's loop where they press against
// it (the male's elbows and forearms over 5 cm of height). They belong to the arms (before
// segment.body 36 the trunk took them: arms 0.488 / 0.491 of their vertices on the average
// female / male, and the default job's waist girth read 0.2-0.4 m long on such scans).
// Measured with segment.body 36: trunk 0.997 / 0.996, arms 0.865 / 0.861, legs unchanged.
TEST(JoinedHands, ForearmsAndHandsInFrontOfTheTrunkGoToTheArms) {
    for (const char* preset : {"female-average", "male-average"}) {
        hw::BodyMeshOptions options;
        options.voxel = 0.006;
        hw::Subject subject = hw::makeBodySubject(hw::bodyPreset(preset), hw::posePreset("hands-joined"), options);
        segment::BodySegmentation body = segment::segmentBody(subject.mesh);
        std::vector<double> agree = segment::labelAgreement(subject.mesh.labels, body.labels);
        std::printf("  %s hands-joined: trunk %.3f arm L %.3f R %.3f leg L %.3f R %.3f reliable %d\n", preset, agree[2],
                    agree[3], agree[4], agree[5], agree[6], int(body.reliable));
        EXPECT_TRUE(body.reliable) << preset;
        EXPECT_GE(agree[segment::kTrunk], 0.90) << preset;
        for (int p = segment::kArmLeft; p <= segment::kLegRight; ++p)
            EXPECT_GE(agree[p], 0.85) << preset << " " << io::bodyPartName(p);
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
    EXPECT_NEAR(segment::segmentBody(subject.mesh).frame.stature, truth + bulge, 0.002)
        << "no floor: from the lowest vertex";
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
    report.addText("step", {"duplicate vertices", "floor"})
        .addText("note", {"merged", "plane z = -0.012000 m, tilt 0.4 deg"});
    EXPECT_DOUBLE_EQ(segment::floorHeightFromCleanReport(report), -0.012);
    nodes::Table none;
    none.addText("step", {"floor"}).addText("note", {"no floor found (nothing removed)"});
    EXPECT_TRUE(std::isnan(segment::floorHeightFromCleanReport(none)));
    nodes::Table odd;
    odd.addText("step", {"floor"}).addText("note", {"z is low"});
    EXPECT_THROW(segment::floorHeightFromCleanReport(odd), std::invalid_argument);
    EXPECT_THROW(segment::floorHeightFromCleanReport(nodes::Table()), std::invalid_argument);
}

// Where an arm lies against the trunk the scanner cannot see the crease, and a remesh marks the
// surface it invents there with `measured` 0. Such fill beyond the trunk's measured skin at the
// seam goes to the arm (whose unseen inner face it stands for), while measured trunk skin stays
// trunk. Here the fill is made by hand: every vertex within 8 mm of the seam the segmentation
// finds on the unmarked mesh, between the crotch and the axillae (measured: 88 of the 108 fill
// vertices go to the arm, 8142 of the 8146 measured trunk vertices stay; without the rule 0 and all).
TEST(TouchingArms, FillAtTheSeamGoesToTheArm) {
    hw::BodyMeshOptions options;
    options.voxel = 0.006;
    hw::Subject subject = hw::makeBodySubject(hw::bodyPreset("female-obese"), hw::posePreset("arms-touching"), options);
    io::Mesh& mesh = subject.mesh;
    mesh.labels.clear();
    segment::BodySegmentation plain = segment::segmentBody(mesh);
    double zLow = 0, zHigh = 0;
    for (const auto& [name, p] : plain.landmarks) {
        if (name == "crotch") zLow = p.z() + 0.1;
        if (name == "axilla_l") zHigh = p.z() - 0.02;
    }
    ASSERT_LT(zLow, zHigh);
    auto isArm = [](std::int32_t l) { return l == segment::kArmLeft || l == segment::kArmRight; };
    std::vector<char> seam(mesh.vertexCount(), 0);
    for (const io::Triangle& t : mesh.triangles)
        for (int e = 0; e < 3; ++e) {
            std::uint32_t a = t[e], b = t[(e + 1) % 3];
            if (plain.labels[a] == segment::kTrunk && isArm(plain.labels[b]) && mesh.positions[a][2] > zLow &&
                mesh.positions[a][2] < zHigh)
                seam[a] = 1;
        }
    std::vector<io::Vec3f> seamPoints;
    for (std::size_t i = 0; i < seam.size(); ++i)
        if (seam[i]) seamPoints.push_back(mesh.positions[i]);
    ASSERT_GT(seamPoints.size(), 20u);
    std::vector<float> measured(mesh.vertexCount(), 1.0f);
    for (std::size_t i = 0; i < measured.size(); ++i)
        for (const io::Vec3f& q : seamPoints) {
            const io::Vec3f& p = mesh.positions[i];
            if ((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]) <
                0.008 * 0.008) {
                measured[i] = 0;
                break;
            }
        }
    mesh.scalars["measured"] = measured;
    segment::BodySegmentation marked = segment::segmentBody(mesh);
    std::size_t fillTrunk = 0, fillToArm = 0, skinTrunk = 0, skinKept = 0;
    for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
        if (plain.labels[i] != segment::kTrunk || mesh.positions[i][2] <= zLow || mesh.positions[i][2] >= zHigh)
            continue;
        if (measured[i] == 0)
            fillTrunk += 1, fillToArm += isArm(marked.labels[i]);
        else
            skinTrunk += 1, skinKept += marked.labels[i] == segment::kTrunk;
    }
    std::printf("  fill once trunk: %zu, now arm: %zu; measured trunk skin: %zu, still trunk: %zu\n", fillTrunk,
                fillToArm, skinTrunk, skinKept);
    ASSERT_GT(fillTrunk, 100u);
    EXPECT_GE(double(fillToArm) / double(fillTrunk), 0.5);
    EXPECT_GE(double(skinKept) / double(skinTrunk), 0.995);
}
