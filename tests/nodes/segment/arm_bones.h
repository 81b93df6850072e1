#pragma once
// Truth for arm centerlines on MakeHuman bodies posed by their rig (the goal: "the extracted arm
// centerline follows the rig's arm bones"): the posed joints in the subject's frame, and the fit
// of a curve skeleton's arm to them. Shared by tests/nodes/segment/test_jmapt_skeleton.cpp and
// tests/bench/bench_cass_bodies.cpp (centerline-makehuman). Header-only: test code.
#include "hw/subjects/makehuman_rig.h"
#include "geometry/vec3.h"
#include "hw/subjects/mesh_subjects.h"
#include "nodes/values/graph_value.h"

#include <openvdb/math/Vec3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace soma::test {

using openvdb::Vec3d;

/// A posed MakeHuman subject with the rig's arm bones, left (".L", +x) then right: `arm` runs from
/// the shoulder joint (upperarm01's head) through the elbow (lowerarm01's head) to the wrist
/// (lowerarm02's tail), `hand` from the wrist through the middle finger's joints to its tip.
struct RiggedArms {
    hw::Subject subject;
    std::array<std::vector<Vec3d>, 2> arm, hand;
};

inline RiggedArms riggedArms(const std::string& dataDir, const hw::MakeHumanBuild& build, const std::string& pose) {
    const hw::MakeHumanBody body = hw::loadMakeHumanBody(dataDir, build);
    hw::SkeletonPose skeleton;
    const io::Mesh posed = hw::poseMakeHumanMesh(body, hw::makeHumanPostureAngles(body, pose), &skeleton);
    RiggedArms r{hw::makeHumanSubject(dataDir, build, pose), {}, {}};
    // makeHumanSubject only translates the posed mesh (onto the floor, centred): so are the joints.
    const io::Vec3f &a = r.subject.mesh.positions[0], &b = posed.positions[0];
    const Vec3d shift(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    const std::vector<Eigen::Vector3d> joints = hw::posedJoints(body.rig, body.joints, skeleton);
    auto joint = [&](const std::string& bone, bool tail) {
        const hw::RigBone& rb = body.rig.bones[std::size_t(body.rig.bone(bone))];
        const Eigen::Vector3d& j = joints[std::size_t(tail ? rb.tail : rb.head)];
        return geometry::toVec3d(j) + shift;
    };
    for (int s = 0; s < 2; ++s) {
        const std::string side = s == 0 ? ".L" : ".R";
        r.arm[s] = {joint("upperarm01" + side, false), joint("lowerarm01" + side, false),
                    joint("lowerarm02" + side, true)};
        r.hand[s] = {joint("lowerarm02" + side, true), joint("metacarpal3" + side, true),
                     joint("finger3-1" + side, true), joint("finger3-2" + side, true), joint("finger3-3" + side, true)};
    }
    return r;
}

inline double segmentDistance(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
    const Vec3d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(1e-18, ab.lengthSqr()), 0.0, 1.0);
    return (p - (a + t * ab)).length();
}

inline double polylineDistance(const Vec3d& p, const std::vector<Vec3d>& line) {
    double best = line.empty() ? 1e300 : (p - line.front()).length();
    for (std::size_t i = 0; i + 1 < line.size(); ++i) best = std::min(best, segmentDistance(p, line[i], line[i + 1]));
    return best;
}

/// Points every `step` m along a polyline, both ends included.
inline std::vector<Vec3d> sampledAlong(const std::vector<Vec3d>& line, double step) {
    std::vector<Vec3d> out{line.front()};
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const Vec3d ab = line[i + 1] - line[i];
        const int n = std::max(1, int(std::ceil(ab.length() / step)));
        for (int k = 1; k <= n; ++k) out.push_back(line[i] + ab * (double(k) / n));
    }
    return out;
}

/// A graph's nodes and segments on one arm: a node is on it when its nearest skin vertex carries
/// that arm's rig label; a segment when both its nodes are.
struct ArmPart {
    std::vector<Vec3d> nodes;
    std::vector<std::pair<Vec3d, Vec3d>> segments;
    double distance(const Vec3d& p) const {
        double best = 1e300;
        for (const Vec3d& n : nodes) best = std::min(best, (n - p).length());
        for (const auto& [u, v] : segments) best = std::min(best, segmentDistance(p, u, v));
        return best;
    }
};

inline ArmPart armPart(const nodes::ShapeGraph& g, const io::Mesh& skin, hw::BodyPart arm) {
    auto at = [&](std::uint32_t n) { return geometry::toVec3d(g.nodes[n]); };
    std::vector<char> on(g.nodes.size(), 0);
    ArmPart a;
    for (std::uint32_t n = 0; n < g.nodes.size(); ++n) {
        std::size_t best = 0;
        double bestD = 1e300;
        for (std::size_t v = 0; v < skin.vertexCount(); ++v) {
            const double d = (geometry::toVec3d(skin.positions[v]) - at(n)).lengthSqr();
            if (d < bestD) bestD = d, best = v;
        }
        if (hw::BodyPart(skin.labels[best]) == arm) on[n] = 1, a.nodes.push_back(at(n));
    }
    for (const auto& line : g.polylines)
        for (std::size_t i = 0; i + 1 < line.size(); ++i)
            if (on[line[i]] && on[line[i + 1]]) a.segments.emplace_back(at(line[i]), at(line[i + 1]));
    return a;
}

/// One skeleton's arm against the rig's bones, both ways: its nodes to the bones (hand included),
/// and the bones, every 5 mm from the shoulder joint to the wrist, to its nodes and segments (the
/// mean over the whole arm, the worst, the share within 2 cm), and the hand's likewise.
struct BoneFit {
    std::size_t nodes = 0;
    double nodesToBones = 0, bonesToLine = 0, worst = 0, covered = 0, handToLine = 0; ///< m, m, m, share, m
};

inline BoneFit fitToBones(const ArmPart& part, const std::vector<Vec3d>& arm, const std::vector<Vec3d>& hand) {
    BoneFit f;
    f.nodes = part.nodes.size();
    if (part.nodes.empty()) return f;
    std::vector<Vec3d> limb = arm;
    limb.insert(limb.end(), hand.begin() + 1, hand.end());
    for (const Vec3d& n : part.nodes) f.nodesToBones += polylineDistance(n, limb) / double(f.nodes);
    const std::vector<Vec3d> along = sampledAlong(arm, 0.005), handAlong = sampledAlong(hand, 0.005);
    for (const Vec3d& b : along) {
        const double d = part.distance(b);
        f.bonesToLine += d / double(along.size());
        f.worst = std::max(f.worst, d);
        f.covered += (d < 0.02) / double(along.size());
    }
    for (const Vec3d& b : handAlong) f.handToLine += part.distance(b) / double(handAlong.size());
    return f;
}

} // namespace soma::test
