#pragma once
// Test subjects with ground truth: MakeHuman bodies (morph targets applied, per-vertex truth
// labels from the rig's skinning weights) and SMPL bodies, read from ../shared/data.

#include "io/mesh.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace soma::test {

std::string sharedData(const std::string& relative); ///< "" when the file is absent

/// MakeHuman's base body (group `body`, dm, y up -> m, z up) with `targets` applied at their
/// weights, labels set from the rig: each vertex takes the part of its heaviest bone (neck
/// with the head, clavicles with the trunk, shoulder01 with the arm). nullopt without data.
struct MakeHumanBody {
    io::Mesh mesh;
    io::Vec3f hipJoints, neckJoint; ///< mid-point of the two hip joints, and the neck01 joint (m)
};
std::optional<MakeHumanBody> makeHuman(const std::vector<std::pair<std::string, double>>& targets = {});

/// Rotates about the x axis through the origin by `degrees`.
io::Mesh rotatedAboutX(io::Mesh mesh, double degrees);

} // namespace soma::test
