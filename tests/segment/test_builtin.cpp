// The built-in parametric body (hw/subjects) in the poses where curve skeletons fail: arms
// touching the trunk, legs touching. Truth labels come from the implicit body's own parts.
#include "hw/subjects/body.h"
#include "nodes/segment/body_segmentation.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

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
