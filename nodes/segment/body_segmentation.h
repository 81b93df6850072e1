#pragma once
/// \file body_segmentation.h
/// \brief Head, trunk, arms and legs of a standing body from its horizontal sections, robust
/// to arms that touch the trunk and legs that touch each other (docs/segmentation.md).
///
/// The method follows the thesis's Human Analyzer heuristics, but finds the limb attachments
/// from section analysis instead of curve-skeleton leaves, which merge when limbs touch:
/// - legs are followed up from the knees; the crotch is the lowest section where the AP
///   thickness midway between the leg centres is no lower than at the leg centres;
/// - along the transverse direction each section's AP thickness is a profile with one hump
///   per body part; an arm is a gap or a valley beside the trunk's hump, and the axilla is the
///   highest section showing one; the trunk's lateral limits there, symmetrised, give two
///   planes whose highest intersection with the surface gives the shoulders;
/// - the neck is the narrowest section below the head;
/// - labels: trunk inside the per-section limits between crotch and neck, head above the neck,
///   the rest shared among arms and legs by geodesic distance from seeds at their roots.

#include "io/mesh.h"
#include "io/body_parts.h"
#include "nodes/segment/sections.h"
#include "nodes/values/graph_value.h"

#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace soma::segment {

/// io/body_parts.h's numbers as the plain ints the label arrays hold (names: io::bodyPartName).
enum Part : std::int32_t {
    kUnlabelled = std::int32_t(io::BodyPart::Unlabelled),
    kHead = std::int32_t(io::BodyPart::Head),
    kTrunk = std::int32_t(io::BodyPart::Trunk),
    kArmLeft = std::int32_t(io::BodyPart::ArmLeft),
    kArmRight = std::int32_t(io::BodyPart::ArmRight),
    kLegLeft = std::int32_t(io::BodyPart::LegLeft),
    kLegRight = std::int32_t(io::BodyPart::LegRight)
};

class SegmentationError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct SegmentationOptions {
    double step = 0.005; ///< m between horizontal sections
    /// m: height of the floor the subject stands on (clean.scan's floor plane), NaN when unknown.
    /// A watertight remesh closes the holes of the soles with a bulge below the floor, so the
    /// stature is measured from the floor when it is known, else from the lowest vertex.
    double floorHeight = std::numeric_limits<double>::quiet_NaN();
    /// Called between the steps with the fraction done and the next step's name; may throw to cancel.
    std::function<void(double, const std::string&)> progress;
};

/// The trunk's own frame: the axis fitted to the trunk sections' centroids.
struct TrunkFrame {
    Vec3 origin;                                           ///< on the axis, at the crotch level (m)
    Vec3 axis;                                             ///< unit, upward
    Vec3 anterior;                                         ///< unit, perpendicular to axis, toward the front
    Vec3 left;                                             ///< unit, axis x anterior: the subject's left
    double crotch = 0, axilla = 0, shoulder = 0, neck = 0; ///< m along the axis from origin
    double lateralHalfWidth = 0;                           ///< m: the symmetrised lateral trunk limit
    double stature = 0; ///< m: top of the head above the floor (or the lowest vertex when no floor is known)
};

struct BodySegmentation {
    std::vector<std::int32_t> labels; ///< per vertex, Part numbers
    TrunkFrame frame;
    std::vector<std::pair<std::string, Vec3>> landmarks; ///< crotch, axilla_l, shoulder_l, neck_base, hip_l, ...
    nodes::ShapeGraph stickFigure;
    bool reliable = true;
    std::vector<std::string> issues; ///< why it is not reliable, or other warnings
};

/// \brief Labels the vertices of a standing body as head, trunk, arms and legs, with its trunk
/// frame, landmarks and stick figure. Throws SegmentationError when the mesh cannot be a standing
/// human body (too flat or too tall, no legs, no neck); flags the result unreliable when a check
/// fails but parts exist.
/// \param mesh    a triangle mesh, metres, z up; need not be watertight (holes are an issue)
/// \param options section step, floor height (NaN: unknown) and progress callback
/// \throw SegmentationError for a step outside 0.5-50 mm, a mesh without triangles, a vertical
///        extent under 0.9 m or over 2.6 m, a breadth over 1.3 times the height, no closed section
///        or two legs at knee height, no crotch (or one outside 30-62% of the height), no neck or
///        no lateral trunk limits
/// \throw whatever options.progress throws to cancel
BodySegmentation segmentBody(const io::Mesh& mesh, const SegmentationOptions& options = {});

/// \brief Fraction of vertices of each truth part whose label agrees (NaN where the truth has none).
/// \param truth  per-vertex Part numbers; values outside 0-6 are not counted
/// \param labels per-vertex Part numbers; only the first min(sizes) vertices are compared
/// \return seven fractions, indexed by Part number
std::vector<double> labelAgreement(const std::vector<std::int32_t>& truth, const std::vector<std::int32_t>& labels);

} // namespace soma::segment
