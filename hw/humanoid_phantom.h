#pragma once
/// \file humanoid_phantom.h
/// \brief An analytic humanoid: a trunk lofted from exact ellipses whose semi-axes are smooth
/// closed-form functions of height, plus a head on a neck, two arms hanging beside the trunk
/// and two legs with feet, each a separate closed surface, labelled per vertex. The trunk's
/// profile curves (diameters, circumference, area) are known in closed form at every height,
/// so trunk-measurement code can be checked against them.
///
/// Frame: metres, z up, floor at z = 0, the phantom faces -y (its toes point to -y), so its
/// anatomical left (up x front) is +x. Labels use the numbers of hw::BodyPart
/// (hw/subjects/subject.h): 1 head, 2 trunk, 3 arm left, 4 arm right, 5 leg left, 6 leg right.

#include "io/mesh.h"

namespace soma::hw {

struct HumanoidPhantomSpec {
    double trunkBottom = 0.80;     ///< m: z of the trunk's flat bottom (the crotch level)
    double trunkLength = 0.60;     ///< m: up to the trunk's flat top (the shoulder level)
    double lateralSemiAxis = 0.15; ///< m: a0, mean lateral semi-axis
    double lateralWave = 0.02;     ///< m: a(u) = a0 + wave cos(2 pi (u - 0.2) / 0.8): hips 0.2, waist 0.6, chest 1.0
    double apSemiAxis = 0.10;      ///< m: b0, AP semi-axis away from the belly
    double bellyBulge = 0.04;      ///< m: b(u) = b0 + bulge exp(-((u - 0.55) / 0.18)^2)
    double tiltDeg = 0;            ///< rotation of the whole phantom about the y axis (lateral lean)
    int segments = 256;            ///< around each ellipse
    double ringSpacing = 0.002;    ///< m between trunk rings
};

struct HumanoidPhantom {
    io::Mesh mesh; ///< closed components, outward wound, labels set
    HumanoidPhantomSpec spec;
    /// \brief Trunk semi-axes (m) at fraction u in [0, 1] of the trunk length, before tilt.
    /// \param u fraction of the trunk length from its bottom
    double lateralSemiAxisAt(double u) const;
    /// \brief The AP semi-axis (m) at u, as lateralSemiAxisAt.
    /// \param u fraction of the trunk length from its bottom
    double apSemiAxisAt(double u) const;
    double armTop = 0;     ///< m: z of the arms' highest point (the axilla level), before tilt
    double lateralGap = 0; ///< m: x of the arms' inner surface (|x|), before tilt
    double bodyVolume = 0; ///< m^3: closed-form volume of all parts together
    double stature = 0;    ///< m: top of the head, before tilt
};

/// \brief The phantom of `spec`: trunk, head and limbs as closed, labelled components.
/// \param spec dimensions in metres (see HumanoidPhantomSpec)
/// \throw std::invalid_argument for implausible trunk dimensions (bottom below 0.3 m, length below
///        0.2 m, lateral wave not below the semi-axis, AP semi-axis not positive, fewer than 16
///        segments, ring spacing not positive)
HumanoidPhantom humanoidPhantom(const HumanoidPhantomSpec& spec = {});

/// Perimeter of an ellipse with semi-axes a, b (Ramanujan's second approximation; relative
/// error below 1e-9 for the eccentricities of a trunk).
/// \param a one semi-axis (any length unit)
/// \param b the other, same unit
/// \return the perimeter in that unit
double ellipsePerimeter(double a, double b);

} // namespace soma::hw
