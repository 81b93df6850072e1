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
    std::string name;         ///< "upperarm01.L", ...
    int parent = -1;          ///< index into MakeHumanRig::bones, -1 for the root
    int head = -1, tail = -1; ///< indices into MakeHumanRig::jointNames
};

/// One vertex's skinning weights, normalised to sum 1.
struct VertexWeights {
    std::vector<std::pair<int, float>> bones; ///< (bone index, weight)
};

struct MakeHumanRig {
    std::vector<RigBone> bones; ///< parents before children
    std::vector<std::string> jointNames;
    std::vector<std::vector<std::uint32_t>> jointVertices; ///< base.obj vertex indices per joint
    std::vector<VertexWeights> weights;                    ///< one per skinned (body) vertex

    /// \brief The index of the bone named `name` in `bones`.
    /// \param name a bone name ("upperarm01.L", ...)
    /// \throw std::runtime_error naming the bone when the rig has none of that name
    int bone(const std::string& name) const; ///< index; throws naming the bone when absent
    /// \brief Joint positions: means of their vertex groups in `vertices` (all base.obj vertices).
    /// \param vertices every base.obj vertex (helpers included), metres
    /// \return one position per entry of jointNames
    /// \throw std::runtime_error when a joint lists a vertex beyond `vertices`
    std::vector<Eigen::Vector3d> joints(const std::vector<io::Vec3f>& vertices) const;
};

/// \brief Parses the skeleton and weights files.
/// \param skeletonPath   the rig's .mhskel (JSON: joints and bones)
/// \param weightsPath    the rig's .mhw (JSON: per-bone [vertex, weight] lists)
/// \param objVertexCount the number of base.obj vertices (joint groups index them)
/// \param skinnedCount   the body vertices that get weights (the first ones of base.obj)
/// \throw std::runtime_error naming the file and what was expected for a missing, unreadable or
///        malformed file (bad JSON, a bone without head/tail, an unknown parent or joint, a cycle
///        in the bones, a bone of the default skeleton missing, weights for an unknown bone, an
///        index out of range, a body vertex without weights)
MakeHumanRig loadMakeHumanRig(const std::string& skeletonPath, const std::string& weightsPath,
                              std::size_t objVertexCount, std::size_t skinnedCount);

/// Limb angles of a posture, both sides alike. Abductions are measured in the frontal plane from
/// the vertical: the humerus from the shoulder joint to the elbow joint, the thigh from the hip
/// joint to the knee joint. Elbow flexion is the angle between humerus and forearm.
struct LimbAngles {
    double armAbductionDeg = 20, elbowFlexionDeg = 5, hipAbductionDeg = 6;
    bool handsJoined = false; ///< arms reach so the wrists meet at `handsAt` (overrides the arm angles)
    Eigen::Vector3d handsAt = Eigen::Vector3d::Zero(); ///< m: midway between the wrist joints
    double wristGap = 0.08;                            ///< m between the wrist joints when the hands are joined
};

/// World motions of every bone (rigid: rotation about joints), rest joints in, posed out.
struct SkeletonPose {
    std::vector<Eigen::Isometry3d> bone;
    /// \brief Moves a rest point by one bone's motion.
    /// \param bone an index into the rig's bones (and `this->bone`)
    /// \param p    a rest position, metres
    Eigen::Vector3d apply(int bone, const Eigen::Vector3d& p) const { return this->bone[bone] * p; }
};

/// \brief The rest pose: the identity for every bone.
/// \param rig the rig (only its bone count is used)
SkeletonPose restPose(const MakeHumanRig& rig);
/// \brief Rotates upper arms (at upperarm01), forearms (at lowerarm01) and thighs (at upperleg01) so
/// the posed skeleton has `angles`; the spine, shoulders and everything else keep their rest motion.
/// \param rig        the default rig
/// \param restJoints rest joint positions (MakeHumanRig::joints), metres, one per joint
/// \param angles     the posture's limb angles (degrees) or joined hands
/// \throw std::runtime_error when the rig lacks one of the limb bones (MakeHumanRig::bone)
SkeletonPose poseSkeleton(const MakeHumanRig& rig, const std::vector<Eigen::Vector3d>& restJoints,
                          const LimbAngles& angles);
/// \brief Posed joint positions (each joint moved by a bone that has it as its head, else as its
/// tail; a joint of no bone stays).
/// \param rig        the rig
/// \param restJoints rest joint positions, metres, one per joint
/// \param pose       the bone motions (restPose or poseSkeleton)
std::vector<Eigen::Vector3d> posedJoints(const MakeHumanRig& rig, const std::vector<Eigen::Vector3d>& restJoints,
                                         const SkeletonPose& pose);
/// \brief Linear blend skinning of the first rig.weights.size() positions.
/// \param rig  the rig and its weights
/// \param rest rest positions, metres; those beyond rig.weights.size() are copied unchanged
/// \param pose the bone motions
/// \return the posed positions, as many as `rest`
std::vector<io::Vec3f> skinPositions(const MakeHumanRig& rig, const std::vector<io::Vec3f>& rest,
                                     const SkeletonPose& pose);

/// Body parts from the weights: each vertex takes the part whose bones weigh most on it. Head:
/// neck and above; arms: shoulder01 (the deltoid) and below (hand included); legs: upperleg01 and
/// below (foot included); trunk: the rest (spine, pelvis, clavicles, breasts).
/// \param rig the rig and its weights
/// \return one BodyPart value per skinned vertex
std::vector<std::int32_t> rigLabels(const MakeHumanRig& rig);

/// \brief The humerus's (or thigh's) abduction in the frontal plane from posed joints, degrees
/// from the downward vertical, positive away from the body.
/// \param rig       the rig
/// \param joints    joint positions (rest or posed), metres
/// \param upperBone the bone whose head is the upper joint ("upperarm01.L"); a ".R" suffix flips
///                  the side
/// \param lowerBone the bone whose head is the lower joint ("lowerarm01.L")
/// \throw std::runtime_error when the rig lacks either bone
double limbAbductionDeg(const MakeHumanRig& rig, const std::vector<Eigen::Vector3d>& joints,
                        const std::string& upperBone, const std::string& lowerBone);

} // namespace soma::hw
