// segment.jmapt_skeleton's library call on shapes whose axes are known.
#include "tests/nodes/segment/arm_bones.h"
#include "tests/nodes/segment/support.h"

#include "hw/phantoms.h"
#include "hw/subjects/body.h"
#include "geometry/vec3.h"
#include "nodes/segment/jmapt_skeleton.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

using namespace soma;

namespace {

/// Nodes reachable from node 0 along the polylines.
std::size_t connectedToFirst(const nodes::ShapeGraph& g) {
    std::vector<std::size_t> parent(g.nodes.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto root = [&](std::size_t n) {
        while (parent[n] != n) n = parent[n] = parent[parent[n]];
        return n;
    };
    for (const auto& line : g.polylines)
        for (std::size_t k = 1; k < line.size(); ++k) parent[root(line[k])] = root(line[k - 1]);
    std::size_t count = 0;
    for (std::size_t n = 0; n < g.nodes.size(); ++n) count += root(n) == root(0);
    return count;
}

} // namespace

// A capsule of radius 5 cm with a 40 cm cylinder along z: the skeleton lies on the axis within
// a voxel along the cylinder (one radius from its ends and more: nearer the caps the tube turns
// into a blob and the line's tips lean off the axis), reaches that far at both ends, and its
// radius there is the capsule's (estimateSymmetryScale's closed-form correction: within 15%).
TEST(JmaptSkeleton, CapsuleLiesOnItsAxisWithItsRadius) {
    const io::Mesh capsule = hw::capsule(0.05, 0.4, 64);
    segment::JmaptSkeletonOptions o;
    o.voxel = 0.01, o.minRadius = 0.02, o.maxRadius = 0.08, o.radiusStep = 0.005;
    const segment::JmaptSkeleton s = segment::jmaptSkeleton(capsule, o);
    const nodes::ShapeGraph& g = s.graph;
    ASSERT_GE(g.nodes.size(), 2u);
    double worst = 0, zLo = 1, zHi = -1, radiusSum = 0;
    int mid = 0;
    for (std::size_t n = 0; n < g.nodes.size(); ++n) {
        const auto& p = g.nodes[n];
        if (std::abs(p[2]) <= 0.15) worst = std::max(worst, std::hypot(double(p[0]), double(p[1])));
        zLo = std::min(zLo, double(p[2])), zHi = std::max(zHi, double(p[2]));
        if (std::abs(p[2]) < 0.1) radiusSum += g.nodeScalars.at("radius")[n], ++mid;
    }
    std::printf("  capsule: %zu lines (%zu left out), %zu nodes, %.1f mm off axis at worst along the cylinder, z "
                "%.3f..%.3f m, radius %.1f mm (true 50)\n",
                s.lines, s.leftOut, g.nodes.size(), 1e3 * worst, zLo, zHi, mid ? 1e3 * radiusSum / mid : 0.0);
    EXPECT_LT(worst, o.voxel);
    EXPECT_LT(zLo, -0.15);
    EXPECT_GT(zHi, 0.15);
    ASSERT_GT(mid, 0);
    EXPECT_NEAR(radiusSum / mid, 0.05, 0.0075);
    EXPECT_EQ(connectedToFirst(g), g.nodes.size());
    io::Mesh open = capsule;
    open.triangles.pop_back();
    EXPECT_THROW(segment::jmaptSkeleton(open, o), std::invalid_argument)
        << "its branches are sought inside: a closed mesh only";
}

// The built-in body in the standard pose: one tree that reaches the head and each hand and foot
// (a node within 10 cm of the vertex, both wrists and both ankles, less than a head's or a
// foot's length: the centerlines alone stopped at the neck, and one leg had none).
TEST(JmaptSkeleton, BuiltinBodyIsOneTreeReachingHeadHandsAndFeet) {
    hw::BodyMeshOptions mesh;
    mesh.voxel = 0.008;
    const hw::Subject body = hw::makeBodySubject(hw::bodyPreset("female-average"), hw::posePreset("standard"), mesh);
    const segment::JmaptSkeleton s = segment::jmaptSkeleton(body.mesh);
    const nodes::ShapeGraph& g = s.graph;
    std::printf(
        "  body: %zu lines (%zu left out), %zu branches, %zu nodes, %zu polylines, %zu nodes connected to the first\n",
        s.lines, s.leftOut, s.branches, g.nodes.size(), g.polylines.size(), connectedToFirst(g));
    EXPECT_EQ(connectedToFirst(g), g.nodes.size());
    for (const char* name : {"vertex", "wrist_l", "wrist_r", "ankle_l", "ankle_r"}) {
        const auto landmark = std::find_if(body.landmarks.begin(), body.landmarks.end(),
                                           [&](const hw::Landmark& l) { return l.name == name; });
        ASSERT_NE(landmark, body.landmarks.end()) << name;
        double nearest = 1e9;
        for (const auto& p : g.nodes) nearest = std::min(nearest, (geometry::toVec3d(p) - landmark->position).length());
        std::printf("  nearest node to %s: %.1f cm\n", name, 100 * nearest);
        EXPECT_LT(nearest, 0.10) << name;
    }
}

// On a subject whose arms touch the trunk the arm centerline follows the rig's arm bones,
// mean distance under 1.5 cm over the whole arm (the bones every 5 mm from the shoulder joint to
// the wrist, each to the skeleton's arm nodes and segments). MakeHuman's average female: the
// thinnest arms of the MakeHuman bodies; at the old 1.5 cm voxel and radii from 3 cm her left arm
// was 1.95 cm off on average and her right one got 3 nodes (docs/cass.md).
TEST(JmaptSkeleton, MakeHumanArmsTouchingTheTrunkFollowTheRigsArmBones) {
    if (test::sharedData("makehuman/base.obj").empty()) GTEST_SKIP() << "../shared/data/makehuman not found";
    const test::RiggedArms r = test::riggedArms(SOMA_SHARED_DATA, {0, 0.5, 0.5}, "arms-touching");
    const segment::JmaptSkeleton s = segment::jmaptSkeleton(r.subject.mesh);
    EXPECT_EQ(connectedToFirst(s.graph), s.graph.nodes.size());
    for (int side = 0; side < 2; ++side) {
        const hw::BodyPart arm = side == 0 ? hw::BodyPart::ArmLeft : hw::BodyPart::ArmRight;
        const test::BoneFit f =
            test::fitToBones(test::armPart(s.graph, r.subject.mesh, arm), r.arm[side], r.hand[side]);
        std::printf("  %s: %zu nodes, bones -> skeleton mean %.2f cm (worst %.1f cm, %.0f%% within 2 cm)\n",
                    hw::bodyPartName(arm), f.nodes, 100 * f.bonesToLine, 100 * f.worst, 100 * f.covered);
        ASSERT_GT(f.nodes, 0u) << hw::bodyPartName(arm);
        EXPECT_LT(f.bonesToLine, 0.015) << hw::bodyPartName(arm);
    }
}
