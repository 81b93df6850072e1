#pragma once
/// \file subject.h
/// \brief A virtual subject with its ground truth: the watertight source mesh (with per-vertex
/// body-part labels), named landmarks on its surface, its stature and exact measurements.

#include "io/mesh.h"
#include "io/body_parts.h"

#include <openvdb/openvdb.h>

#include <map>
#include <string>
#include <vector>

namespace soma::hw {

/// Per-vertex body-part labels, stored in io::Mesh::labels (io/body_parts.h).
using io::BodyPart;
using io::bodyPartName;
using io::kBodyPartCount;

struct Landmark {
    std::string name;        ///< "vertex", "acromion_l", "crotch", ... (see docs/acquisition.md)
    openvdb::Vec3d position; ///< metres, on the source surface
};

struct Subject {
    std::string name; ///< e.g. "builtin female-obese arms-relaxed"
    io::Mesh mesh;    ///< watertight source surface, metres, z up, floor at z = 0; labels set
    std::vector<Landmark> landmarks;
    double stature = 0;                         ///< m: highest surface point above the floor
    std::map<std::string, double> measurements; ///< exact values on `mesh` ("chest_girth" m, ...)
    openvdb::FloatGrid::Ptr levelSet;           ///< narrow-band signed distance of the surface (m); may be null

    /// \brief The landmark named `name`, or nullptr.
    /// \param name a landmark name ("crotch", ...)
    const Landmark* landmark(const std::string& name) const;
};

/// \brief The subject's level set, building one from `mesh` (meshToVolume at `voxel` m, a band of
/// 3 voxels each side) when absent; the built one is kept in subject.levelSet.
/// \param subject the subject; its levelSet is filled in when null
/// \param voxel   metres; unused when a level set exists already
/// \throw std::invalid_argument as vdb::meshToSignedDistance (voxel not positive, no triangles)
openvdb::FloatGrid::ConstPtr subjectLevelSet(Subject& subject, double voxel);

} // namespace soma::hw
