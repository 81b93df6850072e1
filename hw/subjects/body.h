#pragma once
/// \file body.h
/// \brief The built-in parametric body: a smooth implicit surface (smooth-min blended
/// ellipsoids, round cones, rounded boxes and a lofted elliptic trunk) driven by anthropometric
/// parameters and posed by joint angles, meshed with OpenVDB. Needs no data files.
///
/// Frame: metres, z up, floor at z = 0, the subject faces +y, so its left is -x.
/// Chest, waist and hip girths are calibrated on the implicit surface (convex hull of the
/// horizontal section, arms left out, as a tape takes it), so the meshed body matches the
/// requested girths to within about 1% (see tests/hw/test_body.cpp for the measured errors).

#include "hw/subjects/subject.h"

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace soma::hw {

enum class Sex { Female, Male };

/// What an anthropometrist would record; every length in metres. Defaults: ANSUR II female means.
struct BodyParameters {
    Sex sex = Sex::Female;
    double stature = 1.628;
    double chestGirth = 0.947;      ///< at the bust point level (ANSUR chest circumference)
    double waistGirth = 0.861;      ///< at the omphalion (navel) level
    double hipGirth = 1.021;        ///< at the buttock level (ANSUR buttock circumference)
    double shoulderBreadth = 0.365; ///< biacromial
    double upperArmLength = 0.311;  ///< acromion-radiale
    double forearmLength = 0.241;   ///< radiale-stylion
    double crotchHeight = 0.782;
    double thighGirth = 0.616;    ///< 3 cm below the crotch
    double calfGirth = 0.373;     ///< at the calf's widest level
    double upperArmGirth = 0.306; ///< at mid upper arm
    double forearmGirth = 0.264;  ///< at the forearm's widest level, below the elbow
    double neckGirth = 0.330;     ///< at mid neck
    double adiposity = 0.4;       ///< 0 thin (lean, flat belly) .. 1 obese (belly, large blend radii)
};

/// Posture. Symmetric: both arms and both legs take the same angles.
struct Pose {
    std::string name = "standard";
    /// m. When finite, shoulder abduction is solved so that the arm's closest approach to the
    /// trunk and legs is this clearance (negative: the arm presses into the trunk).
    double armClearance = 0.06;
    double minShoulderAbductionDeg = 15; ///< lower bound on the solved abduction
    double shoulderAbductionDeg = 20;    ///< used when armClearance is NaN
    double shoulderFlexionDeg = 0;       ///< forward
    double elbowFlexionDeg = 5;
    /// m. When finite, hip abduction is solved from the gap between the knees (negative: they press).
    double kneeGap = 0.08;
    double hipAbductionDeg = 4; ///< used when kneeGap is NaN
    bool handsJoined = false;   ///< forearms bend so the hands meet in front of the belly (arms form a ring)
};

/// \brief The names bodyPreset knows, in table order.
std::vector<std::string> bodyPresetNames(); ///< "female-average", "male-average", "female-obese", ...
/// \brief The body parameters of a named preset.
/// \param name a name of bodyPresetNames()
/// \throw std::invalid_argument for any other name, listing the names
BodyParameters bodyPreset(const std::string& name); ///< throws std::invalid_argument listing the names
/// \brief The names posePreset knows, in table order.
std::vector<std::string>
poseNames(); ///< "standard", "arms-relaxed", "arms-touching", "hands-joined", "legs-apart", "legs-touching"
/// \brief The posture of a named preset.
/// \param name a name of poseNames()
/// \throw std::invalid_argument for any other name, listing the names
Pose posePreset(const std::string& name); ///< throws std::invalid_argument listing the names

/// The implicit body: signed distance estimate (m, negative inside) and which part is closest.
/// Built once per (parameters, pose); evaluation is thread-safe.
class BodyShape {
public:
    /// \brief Builds the shape: proportions, limbs, crotch and girth calibration, posed arms.
    /// \param parameters the anthropometry, metres
    /// \param pose       the posture (angles in degrees, gaps in metres)
    /// \throw std::invalid_argument for a stature, chest, waist or hip girth not positive, a stature
    ///        outside 0.8-2.4 m, an adiposity outside 0-1, or a crotch height outside 0.35-0.55 of
    ///        the stature
    BodyShape(const BodyParameters& parameters, const Pose& pose);
    ~BodyShape();
    BodyShape(BodyShape&&) noexcept;

    /// \brief The signed distance estimate at p, metres, negative inside.
    /// \param p world point, metres
    double distance(const openvdb::Vec3d& p) const;
    /// \brief The body part whose primitive is closest to p (head, trunk, an arm or a leg).
    /// \param p world point, metres
    BodyPart part(const openvdb::Vec3d& p) const;
    /// \brief The signed distance estimate (m) to one part's primitives alone, as if the body
    /// had no other part: a template fit pulls a scan's arm points to the template's arm with it.
    /// \param p    world point, metres
    /// \param part BodyPart::Head .. BodyPart::LegRight; any other value gives distance(p)
    double partDistance(const openvdb::Vec3d& p, BodyPart part) const;
    /// \brief World bounding box of the surface, with a margin of `margin` m (the box reaches
    /// down to z = -margin at least).
    /// \param margin metres added on every side
    openvdb::BBoxd bounds(double margin) const;
    /// \brief Named landmarks, projected onto the implicit surface (metres); a landmark whose ray
    /// misses the surface is left out.
    std::vector<Landmark> landmarks() const;
    /// \brief Heights (m) at which the girths were calibrated or are measured: "chest", "waist",
    /// "hip", "thigh", "calf" and "neck".
    std::map<std::string, double> levels() const;
    /// \brief The parameters the shape was built from.
    const BodyParameters& parameters() const;
    /// \brief The posture the shape was built with.
    const Pose& pose() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

struct BodyMeshOptions {
    double voxel = 0.004; ///< m: level-set voxel; the mesh has vertices about this far apart
    double halfWidth = 3; ///< voxels of narrow band on each side
};

/// \brief The built-in subject: level set, watertight labelled mesh, landmarks, stature, and the
/// girths measured on the mesh at the calibration levels.
/// \param parameters the anthropometry, metres
/// \param pose       the posture
/// \param options    the level set's voxel (m) and half width (voxels)
/// \throw std::invalid_argument for a voxel outside 0.5-50 mm, or as BodyShape for the parameters
Subject makeBodySubject(const BodyParameters& parameters, const Pose& pose, const BodyMeshOptions& options = {});

/// \brief Horizontal girth as a tape measures it: perimeter of the convex hull of the mesh's section
/// by the plane z = height, using only edges whose both ends carry one of `parts` (all when
/// empty). 0 when the plane misses.
/// \param mesh   a triangle mesh, metres, z up; labels needed when `parts` is not empty
/// \param height the plane's z, metres
/// \param parts  the body parts kept; empty: every edge (a mesh without labels then keeps all,
///               and with `parts` given keeps none)
/// \return the hull's perimeter, metres; 0 for fewer than three crossing points
double sectionGirth(const io::Mesh& mesh, double height, const std::vector<BodyPart>& parts = {});

} // namespace soma::hw
