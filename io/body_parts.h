#pragma once
/// \file body_parts.h
/// \brief The body-part label numbers stored in io::Mesh::labels: the one definition that the
/// subjects (hw), the phantoms and the segmentation (nodes/segment) share. Stable numbers: they go
/// to files.
///
/// The neck belongs to the head; hands to their arm, feet to their leg. Left and right are the
/// subject's own: for the built-in body, which faces +y, left is -x; MakeHuman and SMPL bodies
/// face -y, so their left is +x.

#include <cstdint>

namespace soma::io {

enum class BodyPart : std::int32_t {
    Unlabelled = 0,
    Head = 1,
    Trunk = 2,
    ArmLeft = 3,
    ArmRight = 4,
    LegLeft = 5,
    LegRight = 6
};
inline constexpr int kBodyPartCount = 7;

/// \brief The name of a label number, as files and reports write it.
/// \param part a label from io::Mesh::labels
/// \return "unlabelled", "head", "trunk", "arm_left", "arm_right", "leg_left", "leg_right";
///         "unknown" outside 0-6
inline const char* bodyPartName(std::int32_t part) {
    static const char* const names[] = {"unlabelled", "head",     "trunk",    "arm_left",
                                        "arm_right",  "leg_left", "leg_right"};
    return part >= 0 && part < kBodyPartCount ? names[part] : "unknown";
}
/// \brief bodyPartName of the part's number.
/// \param part a body part
inline const char* bodyPartName(BodyPart part) { return bodyPartName(static_cast<std::int32_t>(part)); }

} // namespace soma::io
