#pragma once
/// \file mesh_subjects.h
/// \brief Real body meshes as subjects (from ../shared/data when present): MakeHuman's base mesh
/// with weighted macro-detail targets (unposed), and SMPL bodies. Labels come from a geometric
/// rule (height bands and the arms' lateral reach), so they are approximate near the joints.

#include "hw/subjects/subject.h"

#include <string>

namespace soma::hw {

struct MakeHumanBuild {
    double gender = 0;   ///< 0 female .. 1 male
    double muscle = 0.5; ///< 0 min .. 0.5 average .. 1 max
    double weight = 0.5; ///< 0 min .. 0.5 average .. 1 max (obese)
};

/// `dataDir` holds makehuman/ (base.obj and targets/); throws std::runtime_error naming the
/// missing file. The `body` group only, metres, z up, feet on z = 0, centred on the z axis.
Subject makeHumanSubject(const std::string& dataDir, const MakeHumanBuild& build);
/// An SMPL OBJ (metres, y up), e.g. dataDir + "/smpl/human_woman.obj".
Subject smplSubject(const std::string& objPath);

/// The shared data folder: $SOMA_SHARED_DATA, else ../shared/data beside the working directory
/// or above it; "" when none exists.
std::string findSharedData();

} // namespace soma::hw
