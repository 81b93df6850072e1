#pragma once
/// \file mesh_subjects.h
/// \brief Real body meshes as subjects (from ../shared/data when present): MakeHuman's base mesh
/// with weighted macro-detail targets, posed by linear blend skinning with the default rig and
/// labelled from its weights; SMPL bodies, labelled by a geometric rule (height bands and the
/// arms' lateral reach), so approximate near the joints.

#include "hw/subjects/makehuman_rig.h"
#include "hw/subjects/subject.h"

#include <string>

namespace soma::hw {

struct MakeHumanBuild {
    double gender = 0;   ///< 0 female .. 1 male
    double muscle = 0.5; ///< 0 min .. 0.5 average .. 1 max
    double weight = 0.5; ///< 0 min .. 0.5 average .. 1 max (obese)
};

/// The morphed MakeHuman body with its rig, before posing: metres, z up, as in base.obj's frame
/// (not yet standing on the floor).
struct MakeHumanBody {
    io::Mesh mesh;                       ///< the `body` group after the targets; labels from the rig
    std::vector<io::Vec3f> objVertices;  ///< every base.obj vertex after the targets (the joints need the helpers)
    MakeHumanRig rig;
    std::vector<Eigen::Vector3d> joints; ///< rest joint positions
};

/// `dataDir` holds makehuman/ (base.obj, targets/, rigs/); throws std::runtime_error naming the
/// missing or malformed file.
MakeHumanBody loadMakeHumanBody(const std::string& dataDir, const MakeHumanBuild& build);

/// The limb angles of a named posture of the built-in body ("standard", ..., see poseNames())
/// on this body. As for the built-in body the postures are defined by gaps, not angles: the
/// hip abduction is solved so the closest approach of the thighs and knees is the pose's knee
/// gap, then the shoulder abduction so the arm's (beyond its upper third) closest approach to
/// trunk and legs is the pose's arm clearance, never below its minimum abduction. Gaps are
/// clamped at -2 mm: skinning does not squash soft tissue, so a deeper press would be an
/// interpenetration. "hands-joined" reaches the wrists 8 cm apart, 6 cm in front of the belly
/// at the rest elbows' height.
LimbAngles makeHumanPostureAngles(const MakeHumanBody& body, const std::string& pose);

/// The body posed by linear blend skinning (labels kept, normals dropped); `skeleton`, when
/// given, receives the bone motions.
io::Mesh poseMakeHumanMesh(const MakeHumanBody& body, const LimbAngles& angles, SkeletonPose* skeleton = nullptr);

/// Signed closest approach (m) of the arm on `side` (BodyPart::ArmLeft or ArmRight, beyond the
/// upper third of the humerus) to the trunk and legs of `posed`, negative for interpenetration.
double makeHumanArmClearance(const MakeHumanBody& body, const io::Mesh& posed, BodyPart side);

/// The MakeHuman subject: `pose` is "rest" (the base mesh's own A pose) or a name of poseNames().
/// Standing on the floor, centred on the z axis; labels from the rig; landmarks are skin
/// vertices chosen on the rest body (vertex, elbows, wrists, knees, ankles), moved by the skinning.
Subject makeHumanSubject(const std::string& dataDir, const MakeHumanBuild& build, const std::string& pose = "rest");
/// An SMPL OBJ (metres, y up, the template's 6,890 vertices), e.g. dataDir + "/smpl/human_woman.obj";
/// nipples, navel and wrists are template vertices. Throws, naming the file, for another topology.
Subject smplSubject(const std::string& objPath);

/// The shared data folder: $SOMA_SHARED_DATA, else ../shared/data beside the working directory
/// or above it; "" when none exists.
std::string findSharedData();

} // namespace soma::hw
