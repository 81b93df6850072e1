// MakeHuman's default rig: parsing, joint positions, posing by joint rotations, linear blend skinning.
#include "hw/subjects/makehuman_rig.h"
#include "geometry/constants.h"
#include "geometry/vec3.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

namespace soma::hw {

namespace {

using Json = nlohmann::json;
using Vec3 = Eigen::Vector3d;
using soma::geometry::kPi;

double rad(double deg) { return deg * kPi / 180; }

Json readJson(const std::string& path, const char* what) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read MakeHuman " + std::string(what) + " " + path);
    try {
        return Json::parse(in);
    } catch (const Json::exception& e) {
        throw std::runtime_error(path + ": expected a JSON " + what + " (" + e.what() + ")");
    }
}

const Json& member(const Json& object, const char* key, const std::string& path, const std::string& where) {
    if (!object.is_object() || !object.contains(key))
        throw std::runtime_error(path + ": " + where + " has no '" + key + "' (expected the MakeHuman rig format)");
    return object.at(key);
}

/// Joint groups: "name": [vertex, ...], each index below objVertexCount.
void readJoints(MakeHumanRig& rig, const Json& joints, const std::string& path, std::size_t objVertexCount,
                std::map<std::string, int>& jointIndex) {
    if (!joints.is_object()) throw std::runtime_error(path + ": 'joints' must map joint names to vertex lists");
    for (const auto& [name, list] : joints.items()) {
        if (!list.is_array() || list.empty())
            throw std::runtime_error(path + ": joint '" + name + "' needs a non-empty vertex list");
        std::vector<std::uint32_t> vertices;
        for (const Json& v : list) {
            if (!v.is_number_unsigned() || v.get<std::size_t>() >= objVertexCount)
                throw std::runtime_error(path + ": joint '" + name + "' lists vertex " + v.dump() +
                                         "; expected an index below " + std::to_string(objVertexCount) +
                                         " (base.obj's vertex count)");
            vertices.push_back(v.get<std::uint32_t>());
        }
        jointIndex[name] = static_cast<int>(rig.jointNames.size());
        rig.jointNames.push_back(name);
        rig.jointVertices.push_back(std::move(vertices));
    }
}

/// Bones in an order where every parent precedes its children.
void readBones(MakeHumanRig& rig, const Json& bones, const std::string& path,
               const std::map<std::string, int>& jointIndex) {
    if (!bones.is_object()) throw std::runtime_error(path + ": 'bones' must map bone names to {head, tail, parent}");
    auto joint = [&](const Json& bone, const std::string& name, const char* end) {
        const Json& j = member(bone, end, path, "bone '" + name + "'");
        if (!j.is_string() || !jointIndex.count(j.get<std::string>()))
            throw std::runtime_error(path + ": bone '" + name + "' " + end + " " + j.dump() +
                                     " is not a joint of 'joints'");
        return jointIndex.at(j.get<std::string>());
    };
    std::map<std::string, std::string> parentOf;
    std::map<std::string, RigBone> byName;
    for (const auto& [name, bone] : bones.items()) {
        RigBone b;
        b.name = name, b.head = joint(bone, name, "head"), b.tail = joint(bone, name, "tail");
        const Json& parent = member(bone, "parent", path, "bone '" + name + "'");
        if (!parent.is_null() && !parent.is_string())
            throw std::runtime_error(path + ": bone '" + name + "' parent must be a name or null");
        parentOf[name] = parent.is_null() ? "" : parent.get<std::string>();
        byName[name] = b;
    }
    std::map<std::string, int> placed;
    while (placed.size() < byName.size()) {
        std::size_t before = placed.size();
        for (auto& [name, b] : byName) {
            if (placed.count(name)) continue;
            const std::string& p = parentOf[name];
            if (!p.empty() && !byName.count(p))
                throw std::runtime_error(path + ": bone '" + name + "' has unknown parent '" + p + "'");
            if (!p.empty() && !placed.count(p)) continue;
            b.parent = p.empty() ? -1 : placed[p];
            placed[name] = static_cast<int>(rig.bones.size());
            rig.bones.push_back(b);
        }
        if (placed.size() == before)
            throw std::runtime_error(path + ": the bone hierarchy has a cycle (expected a tree)");
    }
}

int findBone(const MakeHumanRig& rig, const std::string& name) {
    for (std::size_t i = 0; i < rig.bones.size(); ++i)
        if (rig.bones[i].name == name) return static_cast<int>(i);
    return -1;
}

/// Weights: {"weights": {"bone": [[vertex, weight], ...]}}; vertices past the body (helpers) are skipped.
void readWeights(MakeHumanRig& rig, const Json& file, const std::string& path, std::size_t objVertexCount,
                 std::size_t skinnedCount) {
    const Json& weights = member(file, "weights", path, "the file");
    if (!weights.is_object())
        throw std::runtime_error(path + ": 'weights' must map bone names to [vertex, weight] lists");
    rig.weights.assign(skinnedCount, {});
    for (const auto& [name, list] : weights.items()) {
        int bone = findBone(rig, name);
        if (bone < 0) throw std::runtime_error(path + ": weights for bone '" + name + "', which the skeleton lacks");
        if (!list.is_array())
            throw std::runtime_error(path + ": weights of bone '" + name + "' must be a list of [vertex, weight]");
        for (const Json& pair : list) {
            if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number_unsigned() || !pair[1].is_number() ||
                pair[0].get<std::size_t>() >= objVertexCount || !(pair[1].get<double>() >= 0))
                throw std::runtime_error(path + ": bone '" + name + "' has weight entry " + pair.dump() +
                                         "; expected [vertex index below " + std::to_string(objVertexCount) +
                                         ", weight >= 0]");
            std::size_t v = pair[0].get<std::size_t>();
            if (v < skinnedCount && pair[1].get<double>() > 0)
                rig.weights[v].bones.push_back({bone, pair[1].get<float>()});
        }
    }
    for (std::size_t v = 0; v < skinnedCount; ++v) {
        double sum = 0;
        for (const auto& [bone, w] : rig.weights[v].bones) sum += w;
        if (!(sum > 0))
            throw std::runtime_error(path + ": body vertex " + std::to_string(v) +
                                     " has no weight (expected every body vertex skinned)");
        for (auto& bw : rig.weights[v].bones) bw.second = static_cast<float>(bw.second / sum);
    }
}

Eigen::Isometry3d rotationAbout(const Vec3& centre, const Eigen::Matrix3d& rotation) {
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.linear() = rotation;
    m.translation() = centre - rotation * centre;
    return m;
}

Eigen::Matrix3d turning(const Vec3& from, const Vec3& to) {
    return Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
}

/// A frontal-plane direction `abduction` from straight down, keeping `rest`'s antero-posterior tilt.
Vec3 frontalDirection(const Vec3& rest, double side, double abduction) {
    double c = std::sqrt(std::max(0.0, 1 - rest.y() * rest.y()));
    return Vec3(side * std::sin(abduction) * c, rest.y(), -std::cos(abduction) * c);
}

struct ArmRotations {
    Eigen::Matrix3d upper, fore; ///< rest-frame rotations at the shoulder and at the elbow
};

ArmRotations armRotations(const Vec3& shoulder, const Vec3& elbow, const Vec3& wrist, double side,
                          const LimbAngles& a) {
    Vec3 u0 = (elbow - shoulder).normalized(), f0 = (wrist - elbow).normalized();
    Vec3 d1, d2;
    if (a.handsJoined) {
        // Two-bone inverse kinematics; the elbow points out, back and down, as when one clasps one's hands.
        double l1 = (elbow - shoulder).norm(), l2 = (wrist - elbow).norm();
        Vec3 target = a.handsAt + Vec3(side * 0.5 * a.wristGap, 0, 0);
        Vec3 toTarget = target - shoulder;
        double d = std::clamp(toTarget.norm(), std::abs(l1 - l2) + 1e-6, l1 + l2 - 1e-6);
        Vec3 u = toTarget.normalized();
        double along = (l1 * l1 - l2 * l2 + d * d) / (2 * d), off = std::sqrt(std::max(0.0, l1 * l1 - along * along));
        Vec3 pole(side, 0.4, -0.3);
        Vec3 v = (pole - pole.dot(u) * u).normalized();
        Vec3 e1 = shoulder + u * along + v * off, w1 = shoulder + u * d;
        d1 = (e1 - shoulder).normalized(), d2 = (w1 - e1).normalized();
    } else {
        d1 = frontalDirection(u0, side, rad(a.armAbductionDeg));
        Eigen::Matrix3d r1 = turning(u0, d1);
        Vec3 hinge = r1 * u0.cross(f0).normalized(); // the rest elbow's flexion axis, carried by the upper arm
        d2 = Eigen::AngleAxisd(rad(a.elbowFlexionDeg), hinge) * d1;
    }
    ArmRotations r;
    r.upper = turning(u0, d1);
    r.fore = turning(f0, r.upper.transpose() * d2);
    return r;
}

} // namespace

int MakeHumanRig::bone(const std::string& name) const {
    int index = findBone(*this, name);
    if (index < 0) throw std::runtime_error("MakeHuman rig has no bone '" + name + "'");
    return index;
}

std::vector<Eigen::Vector3d> MakeHumanRig::joints(const std::vector<io::Vec3f>& vertices) const {
    std::vector<Vec3> out;
    for (const std::vector<std::uint32_t>& group : jointVertices) {
        Vec3 sum = Vec3::Zero();
        for (std::uint32_t v : group) {
            if (v >= vertices.size())
                throw std::runtime_error("MakeHuman joint vertex " + std::to_string(v) + " beyond the mesh");
            sum += geometry::toEigen(vertices[v]);
        }
        out.push_back(sum / double(group.size()));
    }
    return out;
}

MakeHumanRig loadMakeHumanRig(const std::string& skeletonPath, const std::string& weightsPath,
                              std::size_t objVertexCount, std::size_t skinnedCount) {
    MakeHumanRig rig;
    Json skeleton = readJson(skeletonPath, "skeleton (.mhskel)");
    std::map<std::string, int> jointIndex;
    readJoints(rig, member(skeleton, "joints", skeletonPath, "the file"), skeletonPath, objVertexCount, jointIndex);
    readBones(rig, member(skeleton, "bones", skeletonPath, "the file"), skeletonPath, jointIndex);
    for (const char* needed :
         {"upperarm01.L", "upperarm01.R", "lowerarm01.L", "lowerarm01.R", "wrist.L", "wrist.R", "upperleg01.L",
          "upperleg01.R", "lowerleg01.L", "lowerleg01.R", "foot.L", "foot.R", "neck01"})
        if (findBone(rig, needed) < 0)
            throw std::runtime_error(skeletonPath + ": no bone '" + needed +
                                     "' (expected MakeHuman's default skeleton)");
    readWeights(rig, readJson(weightsPath, "weights file (.mhw)"), weightsPath, objVertexCount, skinnedCount);
    return rig;
}

SkeletonPose restPose(const MakeHumanRig& rig) {
    SkeletonPose pose;
    pose.bone.assign(rig.bones.size(), Eigen::Isometry3d::Identity());
    return pose;
}

SkeletonPose poseSkeleton(const MakeHumanRig& rig, const std::vector<Eigen::Vector3d>& j, const LimbAngles& angles) {
    std::vector<Eigen::Matrix3d> local(rig.bones.size(), Eigen::Matrix3d::Identity());
    const char* sides[2] = {".L", ".R"};
    for (int s = 0; s < 2; ++s) {
        double side = s == 0 ? 1 : -1; // .L is +x
        std::string x = sides[s];
        int upper = rig.bone("upperarm01" + x), fore = rig.bone("lowerarm01" + x), thigh = rig.bone("upperleg01" + x);
        const Vec3 &shoulder = j[rig.bones[upper].head], &elbow = j[rig.bones[fore].head],
                   &wrist = j[rig.bones[rig.bone("wrist" + x)].head];
        ArmRotations arm = armRotations(shoulder, elbow, wrist, side, angles);
        local[upper] = arm.upper, local[fore] = arm.fore;
        Vec3 hip = j[rig.bones[thigh].head], knee = j[rig.bones[rig.bone("lowerleg01" + x)].head];
        Vec3 t0 = (knee - hip).normalized();
        local[thigh] = turning(t0, frontalDirection(t0, side, rad(angles.hipAbductionDeg)));
    }
    SkeletonPose pose;
    pose.bone.resize(rig.bones.size());
    for (std::size_t b = 0; b < rig.bones.size(); ++b) { // parents come first
        Eigen::Isometry3d own = rotationAbout(j[rig.bones[b].head], local[b]);
        pose.bone[b] = rig.bones[b].parent < 0 ? own : pose.bone[rig.bones[b].parent] * own;
    }
    return pose;
}

std::vector<Eigen::Vector3d> posedJoints(const MakeHumanRig& rig, const std::vector<Eigen::Vector3d>& restJoints,
                                         const SkeletonPose& pose) {
    std::vector<int> mover(rig.jointNames.size(), -1);
    for (std::size_t b = 0; b < rig.bones.size(); ++b)
        if (mover[rig.bones[b].tail] < 0) mover[rig.bones[b].tail] = static_cast<int>(b);
    for (std::size_t b = 0; b < rig.bones.size(); ++b)
        mover[rig.bones[b].head] = static_cast<int>(b); // the head's own bone wins
    std::vector<Vec3> out(restJoints);
    for (std::size_t i = 0; i < out.size(); ++i)
        if (mover[i] >= 0) out[i] = pose.apply(mover[i], restJoints[i]);
    return out;
}

std::vector<io::Vec3f> skinPositions(const MakeHumanRig& rig, const std::vector<io::Vec3f>& rest,
                                     const SkeletonPose& pose) {
    std::vector<io::Vec3f> out(rest);
    for (std::size_t v = 0; v < rig.weights.size() && v < rest.size(); ++v) {
        Vec3 p = geometry::toEigen(rest[v]), offset = Vec3::Zero();
        for (const auto& [bone, w] : rig.weights[v].bones) offset += double(w) * (pose.bone[bone] * p - p);
        // Adding the blended offset (not blending positions) keeps a rest vertex bit for bit.
        out[v] = {float(p.x() + offset.x()), float(p.y() + offset.y()), float(p.z() + offset.z())};
    }
    return out;
}

std::vector<std::int32_t> rigLabels(const MakeHumanRig& rig) {
    // The deltoid (shoulder01) goes with the arm, as in the segmentation tests' rig labels.
    const std::map<std::string, BodyPart> roots = {{"neck01", BodyPart::Head},
                                                   {"shoulder01.L", BodyPart::ArmLeft},
                                                   {"shoulder01.R", BodyPart::ArmRight},
                                                   {"upperleg01.L", BodyPart::LegLeft},
                                                   {"upperleg01.R", BodyPart::LegRight}};
    std::vector<BodyPart> partOf(rig.bones.size(), BodyPart::Trunk);
    for (std::size_t b = 0; b < rig.bones.size(); ++b) { // parents come first, so a part flows down its subtree
        auto it = roots.find(rig.bones[b].name);
        if (it != roots.end())
            partOf[b] = it->second;
        else if (rig.bones[b].parent >= 0)
            partOf[b] = partOf[rig.bones[b].parent];
    }
    std::vector<std::int32_t> labels(rig.weights.size());
    for (std::size_t v = 0; v < rig.weights.size(); ++v) {
        double sum[kBodyPartCount] = {};
        for (const auto& [bone, w] : rig.weights[v].bones) sum[static_cast<int>(partOf[bone])] += w;
        labels[v] = static_cast<std::int32_t>(std::max_element(sum, sum + kBodyPartCount) - sum);
    }
    return labels;
}

double limbAbductionDeg(const MakeHumanRig& rig, const std::vector<Eigen::Vector3d>& joints,
                        const std::string& upperBone, const std::string& lowerBone) {
    Vec3 d = joints[rig.bones[rig.bone(lowerBone)].head] - joints[rig.bones[rig.bone(upperBone)].head];
    double side = upperBone.size() > 2 && upperBone.substr(upperBone.size() - 2) == ".R" ? -1 : 1;
    return std::atan2(side * d.x(), -d.z()) * 180 / kPi;
}

} // namespace soma::hw
