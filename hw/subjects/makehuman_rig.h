#pragma once
/// \file makehuman_rig.h
/// \brief MakeHuman's default rig (`rigs/default.mhskel`, `rigs/default_weights.mhw`) and linear
/// blend skinning of the base mesh into the named postures of the built-in body.
///
/// A joint's position is the mean of the base.obj vertices its group lists (helper cubes mostly),
/// so it follows the morph targets, which move the helpers too. A bone runs from its head joint
/// to its tail joint; its pose is a rotation about its head, composed down the hierarchy.
/// Skinning: p' = p + sum_b w_b (G_b p - p) with the weights of each vertex normalised to sum 1
/// (the file's sums range 0.95-1.06), so the rest pose gives back p bit for bit.
///
/// Frame: metres, z up, the body faces -y, so its left (".L" bones) is +x.

#include "hw/subjects/subject.h"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace soma::hw {

struct RigBone {
    std::string name;   ///< "upperarm01.L", ...
    int parent = -1;    ///< index into MakeHumanRig::bones, -1 for the root
    int head = -1, tail = -1; ///< indices into MakeHumanRig::jointNames
};

/// One vertex's skinning weights, normalised to sum 1.
struct VertexWeights {
    std::vector<std::pair<int, float>> bones; ///< (bone index, weight)
};

struct MakeHumanRig {
    std::vector<RigBone> bones;                      ///< parents before children
    std::vector<std::string> jointNames;
    std::vector<std::vector<std::uint32_t>> jointVertices; ///< base.obj vertex indices per joint
    std::vector<VertexWeights> weights;              ///< one per skinned (body) vertex

    int bone(const std::string& name) const;         ///< index; throws naming the bone when absent
    /// Joint positions: means of their vertex groups in `vertices` (all base.obj vertices).
    std::vector<Eigen::Vector3d> joints(const std::vector<io::Vec3f>& vertices) const;
};

/// Parses the skeleton and weights files. `objVertexCount` is the number of base.obj vertices
/// (joint groups index them), `skinnedCount` the body vertices that get weights. Throws
/// std::runtime_error naming the file and what was expected for a missing, unreadable or
/// malformed file (bad JSON, a bone without head/tail, an unknown parent or joint, an index out of
/// range, a body vertex without weights).
MakeHumanRig loadMakeHumanRig(const std::string& skeletonPath, const std::string& weightsPath, std::size_t objVertexCount,
                              std::size_t skinnedCount);

/// Limb angles of a posture, both sides alike. Abductions are measured in the frontal plane from
/// the vertical: the humerus from the shoulder joint to the elbow joint, the thigh from the hip
/// joint to the knee joint. Elbow flexion is the angle between humerus and forearm.
struct LimbAngles {
    double armAbductionDeg = 20, elbowFlexionDeg = 5, hipAbductionDeg = 6;
    bool handsJoined = false; ///< arms reach so the wrists meet at `handsAt` (overrides the arm angles)
    Eigen::Vector3d handsAt = Eigen::Vector3d::Zero(); ///< m: midway between the wrist joints
    double wristGap = 0.08;   ///< m between the wrist joints when the hands are joined
};

/// World motions of every bone (rigid: rotation about joints), rest joints in, posed out.
struct SkeletonPose {
    std::vector<Eigen::Isometry3d> bone;
    Eigen::Vector3d apply(int bone, const Eigen::Vector3d& p) const { return this->bone[bone] * p; }
};

SkeletonPose restPose(const MakeHumanRig& rig);
/// Rotates upper arms (at upperarm01), forearms (at lowerarm01) and thighs (at upperleg01) so the
/// posed skeleton has `angles`; the spine, shoulders and everything else keep their rest motion.
SkeletonPose poseSkeleton(const MakeHumanRig& rig, const std::vector<Eigen::Vector3d>& restJoints, const LimbAngles& angles);
/// Posed joint positions (each joint moved by a bone that has it as its head, else as its tail).
std::vector<Eigen::Vector3d> posedJoints(const MakeHumanRig& rig, const std::vector<Eigen::Vector3d>& restJoints,
                                         const SkeletonPose& pose);
/// Linear blend skinning of the first rig.weights.size() positions.
std::vector<io::Vec3f> skinPositions(const MakeHumanRig& rig, const std::vector<io::Vec3f>& rest, const SkeletonPose& pose);

/// Body parts from the weights: each vertex takes the part whose bones weigh most on it. Head:
/// neck and above; arms: shoulder01 (the deltoid) and below (hand included); legs: upperleg01 and
/// below (foot included); trunk: the rest (spine, pelvis, clavicles, breasts).
std::vector<std::int32_t> rigLabels(const MakeHumanRig& rig);

/// The humerus's (or thigh's) abduction in the frontal plane from posed joints, degrees.
double limbAbductionDeg(const MakeHumanRig& rig, const std::vector<Eigen::Vector3d>& joints, const std::string& upperBone,
                        const std::string& lowerBone);

} // namespace soma::hw
