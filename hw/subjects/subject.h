#pragma once
/// \file subject.h
/// \brief A virtual subject with its ground truth: the watertight source mesh (with per-vertex
/// body-part labels), named landmarks on its surface, its stature and exact measurements.

#include "io/mesh.h"

#include <openvdb/openvdb.h>

#include <map>
#include <string>
#include <vector>

namespace soma::hw {

/// Per-vertex body-part labels, stored in io::Mesh::labels. Stable numbers: they go to files.
/// The neck belongs to the head; hands to their arm, feet to their leg. Left and right are the
/// subject's own: for the built-in body, which faces +y, left is -x; MakeHuman and SMPL bodies face -y,
/// so their left is +x.
enum class BodyPart : std::int32_t { Unlabelled = 0, Head = 1, Trunk = 2, ArmLeft = 3, ArmRight = 4, LegLeft = 5, LegRight = 6 };
constexpr int kBodyPartCount = 7;
const char* bodyPartName(BodyPart part); ///< "head", "trunk", "arm_left", ...

struct Landmark {
    std::string name;     ///< "vertex", "acromion_l", "crotch", ... (see docs/acquisition.md)
    openvdb::Vec3d position; ///< metres, on the source surface
};

struct Subject {
    std::string name;                        ///< e.g. "builtin female-obese arms-relaxed"
    io::Mesh mesh;                           ///< watertight source surface, metres, z up, floor at z = 0; labels set
    std::vector<Landmark> landmarks;
    double stature = 0;                      ///< m: highest surface point above the floor
    std::map<std::string, double> measurements; ///< exact values on `mesh` ("chest_girth" m, ...)
    openvdb::FloatGrid::Ptr levelSet;        ///< narrow-band signed distance of the surface (m); may be null

    const Landmark* landmark(const std::string& name) const;
};

/// The subject's level set, building one from `mesh` (meshToVolume at `voxel` m) when absent.
openvdb::FloatGrid::ConstPtr subjectLevelSet(Subject& subject, double voxel);

} // namespace soma::hw
