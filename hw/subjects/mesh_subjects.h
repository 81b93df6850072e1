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
    io::Mesh mesh;                      ///< the `body` group after the targets; labels from the rig
    std::vector<io::Vec3f> objVertices; ///< every base.obj vertex after the targets (the joints need the helpers)
    MakeHumanRig rig;
    std::vector<Eigen::Vector3d> joints; ///< rest joint positions
};

/// \brief Adds `weight` times the offsets of a MakeHuman target file to `vertices`.
/// \param vertices base.obj's vertices, helpers included, in metres and z up
/// \param file     a target file: lines "index dx dy dz", decimetres, y up
/// \param weight   the target's weight (> 0; 0 or less applies nothing)
/// \throw std::runtime_error naming the file where it is missing or malformed, or names a vertex
///        beyond `vertices`
void applyMakeHumanTarget(std::vector<io::Vec3f>& vertices, const std::string& file, double weight);

/// \brief The MakeHuman base mesh's body group with the macro-detail targets of `build` applied,
/// its default rig, rest joints and rig labels.
/// \param dataDir the shared data folder, holding makehuman/ (base.obj, targets/, rigs/)
/// \param build   gender, muscle and weight, each in [0, 1]
/// \throw std::runtime_error naming the missing or malformed file (io::MeshIoError for base.obj,
///        also when its body group is not its first vertices; loadMakeHumanRig for the rig)
MakeHumanBody loadMakeHumanBody(const std::string& dataDir, const MakeHumanBuild& build);

/// \brief The limb angles of a named posture of the built-in body ("standard", ..., see poseNames())
/// on this body. As for the built-in body the postures are defined by gaps, not angles: the
/// hip abduction is solved so the closest approach of the thighs and knees is the pose's knee
/// gap, then the shoulder abduction so the arm's (beyond its upper third) closest approach to
/// trunk and legs is the pose's arm clearance, never below its minimum abduction. Gaps are
/// clamped at -2 mm: skinning does not squash soft tissue, so a deeper press would be an
/// interpenetration. "hands-joined" brings the wrists together, 6 cm in front of the belly at the
/// rest elbows' height, with the wrist gap (0-40 cm) solved so the hands touch at that -2 mm.
/// \param body the morphed body (loadMakeHumanBody)
/// \param pose a name of poseNames()
/// \throw std::invalid_argument for an unknown pose name
LimbAngles makeHumanPostureAngles(const MakeHumanBody& body, const std::string& pose);

/// \brief The body posed by linear blend skinning (labels kept, normals dropped).
/// \param body     the morphed body
/// \param angles   the limb angles (degrees) or joined hands
/// \param skeleton receives the bone motions when not null
/// \throw std::runtime_error when the rig lacks a limb bone (poseSkeleton)
io::Mesh poseMakeHumanMesh(const MakeHumanBody& body, const LimbAngles& angles, SkeletonPose* skeleton = nullptr);

/// \brief Signed closest approach (m) of the arm on `side` (BodyPart::ArmLeft or ArmRight, beyond the
/// upper third of the humerus) to the trunk and legs of `posed`, negative for interpenetration.
/// \param body  the morphed body (its rest joints and rest mesh pick the arm's vertices)
/// \param posed the body posed by poseMakeHumanMesh, labels kept
/// \param side  BodyPart::ArmLeft; any other value means the right arm
/// \return the clearance in metres, at most 0.05 (farther is not measured)
double makeHumanArmClearance(const MakeHumanBody& body, const io::Mesh& posed, BodyPart side);

/// \brief The MakeHuman subject: `pose` is "rest" (the base mesh's own A pose) or a name of poseNames().
/// Standing on the floor, centred on the z axis; labels from the rig; landmarks are skin
/// vertices chosen on the rest body (vertex, elbows, wrists, knees, ankles), moved by the skinning.
/// \param dataDir the shared data folder (findSharedData)
/// \param build   gender, muscle and weight, each in [0, 1]
/// \param pose    "rest" or a name of poseNames()
/// \throw std::runtime_error as loadMakeHumanBody; std::invalid_argument for an unknown pose
Subject makeHumanSubject(const std::string& dataDir, const MakeHumanBuild& build, const std::string& pose = "rest");
/// \brief The subject of an SMPL OBJ (metres, y up, the template's 6,890 vertices), e.g.
/// dataDir + "/smpl/human_woman.obj"; nipples, navel and wrists are template vertices. Throws,
/// naming the file, for another topology.
/// \param objPath the OBJ file
/// \throw io::MeshIoError when the file cannot be read; std::runtime_error naming the file when
///        it has not the template's vertex count
Subject smplSubject(const std::string& objPath);

/// \brief The shared data folder: $SOMA_SHARED_DATA, else ../shared/data beside the working directory
/// or above it; "" when none exists.
/// \return the folder (canonical when found by the walk up), or ""
std::string findSharedData();

} // namespace soma::hw
